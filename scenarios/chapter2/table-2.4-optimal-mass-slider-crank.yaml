name: table-2.4-optimal-mass-slider-crank
description: >
  Slider mass that minimises the RMS input torque of the slider-crank at 50.4 rad/s with a 8750 N/m
  spring (Table 2.4 model). Run with: cosim tune FILE.
reproduces: Table 2.4
mechanism:
  type: slider-crank
  crank:  {length: 50 mm, mass: 0.25 kg, inertia: 323.92 kg*mm^2, com: 25 mm}
  rod:    {length: 168 mm, mass: 0.5 kg, inertia: 362.17 kg*mm^2, com: 84 mm}
  slider: {mass: 3 kg}
spring: {stiffness: 8750 N/m, preload: auto}
drive: {type: constant-speed, speed: 50.4 rad/s}
simulation: {cycles: 1, samples_per_cycle: 720}
tune: {vary: slider.mass, bounds: [0.25 kg, 5 kg], minimise: torque_rms}
# the tuning's optimum and least objective (computed_by: chapter2, `cosim study chapter2`)
published:
  base:
    optimum: {value: 2.7680, computed_by: chapter2, unit: kg, source: "Table 2.4 (optimal slider mass, kg)", expect: deviates, cause: "Table 2.3's model gives no centres of mass or gravity: cosim assumes mid-link centres and no gravity, and the slider-crank's optimum and torque follow the rod's mass distribution"}
    objective_minimum: {value: 2.0467, computed_by: chapter2, unit: N*m, source: "Table 2.4 (least RMS torque, N m)", expect: deviates, cause: "Table 2.3's model gives no centres of mass or gravity: cosim assumes mid-link centres and no gravity, and the slider-crank's optimum and torque follow the rod's mass distribution"}
