name: table-3.1-slider-crank
description: >
  Table 2.1 rigid-body slider-crank at the resonant speed of 25 rad/s, without friction, external
  force or gravity. conventional = no spring; resonance = case-1 spring (1250 N/m, rod and
  slider supported in resonance); resonance-case2 = 625 N/m (only the slider, Table 3.2 case-2).
reproduces: Table 3.1 (input torque), Table 3.2 (joint forces), Section 3.3 (shaking moments), Fig. 3.1-3.5
mechanism:
  type: slider-crank
  crank:  {length: 50 mm, mass: 1 kg, inertia: 1 kg*mm^2, com: 25 mm}
  rod:    {length: 150 mm, mass: 1 kg, inertia: 1 kg*mm^2, com: 75 mm}
  slider: {mass: 1 kg}
  gravity: [0, 0, 0]
spring: {stiffness: 1250 N/m, preload: auto}
drive: {type: constant-speed, speed: 25 rad/s}
simulation: {cycles: 2, samples_per_cycle: 3600}
variants:
  conventional: {spring: null}
  resonance: {}
  resonance-case2: {spring: {stiffness: 625 N/m}}
published_tolerance: 0.015
published:   # Table 3.1, Table 3.2, Section 3.3 (two decimals printed: half a unit added as absolute)
  conventional: {torque_peak: {value: 1.79, source: "Table 3.1", rounding: 0.005}, torque_rms: {value: 1.07, source: "Table 3.1", rounding: 0.005},
                 joint_A_peak: {value: 93.75, source: "Table 3.2"}, joint_B_peak: {value: 78.13, source: "Table 3.2"}, joint_C_peak: {value: 41.67, source: "Table 3.2"}, joint_D_peak: {value: 13.66, source: "Table 3.2"},
                 joint_A_rms: {value: 59.69, source: "Table 3.2"}, joint_B_rms: {value: 46.69, source: "Table 3.2"}, joint_C_rms: {value: 24.47, source: "Table 3.2"}, joint_D_rms: {value: 7.06, source: "Table 3.2"},
                 shaking_moment_rms: {value: 1.25, source: "Section 3.3", rounding: 0.005}}
  resonance: {torque_peak: {value: 0.33, source: "Table 3.1", rounding: 0.005}, torque_rms: {value: 0.19, source: "Table 3.1", rounding: 0.005},
              joint_A_peak: {value: 31.25, source: "Table 3.2"}, joint_B_peak: {value: 15.63, source: "Table 3.2"}, joint_C_peak: {value: 41.65, source: "Table 3.2"}, joint_D_peak: {value: 9.78, source: "Table 3.2"},
              joint_A_rms: {value: 21.86, source: "Table 3.2"}, joint_B_rms: {value: 10.86, source: "Table 3.2"}, joint_C_rms: {value: 23.84, source: "Table 3.2"}, joint_D_rms: {value: 6.20, source: "Table 3.2"},
              shaking_moment_rms: {value: 0.81, source: "Section 3.3", rounding: 0.005}}
  resonance-case2: {joint_A_peak: {value: 62.5, source: "Table 3.2"}, joint_B_peak: {value: 46.88, source: "Table 3.2"}, joint_C_peak: {value: 10.43, source: "Table 3.2"}, joint_D_peak: {value: 8.96, source: "Table 3.2"},
                    joint_A_rms: {value: 38.77, source: "Table 3.2"}, joint_B_rms: {value: 25.14, source: "Table 3.2"}, joint_C_rms: {value: 8.26, source: "Table 3.2"}, joint_D_rms: {value: 5.36, source: "Table 3.2"},
                    shaking_moment_rms: {value: 0.89, source: "Section 3.3", rounding: 0.005}}
