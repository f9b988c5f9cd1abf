name: fig-5.12-5.13-ramp
description: >
  Punch press of Table 5.4 under a crank speed ramp of 1 rad/s^2 from 0 to 35 rad/s, no dissipation.
  Fig. 5.12: no gravity, conventional vs resonance (13015 N/m, resonance near 17.1 rad/s). Fig. 5.13:
  gravity along the slider axis (towards the crank), spring without and with the Eq. 2.61 preload.
reproduces: Fig. 5.12, Fig. 5.13
mechanism:
  type: slider-crank
  crank:  {length: 50 mm, mass: 4.33 kg, inertia: 1532.18 kg*mm^2, com: 4.5 mm}
  rod:    {length: 170.13 mm, mass: 1.8 kg, inertia: 6926.56 kg*mm^2, com: 85.065 mm}
  slider: {mass: 42.71 kg}
  gravity: [0, 0, 0]
spring: {stiffness: 13015 N/m, preload: auto}
drive: {type: ramp, acceleration: 1 rad/s^2, initial_speed: 0 rad/s, final_speed: 35 rad/s}
simulation: {output_step: 2 ms, keep: [crank_angle, crank_speed, torque, power, slider_position]}
variants:
  conventional: {spring: null}
  resonance: {}
  gravity-conventional: {spring: null, mechanism: {gravity: [-9.81 m/s^2, 0, 0]}}
  gravity-without-preload: {spring: {preload: 0 N}, mechanism: {gravity: [-9.81 m/s^2, 0, 0]}}
  gravity-with-preload: {mechanism: {gravity: [-9.81 m/s^2, 0, 0]}}
published_reading: "the narrow region as the speed of the ramp's narrowest per-revolution torque range"
published:   # Fig. 5.12, text: "a narrow region near 17.1 rad/s"
  resonance:
    narrow_region_speed: {value: 17.1, rounding: 0.05, computed_by: punch_press, source: "Fig. 5.12, text",
                          expect: deviates,
                          cause: "the narrowest per-revolution torque range of the ramp lies below sqrt(k / m) = 17.1 rad/s, at 15.65 rad/s: the slider-crank's resonance lies below the Eq. 2.3 estimate (the rod's inertia and the second harmonic, as Table 2.3's optimum 47.67 < 50 rad/s); 17.1 rad/s is the tuning speed the text names, the plot is not read finer (one revolution spans 0.4 rad/s of the ramp)"}
