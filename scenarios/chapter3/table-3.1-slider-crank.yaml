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
  conventional: {torque_peak: {value: 1.79, rounding: 0.005}, torque_rms: {value: 1.07, rounding: 0.005},
                 joint_A_peak: 93.75, joint_B_peak: 78.13, joint_C_peak: 41.67, joint_D_peak: 13.66,
                 joint_A_rms: 59.69, joint_B_rms: 46.69, joint_C_rms: 24.47, joint_D_rms: 7.06,
                 shaking_moment_rms: {value: 1.25, rounding: 0.005}}
  resonance: {torque_peak: {value: 0.33, rounding: 0.005}, torque_rms: {value: 0.19, rounding: 0.005},
              joint_A_peak: 31.25, joint_B_peak: 15.63, joint_C_peak: 41.65, joint_D_peak: 9.78,
              joint_A_rms: 21.86, joint_B_rms: 10.86, joint_C_rms: 23.84, joint_D_rms: 6.20,
              shaking_moment_rms: {value: 0.81, rounding: 0.005}}
  resonance-case2: {joint_A_peak: 62.5, joint_B_peak: 46.88, joint_C_peak: 10.43, joint_D_peak: 8.96,
                    joint_A_rms: 38.77, joint_B_rms: 25.14, joint_C_rms: 8.26, joint_D_rms: 5.36,
                    shaking_moment_rms: {value: 0.89, rounding: 0.005}}
