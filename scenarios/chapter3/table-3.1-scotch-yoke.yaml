name: table-3.1-scotch-yoke
description: >
  Table 2.1 rigid-body scotch-yoke at the resonant speed of 25 rad/s, without friction, external
  force or gravity. conventional = no spring; resonance = case-1 spring (1250 N/m, rod and
  slider supported in resonance); resonance-case2 = 625 N/m (only the slider, Table 3.2 case-2).
reproduces: Table 3.1 (input torque), Table 3.2 (joint forces), Section 3.3 (shaking moments), Fig. 3.1-3.5
mechanism:
  type: scotch-yoke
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
published:   # Table 3.1, Table 3.2, Section 3.3 (ADAMS' residuals of exact zeros given as absolute)
  # the yoke's guide C sits at its centre of mass, 75 mm from the slot (Table 2.1 gives the 150 mm length, Table 3.2
  # the joint types, neither where C is): chosen on joint C's forces, which the lever l1 / (l2 - r2) fixes
  conventional: {torque_peak: {value: 1.56, source: "Table 3.1", rounding: 0.005}, torque_rms: {value: 1.10, source: "Table 3.1", rounding: 0.005},
                 joint_A_peak: {value: 78.13, source: "Table 3.2"}, joint_B_peak: {value: 62.50, source: "Table 3.2"}, joint_D_peak: {value: 32.55, source: "Table 3.2"}, joint_E_peak: {value: 20.83, source: "Table 3.2"},
                 joint_C_peak: {value: 20.83, source: "Table 3.2", expect: fitted, fitted: &guide "mechanism.rod.com = 75 mm, the yoke's guide C, fitted on joint C's peak and RMS force (Tables 2.1 and 3.2 do not place it)"},
                 joint_C_rms: {value: 14.71, source: "Table 3.2", expect: fitted, fitted: *guide},
                 joint_A_rms: {value: 56.40, source: "Table 3.2"}, joint_B_rms: {value: 44.25, source: "Table 3.2"}, joint_D_rms: {value: 26.57, source: "Table 3.2"}, joint_E_rms: {value: 14.71, source: "Table 3.2"},
                 shaking_moment_rms: {value: 2.27, source: "Section 3.3", rounding: 0.005}}
  resonance: {joint_A_peak: {value: 15.63, source: "Table 3.2"}, joint_D_peak: {value: 31.25, source: "Table 3.2"}, joint_A_rms: {value: 15.62, source: "Table 3.2"}, joint_D_rms: {value: 22.11, source: "Table 3.2"},
              # exact zeros at resonance (Eq. 3.9: the spring carries the slider's whole inertia force), where
              # ADAMS printed its integrator's residue; rounding is half a unit of the printed last digit
              joint_B_peak: {value: 0.020, source: "Table 3.2", rounding: 0.0005, expect: deviates,
                             cause: "numerical residue: the harmonic motion at resonance leaves joint B force-free (Eq. 3.9), cosim gives 0 to round-off (1e-14 N); ADAMS' 0.020 N is its integrator's residue"},
              shaking_moment_rms: {value: 0.0013, source: "Section 3.3", rounding: 0.00005, expect: deviates,
                                   cause: "numerical residue: with joint B force-free the guide carries no normal force at resonance, so the shaking moment is 0 to round-off; ADAMS' 0.0013 N m is its integrator's residue"}}
  resonance-case2: {joint_A_peak: {value: 46.88, source: "Table 3.2"}, joint_B_peak: {value: 31.25, source: "Table 3.2"}, joint_C_peak: {value: 10.40, source: "Table 3.2"}, joint_D_peak: {value: 10.40, source: "Table 3.2"},
                    joint_A_rms: {value: 34.95, source: "Table 3.2"}, joint_B_rms: {value: 22.11, source: "Table 3.2"}, joint_C_rms: {value: 7.34, source: "Table 3.2"}, shaking_moment_rms: {value: 1.13, source: "Section 3.3", rounding: 0.005}}
