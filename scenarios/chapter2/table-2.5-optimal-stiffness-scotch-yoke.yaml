name: table-2.5-optimal-stiffness-scotch-yoke
description: >
  Spring stiffness that minimises the RMS input torque of the scotch-yoke at 50.4 rad/s with a
  reciprocating mass of 3.5 kg (Table 2.5 model; Eq. 2.3 estimate 8890.6 N/m). The published
  search range 8720-8770 N/m excludes that estimate; cosim searches 8000-10000 N/m.
  Run with: cosim tune FILE.
reproduces: Table 2.5
mechanism:
  type: scotch-yoke
  crank:  {length: 50 mm, mass: 0.25 kg, inertia: 323.92 kg*mm^2, com: 25 mm}
  rod:    {length: 168 mm, mass: 0.5 kg, inertia: 362.17 kg*mm^2, com: 84 mm}
  slider: {mass: 3 kg}
spring: {stiffness: 8750 N/m, preload: auto}
drive: {type: constant-speed, speed: 50.4 rad/s}
simulation: {cycles: 1, samples_per_cycle: 720}
tune: {vary: spring.stiffness, bounds: [8000 N/m, 10000 N/m], minimise: torque_rms}
