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
# the tuning's optimum and least objective (computed_by: chapter2, `cosim study chapter2`)
published:
  base:
    optimum: {value: 8751.4, computed_by: chapter2, unit: N/m, source: "Table 2.5 (optimal stiffness, N/m)", expect: not reproducible, cause: "the five published iterates fit RMS = c |k - m w^2| with k* = 8750.0 N/m, i.e. m = 3.445 kg (Table 2.4's setup), which contradicts the stated 3.5 kg (cosim keeps 3 + 0.5 kg: its exact optimum 8890.6 N/m lies outside the published search range 8720-8770 N/m)"}
    objective_minimum: {value: 0.0012469, computed_by: chapter2, unit: N*m, source: "Table 2.5 (least RMS torque, N m)", expect: not reproducible, cause: "the five published iterates fit RMS = c |k - m w^2| with k* = 8750.0 N/m, i.e. m = 3.445 kg (Table 2.4's setup), which contradicts the stated 3.5 kg (cosim keeps 3 + 0.5 kg: its exact optimum 8890.6 N/m lies outside the published search range 8720-8770 N/m)"}
