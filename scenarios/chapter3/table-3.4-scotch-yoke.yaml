name: table-3.4-scotch-yoke
description: >
  Table 2.1 scotch-yoke at 25 rad/s with joint friction (Coulomb, pin and ball radius 10 mm of
  Table 2.1) and viscous damping on the slider, cases a-d of Table 3.4, conventional and
  resonance (1250 N/m). The friction follows the joint types Table 3.2 names: A revolute (pin radius),
  B cylindrical (the pin slides in the slot and turns in it: sliding friction and rotation friction on
  the 10 mm pin radius), C in-line (an ADAMS joint primitive, which carries no friction), D spherical
  (no relative motion), E translational (sliding friction).
reproduces: Table 3.4, Fig. 3.12
mechanism:
  type: scotch-yoke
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
  b-conventional: {spring: null, friction: &joints {static: 0.5, dynamic: 0.25, pin_radius: 10 mm, joints: {B: {radius: 10 mm}, C: {static: 0, dynamic: 0}}}}
  b-resonance: {friction: *joints}
  c-conventional: {spring: null, mechanism: {slider: {damping: 5 N*s/m}}}
  c-resonance: {mechanism: {slider: {damping: 5 N*s/m}}}
  d-conventional: {spring: null, mechanism: {slider: {damping: 5 N*s/m}}, friction: *joints}
  d-resonance: {mechanism: {slider: {damping: 5 N*s/m}}, friction: *joints}
published_reading: "friction in the joint types Table 3.2 names: A revolute and B cylindrical on the 10 mm pin radius (B also sliding), C in-line without friction, E translational sliding; work per cycle as the net input work"
published_tolerance: 0.015
published:   # Table 3.4 (peak, RMS torque [N m], rotational work per cycle [J], two decimals printed)
  a-conventional: {torque_peak: {value: 1.56, rounding: 0.005, same_as: table-3.1-scotch-yoke/conventional/torque_peak},
                  torque_rms: {value: 1.10, rounding: 0.005, same_as: table-3.1-scotch-yoke/conventional/torque_rms}}
  b-conventional: {torque_peak: {value: 2.76, rounding: 0.005}, torque_rms: {value: 1.45, rounding: 0.005},
                   work_per_cycle: {value: 4.71, rounding: 0.005}}
  b-resonance: {torque_peak: {value: 0.04, rounding: 0.005}, torque_rms: {value: 0.04, rounding: 0.005},
                work_per_cycle: {value: 0.25, rounding: 0.005}}
  c-conventional: {torque_peak: {value: 1.73, rounding: 0.005}, torque_rms: {value: 1.12, rounding: 0.005},
                   work_per_cycle: {value: 1.01, expect: not reproducible, cause: "the row contradicts its own data: the stated 5 N s/m on the slider (the text: in the spring element's damper), 25 rad/s and the 50 mm crank fix a Scotch-yoke's viscous dissipation at c w pi l1^2 = 0.982 J whatever its masses, since its slider moves harmonically; 1.01 J is the slider-crank's c w pi l1^2 (1 + (l1 / l2)^2 / 4) = 1.009 J, repeated"}}
  c-resonance: {torque_peak: {value: 0.31, rounding: 0.005}, torque_rms: {value: 0.19, rounding: 0.005},
                work_per_cycle: {value: 1.01, expect: not reproducible, cause: "the row contradicts itself: at resonance the harmonic motion leaves the damping torque c w^2 l1^2 sin^2 alpha alone, so the work is its peak times pi, 0.31 pi = 0.97 J (0.99 J at the rounding's edge 0.315 N m), never 1.01 J; the exact dissipation is c w l1^2 pi = 0.982 J"}}
  d-conventional: {torque_peak: {value: 2.99, rounding: 0.005}, torque_rms: {value: 1.58, rounding: 0.005},
                   work_per_cycle: {value: 5.78, rounding: 0.005}}
  d-resonance: {torque_peak: {value: 0.48, rounding: 0.005}, torque_rms: {value: 0.30, rounding: 0.005},
                work_per_cycle: {value: 1.67, rounding: 0.005}}
