"""Connection cycles and algebraic loops (tests/data/gain_me: y = k u + b feeds u through, z = x, x' = u
does not): found from the model structure, settled to a fixed point, a loop that does not contract
named in one clear error."""

import textwrap

import numpy as np
import pytest

import cosim
from conftest import MECHANISM_YAML
from cosim.errors import SimulationError

SCENARIO = textwrap.dedent("""\
    name: loop
    {mechanism}fmus:
    {fmus}
    connections:
    {connections}
    drive: {{type: constant-speed, speed: 25 rad/s}}
    simulation: {{duration: 1 s, output_step: 1 ms, rtol: 1e-10, atol: 1e-12}}
    """)


def load(tmp_path, gain, connections, k=0.5, second=False):
    fmus = f"  a: {{path: {gain}, parameters: {{k: {k}, b: 1}}}}"
    if second:
        fmus += f"\n  b: {{path: {gain}, parameters: {{k: 0.25, b: 2}}}}"
    path = tmp_path / "loop.yaml"
    path.write_text(SCENARIO.format(mechanism=MECHANISM_YAML, fmus=fmus, connections=connections))
    return cosim.load(path)


def test_an_output_wired_to_its_own_input_through_a_state_is_no_algebraic_loop(tmp_path, gain_fmu):
    """z = x with x' = u = z: x = e^t exactly (no feed-through, so the cycle settles in one pass)."""
    scenario = load(tmp_path, gain_fmu, "  - [a.z, a.u]")
    assert scenario.system().plan.algebraic_loops == []
    run = scenario.run()
    assert run.complete and "algebraic_loops" not in run.info
    np.testing.assert_allclose(run.series["a.z"], np.exp(run.series["time"]), rtol=1e-8)


def test_a_self_loop_through_feed_through_is_solved(tmp_path, gain_fmu):
    """y = k y + b: y = b / (1 - k) = 2 at every instant; x' = u = y: x = 1 + 2 t."""
    scenario = load(tmp_path, gain_fmu, "  - [a.y, a.u]")
    assert scenario.system().plan.algebraic_loops == [["a.u", "a.y", "a.u"]]
    run = scenario.run()
    assert run.complete and run.info["algebraic_loops"] == ["a.u -> a.y -> a.u"]
    np.testing.assert_allclose(run.series["a.y"], 2.0, rtol=1e-12)
    np.testing.assert_allclose(run.series["a.z"], 1 + 2 * run.series["time"], rtol=1e-9)


def test_a_loop_through_two_fmus_is_solved(tmp_path, gain_fmu):
    """y_a = 0.5 y_b + 1 and y_b = 0.25 y_a + 2: y_a = 2 / 0.875 + ... = (1 + 0.5 * 2) / (1 - 0.125)."""
    run = load(tmp_path, gain_fmu, "  - [a.y, b.u]\n  - [b.y, a.u]", second=True).run()
    assert run.complete
    y_a = (1 + 0.5 * 2) / (1 - 0.5 * 0.25)
    np.testing.assert_allclose(run.series["a.y"], y_a, rtol=1e-12)
    np.testing.assert_allclose(run.series["b.y"], 0.25 * y_a + 2, rtol=1e-12)


def test_a_loop_that_does_not_contract_is_one_clear_error_naming_its_chain(tmp_path, gain_fmu):
    with pytest.raises(SimulationError, match=r"the algebraic loop a.u -> a.y -> a.u did not converge at t = 0 s"):
        load(tmp_path, gain_fmu, "  - [a.y, a.u]", k=2).run()
