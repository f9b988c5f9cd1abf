name: section-3.9-dc-motor-scotch-yoke
description: >
  Table 2.1 scotch-yoke driven by the DC shunt motor FMU of Table 3.5 (fmus/DCShuntMotor.fmu, Eqs.
  3.19-3.22), from standstill; conventional vs resonance spring 1817.98 N/m with gravity
  compensation (no gravity here), no friction or external force. The motor settles at about
  30.15 rad/s, the natural frequency sqrt(k / (m2 + m3)) of the resonance setup.
reproduces: Fig. 3.23-3.25 (angular velocity range, RMS motor torque)
mechanism:
  type: scotch-yoke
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
  conventional: {speed_min: {value: 29.98, tolerance: 0.001}, speed_max: {value: 30.33, tolerance: 0.001},
                 torque_rms: 1.61}
  resonance: {speed_min: {value: 30.15, tolerance: 0.001}, speed_max: {value: 30.16, tolerance: 0.001},
              # not a contradiction: a small constant loss in ADAMS' (undocumented) motor gives this value and leaves
              # the conventional RMS at its published 1.61 (tests/test_master.py checks the arithmetic)
              torque_rms: {value: 0.09, expect: deviates, cause: "a lossless Scotch-yoke at resonance needs no torque (Eq. 3.9; cosim: 0.001 N m of speed ripple); ADAMS' motor model is not documented: a constant loss torque of about 0.09 N m in it gives this value and leaves the conventional RMS at sqrt(1.607^2 + 0.09^2) = 1.61 N m, as published, so the two values do not contradict each other"}}
