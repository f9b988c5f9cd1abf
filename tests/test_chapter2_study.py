"""`cosim study chapter2`: the Section 2.5 optimisations by `cosim tune` beside Tables 2.3-2.5, each
published optimum and least torque with the verdict its evidence supports."""

import pytest

from cosim.report.studies import study_builder

SCENARIOS = ["chapter2/table-2.3-optimal-speed-slider-crank.yaml", "chapter2/table-2.3-optimal-speed-scotch-yoke.yaml",
             "chapter2/table-2.4-optimal-mass-slider-crank.yaml", "chapter2/table-2.4-optimal-mass-scotch-yoke.yaml",
             "chapter2/table-2.5-optimal-stiffness-slider-crank.yaml",
             "chapter2/table-2.5-optimal-stiffness-scotch-yoke.yaml"]


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    return study_builder("chapter2")(tmp_path_factory.mktemp("chapter2"), progress=False)


def check_study_verdicts(rows, relative: str) -> None:
    name = relative.split("/")[-1].removesuffix(".yaml")
    mine = [r for r in rows if r.source == name]
    assert len(mine) == 2, relative  # the optimum and the least RMS torque
    wrong = [f"{r.metric}: {r.verdict} vs {r.expect} ({r.explanation})" for r in mine if not r.consistent]
    assert not wrong, wrong
    assert all(r.explanation != "UNEXPLAINED" and r.tolerance <= 0.02 for r in mine)
    from test_published import check_fits
    check_fits(mine)


@pytest.mark.parametrize("relative", SCENARIOS)
def test_tables_2_3_to_2_5_get_the_verdicts_their_evidence_supports(report, relative):
    check_study_verdicts(report.rows, relative)


def test_the_scotch_yoke_optima_are_eq_2_3_exactly(report):
    """Its harmonic motion: the RMS torque vanishes at k = (m2 + m3) w^2 (round-off only), where ADAMS
    reports a residue of about 1.3 N m."""
    sy = {r.source: r for r in report.rows if "scotch-yoke" in r.source and r.metric == "objective_minimum"}
    assert all(r.simulated < 1e-4 for r in sy.values())
