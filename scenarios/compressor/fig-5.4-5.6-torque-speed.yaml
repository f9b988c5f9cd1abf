name: fig-5.4-5.6-torque-speed
description: >
  Table 5.2 slider-crank of the compressor without load and without dissipation, M = 1.5 kg
  (crosshead, push rod and piston), conventional vs two springs of 6.25 kN/m between crosshead and
  frame (12.5 kN/m in parallel; the interpretation that reproduces the text's 84.69 rad/s, see
  reports/compressor/README.md). Constant 84.69 rad/s; `cosim sweep` maps torque and positive power vs speed
  (Figs. 5.4, 5.6), `cosim tune` finds the resonant speed.
reproduces: Fig. 5.4 (torque vs speed), Fig. 5.5 (torque and power over a cycle at 84.69 rad/s), Fig. 5.6 (positive power demand)
mechanism:
  type: slider-crank
  crank:  {length: 50 mm, mass: 3.44 kg, inertia: 3327.27 kg*mm^2, com: 0 mm}
  rod:    {length: 168 mm, mass: 0.15 kg, inertia: 12.76 kg*mm^2, com: 84 mm}
  slider: {mass: 1.5 kg}
spring: {stiffness: 12.5 kN/m, preload: auto}
drive: {type: constant-speed, speed: 84.69 rad/s}
simulation: {cycles: 2, samples_per_cycle: 1440}
variants:
  conventional: {spring: null}
  resonance: {}
sweep: {parameters: {drive.speed: "10:150:1 rad/s"}, metrics: [torque_rms, torque_peak, power_positive_mean]}
tune: {vary: drive.speed, bounds: [40 rad/s, 120 rad/s], minimise: torque_rms, variants: [resonance]}
