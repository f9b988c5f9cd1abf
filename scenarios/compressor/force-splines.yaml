name: compressor-force-splines
description: >
  The Amesim-to-ADAMS hand-off of Section 5.1.2: the compressor-stage FMU on the Table 5.2
  slider-crank at 84.69 rad/s with the relief valve at 2.5, 5, 7.5 and 10 bar (gauge). The tank
  starts at the relief setting, so the cycle is steady within a few revolutions. Run
  `cosim force-spline scenarios/compressor/force-splines.yaml --out scenarios/compressor/splines
  --allow-no-delivery` to regenerate the committed force splines. Table 5.1's perfect gas (the FMU's
  own R, gamma and constant cp), as Amesim's. At 10 bar the tank starts at 11 bar abs, the edge of what
  the stage reaches from ambient with the 62 cm^3 dead volume, and the stage delivers almost no air:
  that spline is a gas spring (the export refuses it without the flag).
reproduces: Section 5.1.2 (force splines for Fig. 5.7), Fig. 5.3b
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
simulation: {duration: 0.5 s, output_step: 0.05 ms, rtol: 1e-8, atol: 1e-10}
variants:
  relief-2.5bar: {fmus: {cylinder: {parameters: {p_crack_relief: 2.5 bar}, start: {tank.p: 3.513 bar}}}}
  relief-5bar: {fmus: {cylinder: {parameters: {p_crack_relief: 5 bar}, start: {tank.p: 6.013 bar}}}}
  relief-7.5bar: {fmus: {cylinder: {parameters: {p_crack_relief: 7.5 bar}, start: {tank.p: 8.513 bar}}}}
  relief-10bar: {fmus: {cylinder: {parameters: {p_crack_relief: 10 bar}, start: {tank.p: 11.013 bar}}}}
