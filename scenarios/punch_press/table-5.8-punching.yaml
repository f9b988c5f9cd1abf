name: table-5.8-punching
description: >
  Punch press of Table 5.4 at 17.1 rad/s with gravity and the blanking load of Fig. 5.17 (peak
  10.3 kN, 10 J per stroke, acting over the last 1.9 mm before the ram's bottom, BDC at 180 deg),
  conventional vs resonance (Eq. 2.61 preload), no friction. The net work per cycle equals the
  punching work; the published work figures match the positive-only work (Eq. 3.13).
reproduces: Table 5.8, Fig. 5.17, Fig. 5.18
mechanism:
  type: slider-crank
  crank:  {length: 50 mm, mass: 4.33 kg, inertia: 1532.18 kg*mm^2, com: 4.5 mm}
  rod:    {length: 170.13 mm, mass: 1.8 kg, inertia: 6926.56 kg*mm^2, com: 85.065 mm}
  slider: {mass: 42.71 kg}
  gravity: [-9.81 m/s^2, 0, 0]
spring: {stiffness: 13015 N/m, preload: auto}
load: {type: blanking, peak_force: 10.3 kN, work: 10 J}
drive: {type: constant-speed, speed: 17.1 rad/s}
simulation: {cycles: 2, samples_per_cycle: 7200}
variants:
  conventional: {spring: null}
  resonance: {}
published_reading: "the table's rotational work per cycle as the positive-only work of Eq. 3.13"
published:   # Table 5.8; its "rotational work per cycle" is the positive-only work of Eq. 3.13
  conventional:
    torque_peak: {value: 191.39, expect: deviates, cause: &blanking "the blanking curve of Fig. 5.17 is not given numerically; a 10.3 kN / 10 J curve acts over the last 1.9 mm before BDC, where the crank has little lever, so peak torque and work are lower"}
    torque_rms: {value: 28.16, expect: deviates, cause: *blanking}
    work_positive_per_cycle: {value: 72.58, expect: deviates, cause: *blanking}
  resonance:
    torque_peak: {value: 207.18, expect: deviates, cause: *blanking}
    torque_rms: {value: 14.88, expect: deviates, cause: *blanking}
    work_positive_per_cycle: {value: 22.7, rounding: 0.05, expect: deviates, cause: *blanking}
