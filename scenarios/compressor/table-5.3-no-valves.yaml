name: table-5.3-no-valves
description: >
  Table 5.3's first row ("w/o valves"): the prototype of Section 5.1.3 (crosshead, push rod and
  piston M = 3.9 kg, springs k_eq = 2.5 kN/m, the Table 5.2 crank and rod) with no air load, without
  and with the springs, at the row's speed read as the motor's: the crank turns at omega_r / 2.5 through the belt (the ratio is not
  given; the VFD ramp scenario assumes the same 2.5). The rod force is the sensor of Fig. 5.8b.
reproduces: Table 5.3 (w/o valves), Section 5.1.3 (text)
mechanism:
  type: slider-crank
  crank:  {length: 50 mm, mass: 3.44 kg, inertia: 3327.27 kg*mm^2, com: 0 mm}
  rod:    {length: 168 mm, mass: 0.15 kg, inertia: 451.95 kg*mm^2, com: 84 mm}
  slider: {mass: 3.9 kg}
spring: {stiffness: 2.5 kN/m, preload: auto}
drive: {type: constant-speed, speed: 22.6 rad/s}
simulation: {cycles: 2, samples_per_cycle: 1440}
variants:   # the crank speed is the row's omega_r / 2.5
  conventional: {spring: null}
  spring: {}
published_reading: "the table's speeds as the motor's, the crank's through the belt ratio 2.5 (not given; the table's own forces support it over the crank's); rod force on the sensor of Fig. 5.8b, negative pulls the slider"
published:   # Table 5.3, row "w/o valves" (rod force on the sensor of Fig. 5.8b; negative pulls the slider)
  conventional:
    rod_force_min: {value: "-99.84 N", source: "Table 5.3", expect: deviates, cause: &asym "the measured pulling and pushing forces are nearly equal (|F_min| / F_max = 1.07 w/o spring); the model's slider-crank, with Table 5.2's 50 mm crank and 168 mm rod (r / l = 0.30), pulls harder at TDC than it pushes at BDC (1.8 : 1): the prototype's rod, guide friction and sensor mounting are not given"}
    rod_force_max: {value: "93.2 N", source: "Table 5.3", expect: deviates, cause: *asym}
    rod_force_ptp: {value: "193.04 N", source: "Table 5.3", expect: deviates, cause: "4 % above: the swing of the slider's inertia force at the crank speed the assumed belt ratio 2.5 gives (2 M r w^2 = 199 N at 22.6 rad/s); the ratio is not given, and the same swing read at 56.5 rad/s of the crank would be 6.5 times the measured one"}
  spring:
    rod_force_min: {value: "-43.92 N", source: "Table 5.3", expect: deviates, cause: *asym}
    rod_force_max: {value: "32.64 N", source: "Table 5.3", expect: deviates, cause: *asym}
    rod_force_ptp: {value: "76.56 N", source: "Table 5.3", expect: deviates, cause: &offres "the model's resonance (least swing) is at 25.3 rad/s of the crank, the row's speed 22.6 rad/s (56.5 / 2.5): the spring setup is measured off the model's resonance"}
    resonance_motor_speed: {value: 56.5, unit: rad/s, computed_by: compressor, source: "Table 5.3", expect: deviates, cause: "the model's least swing is at sqrt(k_eq / M) of the crank (25.3 rad/s), 63.3 rad/s of the motor with the assumed belt ratio 2.5; the measured 56.5 rad/s would need a ratio of 2.23, or a larger M or a softer k_eq than stated"}
    rod_force_ptp_reduction: {value: "60.34 %", computed_by: compressor, source: "Table 5.3", expect: deviates, cause: *offres}
