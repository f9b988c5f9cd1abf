name: section-5.1.3-vfd-ramp
description: >
  The prototype's test of Section 5.1.3: the compressor (crosshead, push rod and piston M = 3.9 kg,
  springs k_eq = 2.5 kN/m) driven through a belt and pulley (speed ratio 2.5, not given in the text)
  by the induction-motor/VFD FMU with a linear frequency ramp (5 to 40 Hz at 2 Hz/s), the
  compressor-stage FMU loading the piston with the relief valve at 1 bar. The connecting-rod force
  over the speed sweep shows the resonance region (Fig. 5.9); Table 5.3's rows are compared at constant
  speed in table-5.3-no-valves.yaml and table-5.3-valves.yaml.
reproduces: Section 5.1.3, Fig. 5.9 (trends)
mechanism:
  type: slider-crank
  crank:  {length: 50 mm, mass: 3.44 kg, inertia: 3327.27 kg*mm^2, com: 0 mm}
  rod:    {length: 168 mm, mass: 0.15 kg, inertia: 451.95 kg*mm^2, com: 84 mm}
  slider: {mass: 3.9 kg}
spring: {stiffness: 2.5 kN/m, preload: auto}
fmus:
  cylinder:
    path: fmus/CompressorStage.fmu
    parameters: {V_dead: 62 cm^3, x_top: 218 mm, p_crack_relief: 1 bar}
    start: {tank.p: 2.013 bar}
  motor:
    path: fmus/InductionMotorVFD.fmu
    parameters: {ratio: 2.5, f_start: 5 Hz, f_target: 40 Hz, ramp: 2 Hz/s}
connections:
  - [mechanism.slider_position, cylinder.x]
  - [mechanism.slider_velocity, cylinder.v]
  - [cylinder.F_piston, mechanism.slider_force]
  - [mechanism.crank_speed, motor.w]
  - [motor.tau, mechanism.crank_torque]
drive: {type: torque, initial_speed: 0 rad/s}
# rtol 1e-6: the ramp's least rod-force swing (26.774 rad/s, -11.92 %) is the same as with 1e-7 to 1e-6
# relative (measured), at 0.7x the run time
simulation: {duration: 18 s, output_step: 1 ms, rtol: 1e-6, atol: 1e-8,
             keep: [crank_angle, crank_speed, torque, drive_torque, rod_force, motor.P_el, cylinder.p_cyl]}
variants:
  conventional: {spring: null}
  resonance: {}
