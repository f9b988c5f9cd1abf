name: table-5.3-valves
description: >
  Table 5.3's rows with the valves at constant speed: the prototype of Section 5.1.3 (crosshead, push
  rod and piston M = 3.9 kg, springs k_eq = 2.5 kN/m, the Table 5.2 crank and rod) with the
  compressor-stage FMU, its relief at 0 bar and at 1 bar, each without and with the springs, at the row's
  speed read as the motor's: the crank turns at omega_r / 2.5 through the belt (the ratio is not
  given; the VFD ramp scenario assumes the same 2.5). The rod force is the sensor of Fig. 5.8b.
reproduces: Table 5.3, Section 5.1.3 (text)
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
connections:
  - [mechanism.slider_position, cylinder.x]
  - [mechanism.slider_velocity, cylinder.v]
  - [cylinder.F_piston, mechanism.slider_force]
drive: {type: constant-speed, speed: 50.56 rad/s}
simulation: {duration: 1 s, output_step: 0.5 ms, rtol: 1e-7, atol: 1e-9}
variants:   # the crank speed is the row's omega_r / 2.5
  0bar-conventional: {spring: null, fmus: {cylinder: {parameters: {p_crack_relief: 0 bar}, start: {tank.p: 1.013 bar}}}, drive: {speed: 23.44 rad/s}}
  0bar-spring: {fmus: {cylinder: {parameters: {p_crack_relief: 0 bar}, start: {tank.p: 1.013 bar}}}, drive: {speed: 23.44 rad/s}}
  1bar-126.4-conventional: {spring: null}
  1bar-126.4-spring: {}
  1bar-141.8-conventional: {spring: null, drive: {speed: 56.72 rad/s}}
  1bar-141.8-spring: {drive: {speed: 56.72 rad/s}}
published_reading: "the table's speeds as the motor's, the crank's through the belt ratio 2.5 (not given; the table's own forces support it over the crank's); rod force on the sensor of Fig. 5.8b, negative pulls the slider"
published:   # Table 5.3, rows with the valves (rod force on the sensor of Fig. 5.8b; negative pulls the slider)
  0bar-conventional:
    rod_force_min: {value: "-134.64 N", source: "Table 5.3"}
    rod_force_max: {value: "106.08 N", source: "Table 5.3"}
    rod_force_ptp: {value: "240.72 N", source: "Table 5.3"}
  0bar-spring:
    rod_force_min: {value: "-92.08 N", source: "Table 5.3", expect: deviates, cause: &off0 "the spring setup at 23.44 rad/s of the crank (58.6 / 2.5) lies below the model's resonance (25.4 rad/s): the springs take less of the slider's inertia force there than the measurement shows"}
    rod_force_max: {value: "98.32 N", source: "Table 5.3", expect: deviates, cause: *off0}
    rod_force_ptp: {value: "190.4 N", source: "Table 5.3", expect: deviates, cause: *off0}
    resonance_motor_speed: {value: 58.6, unit: rad/s, computed_by: compressor, source: "Table 5.3", expect: deviates, cause: "with the relief at 0 bar the air adds little stiffness: the model's least swing stays near sqrt(k_eq / M) of the crank (25.4 rad/s, 63.5 rad/s of the motor with the assumed belt ratio 2.5)"}
    rod_force_ptp_reduction: {value: "20.90 %", computed_by: compressor, source: "Table 5.3", expect: deviates, cause: *off0}
  1bar-126.4-conventional:
    rod_force_min: {value: "-133.28 N", source: "Table 5.3", expect: deviates, cause: &fast "at 1 bar the rows' speeds put the crank at 50.6 and 56.7 rad/s (belt ratio 2.5), where the slider's inertia force alone swings +-500 to +-630 N (M r w^2); the measured swings (401-504 N) need a slower crank or a lighter slider: the belt ratio, and the prototype's cylinder and valves (Table 5.1's are the simulation's), are not given"}
    rod_force_max: {value: "295.04 N", source: "Table 5.3", expect: deviates, cause: *fast}
    rod_force_ptp: {value: "428.32 N", source: "Table 5.3", expect: deviates, cause: *fast}
    resonance_motor_speed: {value: 126.4, unit: rad/s, computed_by: compressor, source: "Table 5.3", expect: deviates, cause: &airspring "the model's air spring at 1 bar is weak: the springless swing is least near 12.6 rad/s of the crank, the spring setup's near 26.6; the measured 126.4 and 141.8 rad/s (50.6 and 56.7 of the crank at the assumed ratio 2.5) would need about 10 kN/m of air stiffness (M w^2 - k_eq)"}
  1bar-126.4-spring:
    rod_force_min: {value: "-84.08 N", source: "Table 5.3", expect: deviates, cause: *fast}
    rod_force_max: {value: "317.44 N", source: "Table 5.3", expect: deviates, cause: *fast}
    rod_force_ptp: {value: "401.52 N", source: "Table 5.3", expect: deviates, cause: *fast}
    rod_force_ptp_reduction: {value: "6.26 %", computed_by: compressor, source: "Table 5.3", expect: deviates, cause: *fast}
  1bar-141.8-conventional:
    rod_force_min: {value: "-181.68 N", source: "Table 5.3", expect: deviates, cause: *fast}
    rod_force_max: {value: "321.84 N", source: "Table 5.3", expect: deviates, cause: *fast}
    rod_force_ptp: {value: "503.52 N", source: "Table 5.3", expect: deviates, cause: *fast}
  1bar-141.8-spring:
    rod_force_min: {value: "-121.04 N", source: "Table 5.3", expect: deviates, cause: *fast}
    rod_force_max: {value: "300.72 N", source: "Table 5.3", expect: deviates, cause: *fast}
    rod_force_ptp: {value: "421.76 N", source: "Table 5.3", expect: deviates, cause: *fast}
    resonance_motor_speed: {value: 141.8, unit: rad/s, computed_by: compressor, source: "Table 5.3", expect: deviates, cause: *airspring}
    rod_force_ptp_reduction: {value: "16.24 %", computed_by: compressor, source: "Table 5.3", expect: deviates, cause: *fast}
    rod_force_ptp_vs_springless_at_its_resonance: {value: "1.53 %", computed_by: compressor, source: "Section 5.1.3 text (both setups at their own resonance, 1 bar)", expect: deviates, cause: *fast}
