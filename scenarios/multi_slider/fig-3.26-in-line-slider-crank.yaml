name: fig-3.26-in-line-slider-crank
description: >
  Fig. 3.26: four Table 2.1 slider-cranks on one crankshaft, four in line, adjacent throws 180 deg apart (0, 180, 0, 180 deg), under a crank speed ramp of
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
      type: slider-crank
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
    resonance_speed: {value: 32, rounding: 1, computed_by: multi_slider, source: "Section 3.10, text: approximately 32 rad/s (Fig. 3.26)",
                      expect: deviates,
                      cause: "Fig. 3.26's bodies are only 'similar' to Table 2.1's; with Table 2.1's, the four in-line slider-cranks' torque range is narrowest at 26.4 rad/s (opposed: 24.4 rad/s, as one unit), above the Scotch-yoke's 24.9 rad/s as the text says but not by 7 rad/s; the narrowest RMS and peak torque fall at the same speed, and a rod inertia 2000x Table 2.1's moves it by 0.7 rad/s only"}
