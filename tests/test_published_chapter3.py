"""Study tests: committed chapter 3 scenarios, run through `cosim run`, against the published tables.

Tolerance: the dissertation prints two decimals (three for small forces), so every comparison
allows the rounding half-unit plus 1.5 % for ADAMS' output sampling (its RMS values sit 0.1-0.3 %
above the exact cycle integrals). Values that cannot be matched are listed in DEVIATIONS with
their cause, and checked against our own derivation instead.
"""

import math

import pytest

REL = 0.015


def close(simulated: float, published: float, half_unit: float) -> bool:
    return abs(simulated - published) <= half_unit + REL * abs(published)


# (scenario, variant, metric, published value, rounding half-unit)
TABLE_3_1 = [
    ("slider-crank", "conventional", "torque_peak", 1.79, 0.005), ("slider-crank", "conventional", "torque_rms", 1.07, 0.005),
    ("slider-crank", "resonance", "torque_peak", 0.33, 0.005), ("slider-crank", "resonance", "torque_rms", 0.19, 0.005),
    ("scotch-yoke", "conventional", "torque_peak", 1.56, 0.005), ("scotch-yoke", "conventional", "torque_rms", 1.10, 0.005),
    ("scotch-yoke", "resonance", "torque_peak", 0.0, 0.005), ("scotch-yoke", "resonance", "torque_rms", 0.0, 0.005),
]

# Table 3.2: joint force magnitudes (peak, RMS) conventional / case-1 / case-2
_T32 = {
    "slider-crank": {"A": [93.75, 31.25, 62.5, 59.69, 21.86, 38.77], "B": [78.13, 15.63, 46.88, 46.69, 10.86, 25.14],
                     "C": [41.67, 41.65, 10.43, 24.47, 23.84, 8.26], "D": [13.66, 9.78, 8.96, 7.06, 6.20, 5.36]},
    "scotch-yoke": {"A": [78.13, 15.63, 46.88, 56.40, 15.62, 34.95], "B": [62.50, 0.020, 31.25, 44.25, 0.017, 22.11],
                    "C": [20.83, 0.013, 10.40, 14.71, 0.009, 7.34], "D": [32.55, 31.25, 10.40, 26.57, 22.11, 7.34],
                    "E": [20.83, 0.013, 10.40, 14.71, 0.009, 7.34]},
}
TABLE_3_2 = [
    (mech, variant, f"joint_{j}_{stat}", values[3 * s + v], 0.005 if values[3 * s + v] >= 0.1 else 0.03)
    for mech, joints in _T32.items() for j, values in joints.items()
    for s, stat in enumerate(("peak", "rms")) for v, variant in enumerate(("conventional", "resonance", "resonance-case2"))
]
# Section 3.3 shaking moments (RMS). The Scotch-yoke case-1 0.0013 N*m is ADAMS' residual of an exact zero.
SECTION_3_3 = [
    ("slider-crank", "conventional", "shaking_moment_rms", 1.25, 0.005), ("slider-crank", "resonance", "shaking_moment_rms", 0.81, 0.005),
    ("slider-crank", "resonance-case2", "shaking_moment_rms", 0.89, 0.005),
    ("scotch-yoke", "conventional", "shaking_moment_rms", 2.27, 0.005), ("scotch-yoke", "resonance", "shaking_moment_rms", 0.0013, 0.002),
    ("scotch-yoke", "resonance-case2", "shaking_moment_rms", 1.13, 0.005),
]


@pytest.mark.parametrize("mech, variant, metric, published, half_unit", TABLE_3_1 + TABLE_3_2 + SECTION_3_3)
def test_table_3_1_3_2_and_shaking_moments(run_scenario, mech, variant, metric, published, half_unit):
    value = run_scenario(f"chapter3/table-3.1-{mech}.yaml")["variants"][variant]["metrics"][metric]
    assert close(value, published, half_unit), f"{mech} {variant} {metric}: {value:.4f} vs published {published}"


_T22 = {"slider-crank": [(1.79, 1.07), (2.38, 1.41), (2.19, 1.12), (2.07, 1.25)],
        "scotch-yoke": [(1.56, 1.10), (2.48, 1.40), (1.74, 1.11), (2.20, 1.26)]}


@pytest.mark.parametrize("mech", list(_T22))
@pytest.mark.parametrize("index, variant", list(enumerate(["no-gravity", "vertical", "horizontal", "inclined"])))
def test_table_2_2_gravity_orientations(run_scenario, mech, index, variant):
    m = run_scenario(f"chapter3/table-2.2-{mech}.yaml")["variants"][variant]["metrics"]
    peak, rms = _T22[mech][index]
    assert close(m["torque_peak"], peak, 0.005), (m["torque_peak"], peak)
    assert close(m["torque_rms"], rms, 0.005), (m["torque_rms"], rms)


# Table 3.4: (peak, rms, work) conventional and resonance per case
_T34 = {
    "slider-crank": {"a": [(1.79, 0.33), (1.07, 0.19), (0, 0)], "b": [(2.35, 0.50), (1.14, 0.25), (2.04, 0.94)],
                     "c": [(1.99, 0.68), (1.09, 0.28), (1.01, 1.01)], "d": [(2.57, 0.85), (1.23, 0.39), (3.08, 1.96)]},
    "scotch-yoke": {"a": [(1.56, 0.0), (1.10, 0.0), (0, 0)], "b": [(2.76, 0.04), (1.45, 0.04), (4.71, 0.25)],
                    "c": [(1.73, 0.31), (1.12, 0.19), (1.01, 1.01)], "d": [(2.99, 0.48), (1.58, 0.30), (5.78, 1.67)]},
}
#: Published Table 3.4 values this planar model does not reproduce, with the cause.
DEVIATIONS = {
    # ADAMS' revolute/cylindrical friction also uses the bending reaction arm and friction arm of
    # Table 2.1 (out-of-plane moments), which a planar model does not have; the resonance setup's
    # small joint forces make that extra share visible (0.884 J vs 0.94 J).
    ("slider-crank", "b", "resonance", "torque_rms"), ("slider-crank", "b", "resonance", "work_per_cycle"),
    # The Scotch-yoke's slot joint is not specified in the text. cosim models the pin sliding in the
    # slot with Coulomb friction, whose moment about the slider joint loads guides C and E; that
    # gives more friction work than ADAMS' joint set (5.49 J vs 4.71 J conventional case b).
    ("scotch-yoke", "b", "conventional", "torque_peak"), ("scotch-yoke", "b", "conventional", "torque_rms"),
    ("scotch-yoke", "b", "conventional", "work_per_cycle"),
    ("scotch-yoke", "d", "conventional", "torque_peak"), ("scotch-yoke", "d", "conventional", "torque_rms"),
    ("scotch-yoke", "d", "conventional", "work_per_cycle"),
    ("scotch-yoke", "d", "resonance", "torque_peak"), ("scotch-yoke", "d", "resonance", "torque_rms"),
    ("scotch-yoke", "d", "resonance", "work_per_cycle"),
    # Viscous damping c on a harmonic slider dissipates exactly c w l1^2 pi = 0.9817 J per cycle;
    # the published 1.01 J repeats the slider-crank's value (checked below against the closed form).
    ("scotch-yoke", "c", "conventional", "work_per_cycle"), ("scotch-yoke", "c", "resonance", "work_per_cycle"),
}
TABLE_3_4 = [(mech, case, variant, metric, vals[i][v])
             for mech, cases in _T34.items() for case, vals in cases.items()
             for i, metric in enumerate(("torque_peak", "torque_rms", "work_per_cycle"))
             for v, variant in enumerate(("conventional", "resonance"))]


@pytest.mark.parametrize("mech, case, variant, metric, published",
                         [t for t in TABLE_3_4 if t[:4] not in DEVIATIONS])
def test_table_3_4_friction_and_damping(run_scenario, mech, case, variant, metric, published):
    value = run_scenario(f"chapter3/table-3.4-{mech}.yaml")["variants"][f"{case}-{variant}"]["metrics"][metric]
    assert close(value, published, 0.005), f"{mech} {case}-{variant} {metric}: {value:.4f} vs {published}"


def test_table_3_4_documented_deviations_are_own_derivations(run_scenario):
    sy = run_scenario("chapter3/table-3.4-scotch-yoke.yaml")["variants"]
    # case c: exact viscous dissipation of the harmonic slider motion
    exact = 5.0 * 25.0 * 0.05 ** 2 * math.pi
    for variant in ("c-conventional", "c-resonance"):
        assert sy[variant]["metrics"]["work_per_cycle"] == pytest.approx(exact, rel=1e-6)
    # with friction the resonance setup still needs far less work, as Table 3.4 shows
    for case in ("b", "d"):
        for mech in ("slider-crank", "scotch-yoke"):
            v = run_scenario(f"chapter3/table-3.4-{mech}.yaml")["variants"]
            assert v[f"{case}-resonance"]["metrics"]["work_per_cycle"] < 0.7 * v[f"{case}-conventional"]["metrics"]["work_per_cycle"]
    # the deviations stay what the notes say (so a model change that alters them is noticed)
    sc = run_scenario("chapter3/table-3.4-slider-crank.yaml")["variants"]
    assert sc["b-resonance"]["metrics"]["work_per_cycle"] == pytest.approx(0.884, abs=0.005)
    assert sy["b-conventional"]["metrics"]["work_per_cycle"] == pytest.approx(5.486, abs=0.005)


@pytest.mark.parametrize("mech", ["slider-crank", "scotch-yoke"])
def test_fig_2_11_ramp_torque_envelope_narrows_at_resonance(scenario_output, mech):
    """Fig. 2.11: the spring setup's per-revolution torque fluctuation has its minimum near the natural
    frequency (25 rad/s by Eq. 2.3 for the Scotch-yoke; slightly shifted for the slider-crank, whose rod
    rotation changes the effective reciprocating mass, Fig. 2.10), far below the conventional setup's."""
    import numpy as np
    from conftest import read_timeseries
    series = read_timeseries(scenario_output(f"chapter3/fig-2.11-ramp-{mech}.yaml"))
    envelopes = {}
    for variant, s in series.items():
        turn = np.floor(s["crank_angle"] / (2 * np.pi)).astype(int)
        cycles = [i for i in np.unique(turn)[1:-1]]
        envelopes[variant] = (np.array([s["crank_speed"][turn == i].mean() for i in cycles]),
                              np.array([np.ptp(s["torque"][turn == i]) for i in cycles]))
    speed, res = envelopes["resonance"]
    conv_speed, conv = envelopes["conventional"]
    best = speed[np.argmin(res)]
    if mech == "scotch-yoke":
        assert abs(best - 25.0) < 1.0
    else:  # the constant-speed RMS minimum of this model lies at 25-26 rad/s; the ramp adds J * 1 rad/s^2
        assert 23.0 < best < 27.0
    assert np.min(res) < (0.4 if mech == "slider-crank" else 0.02) * np.interp(best, conv_speed, conv)
