name: spline-vs-coupled
description: >
  The hand-off checked: the Table 5.2 slider-crank (M = 1.5 kg, no springs) at 84.69 rad/s with the
  relief valve at 5 bar, driven once fully coupled to the compressor-stage FMU and once by the
  force spline exported from that coupled run (scenarios/compressor/splines/relief-5bar.csv).
reproduces: Section 5.1.2 (Amesim-to-ADAMS spline hand-off)
mechanism:
  type: slider-crank
  crank:  {length: 50 mm, mass: 3.44 kg, inertia: 3327.27 kg*mm^2, com: 0 mm}
  rod:    {length: 168 mm, mass: 0.15 kg, inertia: 451.95 kg*mm^2, com: 84 mm}
  slider: {mass: 1.5 kg}
drive: {type: constant-speed, speed: 84.69 rad/s}
simulation: {cycles: 2, samples_per_cycle: 1440}
variants:
  spline:
    load: {type: spline, file: splines/relief-5bar.csv}
  coupled:
    fmus:
      cylinder:
        path: fmus/CompressorStage.fmu
        parameters: {V_dead: 62 cm^3, x_top: 218 mm, p_crack_relief: 5 bar}
        start: {tank.p: 6.013 bar}
    connections:
      - [mechanism.slider_position, cylinder.x]
      - [mechanism.slider_velocity, cylinder.v]
      - [cylinder.F_piston, mechanism.slider_force]
    simulation: {duration: 0.5 s, output_step: 0.05 ms, rtol: 1e-8, atol: 1e-10}
