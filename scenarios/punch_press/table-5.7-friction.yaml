name: table-5.7-friction
description: >
  Punch press of Table 5.4 at 17.1 rad/s with gravity and Coulomb joint friction, cases a-c of Table
  5.7 (mu_s / mu_d = 0.2/0.1, 0.4/0.2, 0.6/0.3), pin radius 20 mm of the revolute and cylindrical
  joints (Table 5.4); the slider guide slides. Conventional vs resonance (Eq. 2.61 preload).
reproduces: Table 5.7, Fig. 5.16 (work per cycle, Eq. 3.18)
mechanism:
  type: slider-crank
  crank:  {length: 50 mm, mass: 4.33 kg, inertia: 1532.18 kg*mm^2, com: 4.5 mm}
  rod:    {length: 170.13 mm, mass: 1.8 kg, inertia: 6926.56 kg*mm^2, com: 85.065 mm}
  slider: {mass: 42.71 kg}
  gravity: [-9.81 m/s^2, 0, 0]
spring: {stiffness: 13015 N/m, preload: auto}
friction: {static: 0.2, dynamic: 0.1, pin_radius: 20 mm}
drive: {type: constant-speed, speed: 17.1 rad/s}
simulation: {cycles: 2, samples_per_cycle: 3600}
variants:
  a-conventional: {spring: null}
  a-resonance: {}
  b-conventional: {spring: null, friction: {static: 0.4, dynamic: 0.2}}
  b-resonance: {friction: {static: 0.4, dynamic: 0.2}}
  c-conventional: {spring: null, friction: {static: 0.6, dynamic: 0.3}}
  c-resonance: {friction: {static: 0.6, dynamic: 0.3}}
published:   # Table 5.7 (two decimals printed)
  a-conventional:
    torque_peak: {value: 17.35, expect: not reproducible, cause: &contradiction "Table 5.7's conventional torques (17.35 N m peak, 8.42 N m RMS at mu 0.1) lie below the frictionless conventional torque of Table 5.5 (34.48 / 20.14 N m) for the same press; read without gravity (the other reading), the frictionless press still needs 21.2 / 12.6 N m, and friction only adds: the two tables cannot come from one model"}
    torque_rms: {value: 8.42, expect: not reproducible, cause: *contradiction}
    work_per_cycle: {value: 6.18, expect: not reproducible, cause: *contradiction}
  a-resonance:
    torque_peak: {value: 12.86, expect: not reproducible, cause: *contradiction}
    torque_rms: {value: 6.61, expect: not reproducible, cause: *contradiction}
    work_per_cycle: {value: 2.30, expect: not reproducible, cause: *contradiction}
  b-conventional:
    torque_peak: {value: 18.69, expect: not reproducible, cause: *contradiction}
    torque_rms: {value: 8.61, expect: not reproducible, cause: *contradiction}
    work_per_cycle: {value: 11.89, expect: not reproducible, cause: *contradiction}
  b-resonance:
    torque_peak: {value: 13.43, expect: not reproducible, cause: *contradiction}
    torque_rms: {value: 6.64, expect: not reproducible, cause: *contradiction}
    work_per_cycle: {value: 4.29, expect: not reproducible, cause: *contradiction}
  c-conventional:
    torque_peak: {value: 20.04, expect: not reproducible, cause: *contradiction}
    torque_rms: {value: 8.91, expect: not reproducible, cause: *contradiction}
    work_per_cycle: {value: 17.61, expect: not reproducible, cause: *contradiction}
  c-resonance:
    torque_peak: {value: 13.99, expect: not reproducible, cause: *contradiction}
    torque_rms: {value: 6.69, expect: not reproducible, cause: *contradiction}
    work_per_cycle: {value: 6.29, expect: not reproducible, cause: *contradiction}
