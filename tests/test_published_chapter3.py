"""Chapter 3 results against independent derivations (the published values themselves live in the
scenarios' `published:` sections and are checked, with their verdicts, by tests/test_published.py)."""

import math

import pytest

def test_table_3_4_documented_deviations_are_own_derivations(run_scenario):
    sy = run_scenario("chapter3/table-3.4-scotch-yoke.yaml")["variants"]
    # case c: exact viscous dissipation of the harmonic slider motion
    exact = 5.0 * 25.0 * 0.05 ** 2 * math.pi
    for variant in ("c-conventional", "c-resonance"):
        assert sy[variant]["metrics"]["work_per_cycle"] == pytest.approx(exact, rel=1e-6)
    # the slider-crank's slider is not harmonic: c w pi r^2 (1 + (r/l)^2 / 4) to second order, the 1.01 J that
    # Table 3.4 prints for both mechanisms (the Scotch-yoke's repeats it: its 'not reproducible')
    sc = run_scenario("chapter3/table-3.4-slider-crank.yaml")["variants"]
    for variant in ("c-conventional", "c-resonance"):
        assert sc[variant]["metrics"]["work_per_cycle"] == pytest.approx(exact * (1 + (0.05 / 0.15) ** 2 / 4), rel=2e-3)
    # with friction the resonance setup still needs far less work, as Table 3.4 shows
    for case in ("b", "d"):
        for mech in ("slider-crank", "scotch-yoke"):
            v = run_scenario(f"chapter3/table-3.4-{mech}.yaml")["variants"]
            assert v[f"{case}-resonance"]["metrics"]["work_per_cycle"] < 0.7 * v[f"{case}-conventional"]["metrics"]["work_per_cycle"]


@pytest.mark.parametrize("mech", ["slider-crank", "scotch-yoke"])
def test_fig_2_11_ramp_torque_envelope_narrows_at_resonance(mech):
    """Fig. 2.11: the spring setup's per-revolution torque fluctuation has its minimum near the natural
    frequency (25 rad/s by Eq. 2.3 for the Scotch-yoke; slightly shifted for the slider-crank, whose rod
    rotation changes the effective reciprocating mass, Fig. 2.10), far below the conventional setup's."""
    import numpy as np
    from conftest import run_committed
    from cosim.results.series import per_revolution
    envelopes = {v: per_revolution(r.series, "torque", np.ptp)
                 for v, r in run_committed(f"chapter3/fig-2.11-ramp-{mech}.yaml")[1].items()}
    speed, res = envelopes["resonance"]
    conv_speed, conv = envelopes["conventional"]
    best = speed[np.argmin(res)]
    if mech == "scotch-yoke":
        assert abs(best - 25.0) < 1.0
    else:  # the constant-speed RMS minimum of this model lies at 25-26 rad/s; the ramp adds J * 1 rad/s^2
        assert 23.0 < best < 27.0
    assert np.min(res) < (0.4 if mech == "slider-crank" else 0.02) * np.interp(best, conv_speed, conv)
