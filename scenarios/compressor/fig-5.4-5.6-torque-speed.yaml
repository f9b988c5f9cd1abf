name: fig-5.4-5.6-torque-speed
description: >
  Table 5.2 slider-crank of the compressor without load and without dissipation, M = 1.5 kg
  (crosshead, push rod and piston), conventional vs two springs of 6.25 kN/m between crosshead and
  frame (12.5 kN/m in parallel; the interpretation that reproduces the text's 84.69 rad/s, see
  reports/compressor/README.md). Constant 84.69 rad/s; `cosim sweep` maps torque and positive power vs speed
  (Figs. 5.4, 5.6), `cosim tune` finds the resonant speed.
reproduces: Fig. 5.4 (torque vs speed), Fig. 5.5 (torque and power over a cycle at 84.69 rad/s), Fig. 5.6 (positive power demand)
mechanism:
  type: slider-crank
  crank:  {length: 50 mm, mass: 3.44 kg, inertia: 3327.27 kg*mm^2, com: 0 mm}
  rod:    {length: 168 mm, mass: 0.15 kg, inertia: 451.95 kg*mm^2, com: 84 mm}
  slider: {mass: 1.5 kg}
spring: {stiffness: 12.5 kN/m, preload: auto}
drive: {type: constant-speed, speed: 84.69 rad/s}
simulation: {cycles: 2, samples_per_cycle: 1440}
variants:
  conventional: {spring: null}
  resonance: {}
sweep: {parameters: {drive.speed: "10:150:1 rad/s"}, metrics: [torque_rms, torque_peak, power_positive_mean]}
tune: {vary: drive.speed, bounds: [40 rad/s, 120 rad/s], minimise: torque_rms, variants: [resonance]}
published_reading: "M = 1.5 kg as the whole slider (crosshead, rod end and piston), the two 6.25 kN/m springs in parallel; resonance as the RMS-torque minimum; the text's powers as the peak instantaneous positive power"
published:   # Figs. 5.4-5.6 (the text: "approximately 300 W", "around 1400 W")
  resonance:
    resonant_speed: {value: 84.69, computed_by: compressor, source: "Fig. 5.4, text", expect: deviates,
                     cause: "the RMS-torque minimum with M = 1.5 kg as the whole slider and two 6.25 kN/m springs in parallel (Eq. 2.3: sqrt(12500 / 1.65) = 87.0 rad/s, the rod's rotation shifts it down); the masses ADAMS computed from geometry for the other parts are not given"}
    power_peak: {value: 300, source: "Fig. 5.6b, text: approximately 300 W (peak instantaneous positive power)", expect: deviates, cause: "the MBD model's parts beyond Table 5.2's list had masses ADAMS computed from geometry (not given); read off the plot as 'approximately'"}
  conventional:
    power_peak: {value: 1400, source: "Fig. 5.6a, text: around 1400 W at the same speed", expect: deviates, cause: "the MBD model's parts beyond Table 5.2's list had masses ADAMS computed from geometry (not given); read off the plot as 'approximately'"}
