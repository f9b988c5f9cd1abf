name: fig-3.26-in-line-scotch-yoke
description: >
  Fig. 3.26: four Table 2.1 scotch-yokes on one crankshaft, four in line, adjacent throws 180 deg apart (0, 180, 0, 180 deg), under a crank speed ramp of
  1 rad/s^2 from 0 to 50 rad/s, without friction, external force or gravity; no springs (red) against a
  spring of 1250 N/m on every slider (blue). The text reads the resonance (the narrowest input-torque
  range) near 32 rad/s for the slider-crank and 25 rad/s for the Scotch-yoke.
reproduces: Fig. 3.26
mechanism:
  type: multi-slider
  layout:
    type: in-line
    count: 4
    pitch: 60 mm
    unit:
      type: scotch-yoke
      crank:  {length: 50 mm, mass: 1 kg, inertia: 1 kg*mm^2, com: 25 mm}
      rod:    {length: 150 mm, mass: 1 kg, inertia: 1 kg*mm^2, com: 75 mm}
      slider: {mass: 1 kg}
      spring: {stiffness: 1250 N/m, preload: auto}
drive: {type: ramp, acceleration: 1 rad/s^2, initial_speed: 0 rad/s, final_speed: 50 rad/s}
simulation: {output_step: 1 ms, keep: [crank_angle, crank_speed, crank_acceleration, torque, power]}
variants:
  conventional: {mechanism: {layout: {unit: {spring: null}}}}
  resonance: {}
published_reading: "resonance as the ramp speed of the narrowest per-revolution torque range (the figure's envelope)"
published:   # Section 3.10's text on Fig. 3.26 (one value per kind; the opposed layout is in the study report)
  resonance:
    resonance_speed: {value: 25, rounding: 1, computed_by: multi_slider, source: "Section 3.10, text: approximately 25 rad/s (Fig. 3.26)"}
