name: compressor-one-cylinder
description: >
  One Table 5.2 compressor cylinder (M = 1.5 kg) coupled to a CompressorStage FMU (relief valve at
  5 bar) at 84.69 rad/s, as a one-unit machine: the reference of compressor-two-cylinder.yaml
  (the same run as scenarios/compressor/spline-vs-coupled.yaml's coupled variant).
reproduces: Section 3.10 (reference single cylinder)
mechanism:
  type: multi-slider
  units:
    c1:
      type: slider-crank
      crank:  {length: 50 mm, mass: 3.44 kg, inertia: 3327.27 kg*mm^2, com: 0 mm}
      rod:    {length: 168 mm, mass: 0.15 kg, inertia: 451.95 kg*mm^2, com: 84 mm}
      slider: {mass: 1.5 kg}
drive: {type: constant-speed, speed: 84.69 rad/s}
fmus:
  cyl1:
    path: fmus/CompressorStage.fmu
    parameters: {V_dead: 62 cm^3, x_top: 218 mm, p_crack_relief: 5 bar}
    start: {tank.p: 6.013 bar}
connections:
  - [mechanism.c1.slider_position, cyl1.x]
  - [mechanism.c1.slider_velocity, cyl1.v]
  - [cyl1.F_piston, mechanism.c1.slider_force]
simulation: {duration: 0.5 s, output_step: 0.05 ms, rtol: 1e-8, atol: 1e-10,
             keep: [crank_angle, crank_speed, torque, shaking_force_x, shaking_force_y, c1.slider_position, cyl1.p_cyl, cyl1.F_piston]}
variants:
  conventional: {}
  resonance: {mechanism: {units: {c1: {spring: {stiffness: 12.5 kN/m, preload: auto}}}}}
