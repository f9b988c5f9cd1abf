name: section-3.9-dc-motor-slider-crank
description: >
  Table 2.1 slider-crank driven by the DC shunt motor FMU of Table 3.5 (fmus/DCShuntMotor.fmu, Eqs.
  3.19-3.22), from standstill; conventional vs resonance spring 1817.98 N/m with gravity
  compensation (no gravity here), no friction or external force. The motor settles at about
  30.15 rad/s, the natural frequency sqrt(k / (m2 + m3)) of the resonance setup.
reproduces: Fig. 3.23-3.25 (angular velocity range, RMS motor torque)
mechanism:
  type: slider-crank
  crank:  {length: 50 mm, mass: 1 kg, inertia: 1 kg*mm^2, com: 25 mm}
  rod:    {length: 150 mm, mass: 1 kg, inertia: 1 kg*mm^2, com: 75 mm}
  slider: {mass: 1 kg}
spring: {stiffness: 1817.98 N/m, preload: auto}
fmus:
  motor: {path: fmus/DCShuntMotor.fmu}
connections:
  - [mechanism.crank_speed, motor.w]
  - [motor.tau, mechanism.crank_torque]
drive: {type: torque, initial_speed: 0 rad/s}
simulation: {duration: 3 s, output_step: 0.5 ms, rtol: 1e-9}
variants:
  conventional: {spring: null}
  resonance: {}
published_reading: "speed range read off Fig. 3.24 (0.03 rad/s), RMS motor torque off Fig. 3.25"
published:   # Fig. 3.24 speed range (0.03 rad/s), Fig. 3.25 RMS motor torque
  conventional: {speed_min: {value: 29.96, tolerance: 0.001}, speed_max: {value: 30.35, tolerance: 0.001},
                 torque_rms: {value: 1.49, expect: deviates, cause: "motor model inside ADAMS not documented"}}
  resonance: {speed_min: {value: 30.11, tolerance: 0.001}, speed_max: {value: 30.19, tolerance: 0.001},
              torque_rms: {value: 0.31, expect: deviates, cause: "motor model inside ADAMS not documented"}}
