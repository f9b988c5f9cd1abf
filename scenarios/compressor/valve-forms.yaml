name: valve-forms
description: >
  The Fig. 5.3 compressor stage (relief 8.7 bar, 84.69 rad/s, dead volume 62 cm^3) with its check and
  relief valves in the two forms the Modelica package has: smooth (fmus/CompressorStage.fmu, the valves'
  static characteristics evaluated continuously, no events) and switching (fmus/CompressorStageSwitching.fmu,
  each valve a discrete open/closed state with a 200 Pa hysteresis band, switched at FMI state events).
  The first second of the pressure build-up, and the same with the relief valve at 2 bar so that it
  opens and closes every revolution; the compressor study compares their figures.
mechanism:
  type: slider-crank
  crank:  {length: 50 mm, mass: 3.44 kg, inertia: 3327.27 kg*mm^2, com: 0 mm}
  rod:    {length: 168 mm, mass: 0.15 kg, inertia: 451.95 kg*mm^2, com: 84 mm}
  slider: {mass: 1.5 kg}
fmus:
  cylinder:
    path: fmus/CompressorStage.fmu
    parameters: {V_dead: 62 cm^3, x_top: 218 mm, p_crack_relief: 8.7 bar}
connections:
  - [mechanism.slider_position, cylinder.x]
  - [mechanism.slider_velocity, cylinder.v]
  - [cylinder.F_piston, mechanism.slider_force]
drive: {type: constant-speed, speed: 84.69 rad/s}
simulation: {duration: 1 s, output_step: 0.2 ms, rtol: 1e-7, atol: 1e-9}
variants:
  smooth: {}
  switching:
    fmus: {cylinder: {path: fmus/CompressorStageSwitching.fmu, parameters: {dp_hysteresis: 200 Pa}}}
  smooth-relief-2bar:
    fmus: {cylinder: {parameters: {p_crack_relief: 2 bar}}}
  switching-relief-2bar:
    fmus: {cylinder: {path: fmus/CompressorStageSwitching.fmu, parameters: {dp_hysteresis: 200 Pa, p_crack_relief: 2 bar}}}
