name: fig-5.3-pressure-build-up
description: >
  Compressor stage of Fig. 5.2 / Table 5.1 (fmus/CompressorStage.fmu) on the Table 5.2 slider-crank
  (crank 50 mm, rod 168 mm; crankshaft with rotor as the crank, crosshead + push rod + piston as
  the 1.5 kg slider) at a constant crank speed, from ambient pressure: the tank fills until the
  relief valve (8.7 bar gauge) regulates. Dead volume 62 cm^3: the 0.62 L of Table 5.1 cannot
  reach 8.84 bar (see reports/compressor/README.md). No friction, no springs. The gas is Table 5.1's
  perfect gas (R = 287 J/kg/K, gamma = 1.4, the FMU's own values), as the dissertation's; the compressor
  study shows CoolProp's cp(T) beside it (fmus.cylinder.gas: coolprop).
reproduces: Fig. 5.3a (pressure build-up, maximum cylinder pressure), Fig. 5.3b (piston force cycle)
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
simulation: {duration: 4 s, output_step: 0.2 ms, rtol: 1e-7, atol: 1e-9}
published_reading: "pressures gauge, against Amesim's 1.013 bar reference (Table 5.1 component 16); Table 5.1's perfect gas"
published:   # Fig. 5.3 (gauge pressure, as Amesim's)
  base:
    # the dead volume was chosen on this value: it reads fitted
    cylinder_gauge_pressure_max: {value: "8.84 bar", source: "Fig. 5.3a", expect: fitted, fitted: "fmus.cylinder.parameters.V_dead = 62 cm^3, fitted on this maximum gauge pressure (Table 5.1 prints 0.62 L, which cannot exceed 1.71 bar abs)", cause: "Fig. 5.3b's 2500 N peak piston force is this pressure times the bore area, the same check"}
    tank_fill_time: {value: 0.85, computed_by: compressor, source: "Fig. 5.3a, text", expect: deviates,
                     cause: "time to 8.6 bar gauge; the speed of Amesim's prime mover is not given (Table 5.1 footnote): at 84.69 rad/s the 1 L tank needs about 3 s"}
