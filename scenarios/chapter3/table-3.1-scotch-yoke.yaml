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
