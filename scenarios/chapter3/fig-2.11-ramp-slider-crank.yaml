name: fig-2.11-ramp-slider-crank
description: >
  Table 2.1 slider-crank under a crank speed ramp of 1 rad/s^2 from 0 to 50 rad/s, without friction,
  external force or gravity; conventional vs spring of 1250 N/m. The torque envelope narrows
  near the natural frequency (25 rad/s by Eq. 2.3; shifted for the slider-crank, Fig. 2.10).
reproduces: Fig. 2.10, Fig. 2.11, Fig. 2.12
mechanism:
  type: slider-crank
  crank:  {length: 50 mm, mass: 1 kg, inertia: 1 kg*mm^2, com: 25 mm}
  rod:    {length: 150 mm, mass: 1 kg, inertia: 1 kg*mm^2, com: 75 mm}
  slider: {mass: 1 kg}
spring: {stiffness: 1250 N/m, preload: auto}
drive: {type: ramp, acceleration: 1 rad/s^2, initial_speed: 0 rad/s, final_speed: 50 rad/s}
simulation: {output_step: 1 ms, keep: [crank_angle, crank_speed, torque, power, slider_position, slider_velocity,
                                     spring_force, kinetic_energy, potential_energy]}
variants:
  conventional: {spring: null}
  resonance: {}
