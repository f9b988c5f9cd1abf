name: table-5.9-servo
description: >
  Punch press of Table 5.4 (gravity towards the crank, as Table 5.5) driven through a belt and pulley
  by the servo-drive FMU at a motor speed of 1787 rpm. The pulley ratio is not given in the text;
  10.9 puts the crank at 17.17 rad/s, the resonance of the spring setup. Conventional vs resonance
  (Eq. 2.61 preload), each without and with the blanking load of Table 5.8. The electrical active
  power drawn from the mains (the FMU's P_el) is averaged over the last full crank revolution.
reproduces: Table 5.9, Fig. 5.22
mechanism:
  type: slider-crank
  crank:  {length: 50 mm, mass: 4.33 kg, inertia: 1532.18 kg*mm^2, com: 4.5 mm}
  rod:    {length: 170.13 mm, mass: 1.8 kg, inertia: 6926.56 kg*mm^2, com: 85.065 mm}
  slider: {mass: 42.71 kg}
  gravity: [-9.81 m/s^2, 0, 0]
spring: {stiffness: 13015 N/m, preload: auto}
fmus:
  servo:
    path: fmus/ServoDrive.fmu
    parameters: {ratio: 10.9, w_target: 1787 rpm, accel: 200 rad/s^2}
connections:
  - [mechanism.crank_speed, servo.w]
  - [servo.tau, mechanism.crank_torque]
drive: {type: torque, initial_speed: 0 rad/s}
simulation: {duration: 3 s, output_step: 0.5 ms, rtol: 1e-6, atol: 1e-8}
variants:
  conventional: {spring: null}
  resonance: {}
  conventional-punching: {spring: null, load: {type: blanking, peak_force: 10.3 kN, work: 10 J}}
  resonance-punching: {load: {type: blanking, peak_force: 10.3 kN, work: 10 J}}
published_reading: "the meter's active power of phase L1 as the window average of u i (Eq. 5.10), compared with P_el / 3 (a balanced feed)"
published:   # Table 5.9: measured active power of phase L1 (compared with P_el / 3, a balanced feed)
  conventional:
    electrical_power_per_phase_rms: {value: 243.2, expect: deviates, cause: &prototype "measured on the prototype: its motor, drive and friction losses (about 200 W) are not modelled, and the servo parameters are assumptions (docs/scenarios.md); the direction of the mean-power reduction is the comparable result"}
    electrical_power_per_phase_mean: {value: 211.8, expect: deviates, cause: *prototype}
  resonance:
    electrical_power_per_phase_rms: {value: 221.9, expect: deviates, cause: *prototype}
    electrical_power_per_phase_mean: {value: 205.9, expect: deviates, cause: *prototype}
  conventional-punching:
    electrical_power_per_phase_rms: {value: 273.1, expect: deviates, cause: *prototype}
    electrical_power_per_phase_mean: {value: 250.3, expect: deviates, cause: *prototype}
  resonance-punching:
    electrical_power_per_phase_rms: {value: 255.6, expect: deviates, cause: *prototype}
    electrical_power_per_phase_mean: {value: 238.8, expect: deviates, cause: *prototype}
