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
published_reading: "planar joints (ADAMS' bending and overlap terms vanish in one plane); work per cycle as the net input work"
published_tolerance: 0.015
# ADAMS' bending and overlap terms, tried (issue 24): friction = mu (|F| + |T_bending| / overlap + |T_torsion| / arm)
# in the translational and cylindrical joints (Table 3.2: B cylindrical, C spherical, D translational; Table 2.1's
# 20 mm and 32 mm overlaps). With every joint in one plane the bending and torsion reactions vanish (no lever
# arm out of the plane, and the rod force passes through the slider's joint marker), so these terms add
# nothing to a planar reading. They act only if the rod's pin sits off the guide's marker: an offset e puts
# T_z = F_Cx e on the guide, adding mu |F_Cx| e / 32 mm to its friction; closing the work gaps one at a time
# (first order, from these runs) needs e = 1.50 (b-conv), 2.89 (b-res), 1.33 (d-conv) and 1.67 mm (d-res):
# about 1.5 mm would bring three within their allowance, not b-res; the text gives no offset, so it would be
# a fit on these very values: not taken.
published:   # Table 3.4 (peak, RMS torque [N m], rotational work per cycle [J], two decimals printed)
  a-conventional: {torque_peak: {value: 1.79, rounding: 0.005, same_as: table-3.1-slider-crank/conventional/torque_peak},
                  torque_rms: {value: 1.07, rounding: 0.005, same_as: table-3.1-slider-crank/conventional/torque_rms}}
  a-resonance: {torque_peak: {value: 0.33, rounding: 0.005}, torque_rms: {value: 0.19, rounding: 0.005}}
  b-conventional: {torque_peak: {value: 2.35, rounding: 0.005}, torque_rms: {value: 1.14, rounding: 0.005},
                   work_per_cycle: {value: 2.04, rounding: 0.005, expect: deviates, cause: &bending "2-7 % low: ADAMS' joint friction adds |bending moment| / overlap (Table 2.1: 32 mm translational, 20 mm cylindrical) and torsion / friction arm; with every joint in one plane those reactions vanish, and an offset of the rod's pin from the guide's marker (not given) would need 1.3-2.9 mm, a different one per row (the scenario file says how): the gap stays unexplained by the stated geometry"}}
  b-resonance: {torque_peak: {value: 0.50, rounding: 0.005},
                torque_rms: {value: 0.25, rounding: 0.005, expect: deviates, cause: *bending},
                work_per_cycle: {value: 0.94, rounding: 0.005, expect: deviates, cause: *bending}}
  c-conventional: {torque_peak: {value: 1.99, rounding: 0.005}, torque_rms: {value: 1.09, rounding: 0.005},
                   work_per_cycle: {value: 1.01, rounding: 0.005}}
  c-resonance: {torque_peak: {value: 0.68, rounding: 0.005}, torque_rms: {value: 0.28, rounding: 0.005},
                work_per_cycle: {value: 1.01, rounding: 0.005}}
  d-conventional: {torque_peak: {value: 2.57, rounding: 0.005}, torque_rms: {value: 1.23, rounding: 0.005},
                   work_per_cycle: {value: 3.08, rounding: 0.005}}
  d-resonance: {torque_peak: {value: 0.85, rounding: 0.005}, torque_rms: {value: 0.39, rounding: 0.005},
                work_per_cycle: {value: 1.96, rounding: 0.005, expect: deviates, cause: *bending}}
