name: table-3.4-scotch-yoke
description: >
  Table 2.1 scotch-yoke at 25 rad/s with joint friction (Coulomb, pin and ball radius 10 mm of
  Table 2.1) and viscous damping on the slider, cases a-d of Table 3.4, conventional and
  resonance (1250 N/m).
reproduces: Table 3.4, Fig. 3.12
mechanism:
  type: scotch-yoke
  crank:  {length: 50 mm, mass: 1 kg, inertia: 1 kg*mm^2, com: 25 mm}
  rod:    {length: 150 mm, mass: 1 kg, inertia: 1 kg*mm^2, com: 75 mm}
  slider: {mass: 1 kg, damping: 0 N*s/m}
spring: {stiffness: 1250 N/m, preload: auto}
drive: {type: constant-speed, speed: 25 rad/s}
simulation: {cycles: 2, samples_per_cycle: 3600}
variants:
  a-conventional: {spring: null}
  a-resonance: {}
  b-conventional: {spring: null, friction: {static: 0.5, dynamic: 0.25, pin_radius: 10 mm}}
  b-resonance: {friction: {static: 0.5, dynamic: 0.25, pin_radius: 10 mm}}
  c-conventional: {spring: null, mechanism: {slider: {damping: 5 N*s/m}}}
  c-resonance: {mechanism: {slider: {damping: 5 N*s/m}}}
  d-conventional: {spring: null, mechanism: {slider: {damping: 5 N*s/m}}, friction: {static: 0.5, dynamic: 0.25, pin_radius: 10 mm}}
  d-resonance: {mechanism: {slider: {damping: 5 N*s/m}}, friction: {static: 0.5, dynamic: 0.25, pin_radius: 10 mm}}
