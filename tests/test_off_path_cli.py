"""Issue 34, one step off the committed paths on the command line: run, sweep, tune, force-spline, report,
reproduce and build-fmus as a demanding user types them, and what signals, full disks and killed runs leave
behind. Each case asserts its class: a wrong number is never reported as complete, nothing is lost or left
half-written, and bad input is one line with exit 2 naming the file or option, the key and what is expected."""

import json
import textwrap

import pytest

from conftest import MECHANISM_YAML, SCENARIOS, run_cli

GOOD = "name: offpath\n" + MECHANISM_YAML + textwrap.dedent("""\
    spring: {stiffness: 1250 N/m, preload: auto}
    drive: {type: constant-speed, speed: 25 rad/s}
    simulation: {cycles: 2}
    variants:
      conventional: {spring: null}
      resonance: {}
    """)
YOKE = str(SCENARIOS / "chapter3/table-3.1-scotch-yoke.yaml")
TABLE_2_3 = str(SCENARIOS / "chapter2/table-2.3-optimal-speed-slider-crank.yaml")


def one_line(proc, code, *fragments):
    err = proc.stderr.strip()
    assert proc.returncode == code, (proc.returncode, err)
    assert "Traceback" not in err and "internal error" not in err, err
    assert len(err.splitlines()) == 1, err
    for fragment in fragments:
        assert fragment in err, err
    return err


# ---------------------------------------------------------------- tune: never a wrong optimum reported as one
def test_tune_over_bounds_far_wider_than_the_optimum_finds_it():
    """Bounds 1 rad/s to 1e9 rad/s: Brent's tolerance, relative to the span, was 1000 rad/s, and cosim
    printed 'optimum 537.345, torque_rms 941.7' (WRONG: the committed bounds give 48.1481, 1.55394). The
    search is repeated inside the bracket it left: the same optimum as the committed bounds to 1e-5."""
    wide = run_cli("tune", TABLE_2_3, "--vary", "drive.speed", "--bounds", "1rad/s", "1e9rad/s")
    committed = run_cli("tune", TABLE_2_3)
    assert wide.returncode == 0 and committed.returncode == 0, (wide.stderr, committed.stderr)
    value = lambda out: float(out.split("optimum ")[1].split()[0])  # noqa: E731
    assert value(committed.stdout) == pytest.approx(48.1481, abs=1e-4)
    assert value(wide.stdout) == pytest.approx(value(committed.stdout), rel=1e-5)


def test_tune_whose_optimum_is_a_bound_says_so(tmp_path):
    """Bounds 1-10 rad/s hold no minimum (it is at 48 rad/s): the least value is the upper bound, which was
    printed as 'optimum 10' with exit 0 (WRONG). Now one line says it is the bound, exit 1, and tune.json
    has on_bound: upper."""
    proc = run_cli("tune", TABLE_2_3, "--vary", "drive.speed", "--bounds", "1rad/s", "10rad/s", "--out", str(tmp_path))
    one_line(proc, 1, TABLE_2_3, "the optimum is the upper bound 10 (SI) of drive.speed", "widen --bounds")
    record = json.loads((tmp_path / "tune.json").read_text())["variants"]["base"]
    assert record["on_bound"] == "upper" and record["optimum"] == pytest.approx(10, abs=1e-4)


@pytest.mark.parametrize("key, fragment", [
    ("simulation.cycles", "Input should be a valid integer"),  # was exit 1 after a run, no file named
    ("name", "expected a name"),
    ("description", "valid string"),
])
def test_tune_of_a_key_that_is_not_a_real_number(key, fragment):
    proc = run_cli("tune", TABLE_2_3, "--vary", key, "--bounds", "1", "5")
    one_line(proc, 2, TABLE_2_3, f"{key}: a tuning varies a real number between the bounds", fragment)
