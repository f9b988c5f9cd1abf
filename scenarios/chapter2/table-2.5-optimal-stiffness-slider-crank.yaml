name: table-2.5-optimal-stiffness-slider-crank
description: >
  Spring stiffness that minimises the RMS input torque of the slider-crank at 50.4 rad/s with a
  reciprocating mass of 3.5 kg (Table 2.5 model; Eq. 2.3 estimate 8890.6 N/m). The published
  search range 8720-8770 N/m excludes that estimate; cosim searches 8000-10000 N/m.
  Run with: cosim tune FILE.
reproduces: Table 2.5
mechanism:
  type: slider-crank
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
    optimum: {value: 8726.4, computed_by: chapter2, unit: N/m, source: "Table 2.5 (optimal stiffness, N/m)", expect: deviates, cause: "with the stated 3.5 kg the slider-crank's optimum lies at 9205 N/m, outside the published search range 8720-8770 N/m, whose lower end ADAMS' optimum 8726.4 N/m sits beside"}
    objective_minimum: {value: 1.711998, computed_by: chapter2, unit: N*m, source: "Table 2.5 (least RMS torque, N m)", expect: deviates, cause: "Table 2.3's model gives no centres of mass or gravity: cosim assumes mid-link centres and no gravity, and the slider-crank's optimum and torque follow the rod's mass distribution"}
