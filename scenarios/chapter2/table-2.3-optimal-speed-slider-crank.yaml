name: table-2.3-optimal-speed-slider-crank
description: >
  Crank speed that minimises the RMS input torque of the slider-crank with a 8750 N/m spring
  (Table 2.3 model: l1 50 mm, l2 168 mm, crank 0.25 kg, rod 0.5 kg, slider 3 kg, Izz as listed;
  centres of mass assumed mid-link). Run with: cosim tune FILE (uses the tune: section).
reproduces: Table 2.3, Fig. 2.17
mechanism:
  type: slider-crank
  crank:  {length: 50 mm, mass: 0.25 kg, inertia: 323.92 kg*mm^2, com: 25 mm}
  rod:    {length: 168 mm, mass: 0.5 kg, inertia: 362.17 kg*mm^2, com: 84 mm}
  slider: {mass: 3 kg}
spring: {stiffness: 8750 N/m, preload: auto}
drive: {type: constant-speed, speed: 50 rad/s}
simulation: {cycles: 1, samples_per_cycle: 720}
tune: {vary: drive.speed, bounds: [1 rad/s, 80 rad/s], minimise: torque_rms}
sweep: {parameters: {drive.speed: "2:80:0.5 rad/s"}, metrics: [torque_rms, torque_peak]}
# the tuning's optimum and least objective (computed_by: chapter2, `cosim study chapter2`)
published:
  base:
    optimum: {value: 47.67, computed_by: chapter2, unit: rad/s, source: "Table 2.3 (optimal crank speed, rad/s)"}
    objective_minimum: {value: 2.4536, computed_by: chapter2, unit: N*m, source: "Table 2.3 (least RMS torque, N m)", expect: deviates, cause: "Table 2.3's model gives no centres of mass or gravity: cosim assumes mid-link centres and no gravity, and the slider-crank's optimum and torque follow the rod's mass distribution"}
