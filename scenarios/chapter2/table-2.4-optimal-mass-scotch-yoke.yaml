name: table-2.4-optimal-mass-scotch-yoke
description: >
  Slider mass that minimises the RMS input torque of the scotch-yoke at 50.4 rad/s with a 8750 N/m
  spring (Table 2.4 model). Run with: cosim tune FILE.
reproduces: Table 2.4
mechanism:
  type: scotch-yoke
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
    optimum: {value: 2.9784, computed_by: chapter2, unit: kg, source: "Table 2.4 (optimal slider mass, kg)"}
    objective_minimum: {value: 1.2339, computed_by: chapter2, unit: N*m, source: "Table 2.4 (least RMS torque, N m)", expect: deviates, cause: "the Scotch-yoke's harmonic motion makes the RMS torque vanish at sqrt(k / (m2 + m3)) (Eq. 2.3), as cosim finds (round-off); ADAMS' optimizer stopped at this value and its iterates at the same optimum scatter by about 0.05 N m: the residue of its integration, not of the mechanism"}
