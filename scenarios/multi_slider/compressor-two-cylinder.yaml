name: compressor-two-cylinder
description: >
  Two Table 5.2 compressor cylinders on one crankshaft, each slider-crank (M = 1.5 kg) coupled to its
  own CompressorStage FMU (relief valve at 5 bar, its own tank), at 84.69 rad/s: horizontally opposed
  (banks 0 and 180 deg, throws 0 and 180 deg: the pistons move in opposite directions) and a 90 deg V
  (one crank pin), without springs and with the compressor's 12.5 kN/m on each crosshead (Section 5.1).
  One crankshaft: Table 5.2's crank (3.44 kg, centre of mass on the axis) is the crankshaft's inertia,
  so the units' crank throws carry no mass of their own.
  Beside compressor-one-cylinder.yaml: the free-air delivery is twice one cylinder's, the torques
  and the shaking forces are the layouts' own.
reproduces: Section 3.10 (multi-cylinder extension of the Section 5.1 compressor)
mechanism:
  type: multi-slider
  crankshaft: {inertia: 3327.27 kg*mm^2}
  layout:
    type: opposed
    count: 2
    pitch: 80 mm
    unit:
      type: slider-crank
      crank:  {length: 50 mm, mass: 0 kg, inertia: 0 kg*mm^2, com: 0 mm}
      rod:    {length: 168 mm, mass: 0.15 kg, inertia: 451.95 kg*mm^2, com: 84 mm}
      slider: {mass: 1.5 kg}
drive: {type: constant-speed, speed: 84.69 rad/s}
fmus:
  cyl1: &cylinder
    path: fmus/CompressorStage.fmu
    parameters: {V_dead: 62 cm^3, x_top: 218 mm, p_crack_relief: 5 bar}
    start: {tank.p: 6.013 bar}
  cyl2: *cylinder
connections:
  - [mechanism.c1.slider_position, cyl1.x]
  - [mechanism.c1.slider_velocity, cyl1.v]
  - [cyl1.F_piston, mechanism.c1.slider_force]
  - [mechanism.c2.slider_position, cyl2.x]
  - [mechanism.c2.slider_velocity, cyl2.v]
  - [cyl2.F_piston, mechanism.c2.slider_force]
simulation: {duration: 0.5 s, output_step: 0.05 ms, rtol: 1e-8, atol: 1e-10,
             keep: [crank_angle, crank_speed, torque, shaking_force_x, shaking_force_y, c1.slider_position,
                    c2.slider_position, cyl1.p_cyl, cyl2.p_cyl, cyl1.F_piston, cyl2.F_piston]}
variants:
  opposed-conventional: {}
  opposed-resonance: {mechanism: {layout: {unit: {spring: {stiffness: 12.5 kN/m, preload: auto}}}}}
  v90-conventional: {mechanism: {layout: {type: V, angle: 90 deg}}}
  v90-resonance: {mechanism: {layout: {type: V, angle: 90 deg, unit: {spring: {stiffness: 12.5 kN/m, preload: auto}}}}}
