name: table-2.2-scotch-yoke
description: >
  Conventional (springless) Table 2.1 scotch-yoke at 25 rad/s in four orientations to gravity:
  vertical = gravity along -x (slider axis), horizontal = along -y (in the plane, across the
  slider axis), inclined = 45 deg between -x and -z (the tilted-plane case of Section 2.4,
  chosen because it matches the published inclined values: declared fitted).
reproduces: Table 2.2, Fig. 2.14
mechanism:
  type: scotch-yoke
  crank:  {length: 50 mm, mass: 1 kg, inertia: 1 kg*mm^2, com: 25 mm}
  rod:    {length: 150 mm, mass: 1 kg, inertia: 1 kg*mm^2, com: 75 mm}
  slider: {mass: 1 kg}
  gravity: [0, 0, 0]
drive: {type: constant-speed, speed: 25 rad/s}
simulation: {cycles: 2, samples_per_cycle: 3600}
variants:
  no-gravity: {}
  vertical: {mechanism: {gravity: [-9.81 m/s^2, 0, 0]}}
  horizontal: {mechanism: {gravity: [0, -9.81 m/s^2, 0]}}
  inclined: {mechanism: {gravity: [-6.9367 m/s^2, 0, -6.9367 m/s^2]}}
published_reading: "horizontal: gravity along -y; inclined: gravity at 45 deg between -x and -z (fitted)"
published_tolerance: 0.015
published:   # Table 2.2 (two decimals printed)
  no-gravity: {torque_peak: {value: 1.56, rounding: 0.005, same_as: table-3.1-scotch-yoke/conventional/torque_peak},
              torque_rms: {value: 1.10, rounding: 0.005, same_as: table-3.1-scotch-yoke/conventional/torque_rms}}
  vertical: {torque_peak: {value: 2.48, rounding: 0.005}, torque_rms: {value: 1.40, rounding: 0.005}}
  horizontal: {torque_peak: {value: 1.74, rounding: 0.005}, torque_rms: {value: 1.11, rounding: 0.005}}
  inclined:
    torque_peak: {value: 2.20, rounding: 0.005, expect: fitted,
                  fitted: "the inclined plane: gravity at 45 deg between -x and -z (the XZ plane of Fig. 2.8, whose text names components along -X and -Z), chosen on these two values; Section 2.4's other reading, 45 deg in the slider's XY plane (Fig. 2.15), misses the peak torque"}
    torque_rms: {value: 1.26, rounding: 0.005, expect: fitted,
                 fitted: "the inclined plane: gravity at 45 deg between -x and -z (the XZ plane of Fig. 2.8, whose text names components along -X and -Z), chosen on these two values; Section 2.4's other reading, 45 deg in the slider's XY plane (Fig. 2.15), misses the peak torque"}
