name: table-3.4-slider-crank
description: >
  Table 2.1 slider-crank at 25 rad/s with joint friction (Coulomb, pin and ball radius 10 mm of
  Table 2.1) and viscous damping on the slider, cases a-d of Table 3.4, conventional and
  resonance (1250 N/m).
reproduces: Table 3.4, Fig. 3.12
mechanism:
  type: slider-crank
  crank:  {length: 50 mm, mass: 1 kg, inertia: 1 kg*mm^2, com: 25 mm}
  rod:    {length: 150 mm, mass: 1 kg, inertia: 1 kg*mm^2, com: 75 mm}
  slider: {mass: 1 kg, damping: 0 N*s/m}
spring: {stiffness: 1250 N/m, preload: auto}
drive: {type: constant-speed, speed: 25 rad/s}
simulation: {cycles: 2, samples_per_cycle: 3600,
            keep: [crank_angle, crank_speed, torque, power, power_loss, joint_A_x, joint_A_y, joint_B_x, joint_B_y]}
variants:
  a-conventional: {spring: null}
  a-resonance: {}
  b-conventional: {spring: null, friction: {static: 0.5, dynamic: 0.25, pin_radius: 10 mm}}
  b-resonance: {friction: {static: 0.5, dynamic: 0.25, pin_radius: 10 mm}}
  c-conventional: {spring: null, mechanism: {slider: {damping: 5 N*s/m}}}
  c-resonance: {mechanism: {slider: {damping: 5 N*s/m}}}
  d-conventional: {spring: null, mechanism: {slider: {damping: 5 N*s/m}}, friction: {static: 0.5, dynamic: 0.25, pin_radius: 10 mm}}
  d-resonance: {mechanism: {slider: {damping: 5 N*s/m}}, friction: {static: 0.5, dynamic: 0.25, pin_radius: 10 mm}}
published_tolerance: 0.015
published:   # Table 3.4 (peak, RMS torque [N m], rotational work per cycle [J], two decimals printed)
  a-conventional: {torque_peak: {value: 1.79, rounding: 0.005, same_as: table-3.1-slider-crank/conventional/torque_peak},
                  torque_rms: {value: 1.07, rounding: 0.005, same_as: table-3.1-slider-crank/conventional/torque_rms}}
  a-resonance: {torque_peak: {value: 0.33, rounding: 0.005}, torque_rms: {value: 0.19, rounding: 0.005}}
  b-conventional: {torque_peak: {value: 2.35, rounding: 0.005}, torque_rms: {value: 1.14, rounding: 0.005},
                   work_per_cycle: {value: 2.04, rounding: 0.005, expect: deviates, cause: "ADAMS joint friction also has the bending-reaction and friction arms of Table 2.1 (out-of-plane moments), absent in a planar model; sliding friction here uses the guide normal force alone"}}
  b-resonance: {torque_peak: {value: 0.50, rounding: 0.005},
                torque_rms: {value: 0.25, rounding: 0.005, expect: deviates, cause: "ADAMS friction also uses bending and friction arms (out-of-plane), absent in a planar model"},
                work_per_cycle: {value: 0.94, rounding: 0.005, expect: deviates, cause: "ADAMS friction also uses bending and friction arms (out-of-plane), absent in a planar model"}}
  c-conventional: {torque_peak: {value: 1.99, rounding: 0.005}, torque_rms: {value: 1.09, rounding: 0.005},
                   work_per_cycle: {value: 1.01, rounding: 0.005}}
  c-resonance: {torque_peak: {value: 0.68, rounding: 0.005}, torque_rms: {value: 0.28, rounding: 0.005},
                work_per_cycle: {value: 1.01, rounding: 0.005}}
  d-conventional: {torque_peak: {value: 2.57, rounding: 0.005}, torque_rms: {value: 1.23, rounding: 0.005},
                   work_per_cycle: {value: 3.08, rounding: 0.005}}
  d-resonance: {torque_peak: {value: 0.85, rounding: 0.005}, torque_rms: {value: 0.39, rounding: 0.005},
                work_per_cycle: {value: 1.96, rounding: 0.005, expect: deviates, cause: "ADAMS joint friction also has the bending-reaction and friction arms of Table 2.1 (out-of-plane moments), absent in a planar model; sliding friction here uses the guide normal force alone"}}
