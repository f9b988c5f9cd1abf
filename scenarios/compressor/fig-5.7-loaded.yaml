name: fig-5.7-loaded
description: >
  The compressor slider-crank with M = 3 kg, driven by the piston force splines of
  scenarios/compressor/splines (relief 2.5-10 bar, from the compressor-stage FMU), conventional vs
  two 6.25 kN/m springs, no dissipation. The air compression acts as a spring: the springless setup
  also has a torque minimum. `cosim sweep` maps torque vs speed; `cosim tune` finds each setup's
  resonant speed.
reproduces: Fig. 5.7
mechanism:
  type: slider-crank
  crank:  {length: 50 mm, mass: 3.44 kg, inertia: 3327.27 kg*mm^2, com: 0 mm}
  rod:    {length: 168 mm, mass: 0.15 kg, inertia: 451.95 kg*mm^2, com: 84 mm}
  slider: {mass: 3 kg}
spring: {stiffness: 12.5 kN/m, preload: auto}
load: {type: spline, file: splines/relief-5bar.csv}
drive: {type: constant-speed, speed: 60 rad/s}
simulation: {cycles: 2, samples_per_cycle: 1440}
variants:
  2.5bar-conventional: {spring: null, load: {file: splines/relief-2.5bar.csv}}
  2.5bar-resonance: {load: {file: splines/relief-2.5bar.csv}}
  5bar-conventional: {spring: null}
  5bar-resonance: {}
  7.5bar-conventional: {spring: null, load: {file: splines/relief-7.5bar.csv}}
  7.5bar-resonance: {load: {file: splines/relief-7.5bar.csv}}
  10bar-conventional: {spring: null, load: {file: splines/relief-10bar.csv}}
  10bar-resonance: {load: {file: splines/relief-10bar.csv}}
sweep: {parameters: {drive.speed: "10:200:2 rad/s"}, metrics: [torque_rms, torque_peak, power_positive_mean]}
tune: {vary: drive.speed, bounds: [20 rad/s, 200 rad/s], minimise: torque_rms}
