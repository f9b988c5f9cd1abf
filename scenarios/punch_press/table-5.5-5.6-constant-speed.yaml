name: table-5.5-5.6-constant-speed
description: >
  Punch press of Table 5.4 at a constant 17.1 rad/s, no dissipation. Assumptions that reproduce the
  published conventional values: gravity along the slider axis towards the crank (the slider above
  the crank axis, gravity along -Y of Fig. 5.10), crank centre of mass 4.5 mm from the axis (Table
  5.4 gives none; joint A's normal force fixes it), rod inertia Ixx = 6926.56 kg*mm^2 (Izz of the
  rod is about its long axis). resonance = k (m2 + m3) w^2 = 13015 N/m force-free at mid-stroke with
  the Eq. 2.61 preload; resonance-published = the same spring with 70 % of that preload, which
  reproduces the published resonance peaks (see reports/punch_press notes in README).
reproduces: Table 5.5, Table 5.6, Fig. 5.14, Fig. 5.15
mechanism:
  type: slider-crank
  crank:  {length: 50 mm, mass: 4.33 kg, inertia: 1532.18 kg*mm^2, com: 4.5 mm}
  rod:    {length: 170.13 mm, mass: 1.8 kg, inertia: 6926.56 kg*mm^2, com: 85.065 mm}
  slider: {mass: 42.71 kg}
  gravity: [-9.81 m/s^2, 0, 0]
spring: {stiffness: 13015 N/m, preload: auto}
drive: {type: constant-speed, speed: 17.1 rad/s}
simulation: {cycles: 2, samples_per_cycle: 3600}
variants:
  conventional: {spring: null}
  resonance: {}
  resonance-published: {spring: {preload: 305.65 N}}
  # least squares on all 14 resonance values of Tables 5.5-5.6 (cosim calibrate, stiffness and preload free):
  # every one within 1.6 %, but its natural frequency sqrt(k / (m2 + m3)) is 18.5 rad/s, not the 17.1 rad/s
  # of the text and Fig. 5.12 (cosim study punch_press judges it against resonance-published's values)
  resonance-two-parameter: {spring: {stiffness: 15216.8 N/m, preload: 297.89 N}}
published_reading: "the tables' x is cosim's y (across the slider axis) and their y cosim's x"
published:   # Table 5.5, Table 5.6 (published x = cosim y, across the slider axis)
  # the crank's centre of mass (4.5 mm; Table 5.4 gives none) was chosen on joint A's force across the slider
  # axis: those two values are fitted, not reproduced
  # the sense of gravity along the slider axis (the slider above the crank, towards -x: Fig. 5.13 says "towards
  # the negative Y-axis of Fig. 5.10" but not which side of the crank the slider is) was chosen on the peak torque
  # and joint A's peak along the slider axis, which the other sense puts 11 % and 39 % higher: those two are fitted
  conventional: {torque_peak: {value: 34.48, expect: fitted, fitted: &gravity "mechanism.gravity = [-9.81, 0, 0] m/s^2 (the slider above the crank), fitted on the conventional peak torque and joint A's peak along the slider axis (the other sense puts them 11 % and 39 % higher)"},
                 torque_rms: 20.14,
                 joint_A_y_peak: {value: 243.91, expect: fitted, fitted: "mechanism.crank.com = 4.5 mm, fitted on joint A's peak and RMS force across the slider axis (Table 5.4 gives none)"},
                 joint_A_x_peak: {value: 950.24, expect: fitted, fitted: *gravity},
                 joint_A_y_rms: {value: 143.61, expect: fitted, fitted: "mechanism.crank.com = 4.5 mm, fitted on joint A's peak and RMS force across the slider axis (Table 5.4 gives none)"},
                 joint_A_x_rms: 680.06, joint_B_y_peak: 238.0, joint_B_x_peak: 902.11,
                 joint_C_y_peak: 224.71, joint_C_x_peak: 863.89, joint_D_y_peak: 224.78,
                 joint_B_y_rms: 139.76, joint_B_x_rms: 647.81, joint_C_y_rms: 131.22, joint_C_x_rms: 622.67,
                 joint_D_y_rms: 131.22}
  # the text's data do not contradict each other here: the model with the documented Eq. 2.61 preload
  # simply gives less (so 'deviates', by the project's definitions; the 70 % preload fit is its own variant)
  resonance: {torque_peak: {value: 12.21, expect: deviates, cause: "the documented parameters with the Eq. 2.61 preload give 5.15 N m; the published resonance values need 70 % of that preload (variant resonance-published, fitted), which the text does not state"},
              torque_rms: {value: 6.59, expect: deviates, cause: "as the peak: the Eq. 2.61 preload gives 2.77 N m"}}
  resonance-published:
    torque_peak: {value: 12.21, expect: fitted, fitted: "spring.preload = 305.65 N, a round 70 % of Eq. 2.61, fitted on the published resonance values (Table 5.5's torques, Table 5.6's joint peaks; the text states the Eq. 2.61 preload)"}
    torque_rms: {value: 6.59, expect: fitted, fitted: "spring.preload = 305.65 N, a round 70 % of Eq. 2.61, fitted on the published resonance values (Table 5.5's torques, Table 5.6's joint peaks; the text states the Eq. 2.61 preload)"}
    joint_A_x_peak: {value: 270.18, expect: fitted, fitted: "spring.preload = 305.65 N, a round 70 % of Eq. 2.61, fitted on the published resonance values (Table 5.5's torques, Table 5.6's joint peaks; the text states the Eq. 2.61 preload)"}
    joint_B_x_peak: {value: 228.90, rounding: 0.005, expect: fitted, fitted: "spring.preload = 305.65 N, a round 70 % of Eq. 2.61, fitted on the published resonance values (Table 5.5's torques, Table 5.6's joint peaks; the text states the Eq. 2.61 preload)"}
    joint_C_x_peak: {value: 213.89, expect: fitted, fitted: "spring.preload = 305.65 N, a round 70 % of Eq. 2.61, fitted on the published resonance values (Table 5.5's torques, Table 5.6's joint peaks; the text states the Eq. 2.61 preload)"}
    joint_A_y_peak: {value: 84.29, expect: fitted, fitted: "spring.preload = 305.65 N, a round 70 % of Eq. 2.61, fitted on the published resonance values (Table 5.5's torques, Table 5.6's joint peaks; the text states the Eq. 2.61 preload)"}
    joint_B_y_peak: {value: 78.06, expect: fitted, fitted: "spring.preload = 305.65 N, a round 70 % of Eq. 2.61, fitted on the published resonance values (Table 5.5's torques, Table 5.6's joint peaks; the text states the Eq. 2.61 preload)"}
    joint_C_y_peak: {value: 64.03, expect: fitted, fitted: "spring.preload = 305.65 N, a round 70 % of Eq. 2.61, fitted on the published resonance values (Table 5.5's torques, Table 5.6's joint peaks; the text states the Eq. 2.61 preload)"}
    # Table 5.6's resonance values the preload was not chosen on: judged as predictions of that one-parameter fit
    joint_D_y_peak: 64.03
    joint_A_y_rms: {value: 46.65, expect: deviates, cause: &rms "the one-parameter preload fit matches the resonance peaks, not the RMS values, which it leaves 3-20 % low: the published resonance run differs from this model in more than the preload (its spring, or a damping the text does not state)"}
    joint_A_x_rms: {value: 172.44, expect: deviates, cause: *rms}
    joint_B_y_rms: {value: 42.68, expect: deviates, cause: *rms}
    joint_B_x_rms: {value: 147.73, expect: deviates, cause: *rms}
    joint_C_y_rms: {value: 34.17, expect: deviates, cause: *rms}
    joint_C_x_rms: {value: 148.84, expect: deviates, cause: *rms}
    joint_D_y_rms: {value: 34.17, expect: deviates, cause: *rms}
