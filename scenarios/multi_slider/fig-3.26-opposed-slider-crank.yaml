name: fig-3.26-opposed-slider-crank
description: >
  Fig. 3.26: four Table 2.1 slider-cranks on one crankshaft, four horizontally opposed (banks 0, 180, 0, 180 deg), adjacent throws 180 deg apart, under a crank speed ramp of
  1 rad/s^2 from 0 to 50 rad/s, without friction, external force or gravity; no springs (red) against a
  spring of 1250 N/m on every slider (blue). The text reads the resonance (the narrowest input-torque
  range) near 32 rad/s for the slider-crank and 25 rad/s for the Scotch-yoke.
reproduces: Fig. 3.26
mechanism:
  type: multi-slider
  layout:
    type: opposed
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
