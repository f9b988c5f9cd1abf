name: section-3.9-linear-motor-scotch-yoke
description: >
  Table 2.1 scotch-yoke driven by the steady-state characteristic of the Table 3.5 DC shunt motor
  (Eqs. 3.19-3.22 without armature inductance): K*phi = z p phi / (2 pi a) = 1.5915 V*s,
  no-load speed E_s / (K phi) = 30.159 rad/s, stall torque K phi E_s / R_a = 381.97 N*m.
  conventional vs resonance spring 1817.98 N/m (natural frequency 30.15 rad/s). Monolithic
  reference for the FMU-coupled Section 3.9 runs.
reproduces: Fig. 3.23-3.25 (angular velocity range and RMS motor torque)
mechanism:
  type: scotch-yoke
  crank:  {length: 50 mm, mass: 1 kg, inertia: 1 kg*mm^2, com: 25 mm}
  rod:    {length: 150 mm, mass: 1 kg, inertia: 1 kg*mm^2, com: 75 mm}
  slider: {mass: 1 kg}
spring: {stiffness: 1817.98 N/m, preload: auto}
drive: {type: torque, stall_torque: 381.97 N*m, no_load_speed: 30.159 rad/s, initial_speed: 0 rad/s}
simulation: {duration: 3 s, output_step: 0.5 ms, rtol: 1e-9}
variants:
  conventional: {spring: null}
  resonance: {}
