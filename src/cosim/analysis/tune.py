"""Design tuning: minimise a summary metric over one parameter (Tables 2.3-2.5).

The dissertation used MSC ADS (modified method of feasible directions); cosim uses scipy's
bounded Brent minimiser on the same objective (RMS input torque by default) and reports the
natural-frequency estimate of Eq. 2.3 / 3.7 beside the optimum.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from scipy.optimize import minimize_scalar

from ..assemble import build_variant
from ..errors import RunError, ScenarioError
from ..scenario.loader import removed_message
from ..scenario.schema import unit_key, validated_si
from .sweep import SweepPoint, SweepSetup, canonical, evaluate_point, get_path

TUNABLE = ("drive.speed", "mechanism.slider.mass", "spring.stiffness")


def si_value(setup: SweepSetup, variant: str, path: str, value: Any) -> float:
    """The SI value the schema gives `value` at `path` (for bounds written with units)."""
    system, spec, problems = build_variant(variant, setup.variant_raw(SweepPoint(variant, ((path, value),))),
                                           setup.path.parent)
    if system is None:
        raise ScenarioError([f"{setup.path}: {path} = {value!r}: {p}" for p in problems])
    dumped = spec.model_dump()
    units = list(dumped["mechanism"].get("units") or [])
    return float(validated_si(path, get_path(dumped, unit_key(path, units))))  # a layout's key: off the unit it sets


def estimate(setup: SweepSetup, variant: str, path: str, optimum: float,
             fixed: tuple[tuple[str, Any], ...] = ()) -> float | None:
    """Eq. 2.3 / 3.7 estimate of the optimum: w = sqrt(k / (m2 + m3)) solved for the varied parameter."""
    point = SweepPoint(variant, fixed + ((path, optimum),))
    system, _, _ = build_variant(variant, setup.variant_raw(point), setup.path.parent)
    if system is None or system.multi_slider or system.mechanism.spring is None:
        return None  # a multi-slider machine's optimum has no one-unit estimate
    k, m2, m = system.mechanism.spring.stiffness, system.mechanism.rod.mass, system.mechanism.reciprocating_mass
    speed = getattr(system.drive, "speed", None)
    if path == "drive.speed":
        return math.sqrt(k / m)
    if speed is None:
        return None
    if path == "mechanism.slider.mass":
        return k / speed ** 2 - m2
    if path == "spring.stiffness":
        return m * speed ** 2
    return None


def tune(setup: SweepSetup, variant: str, parameter: str, bounds: tuple[Any, Any],
         objective: str = "torque_rms", xatol: float = 1e-6, fixed: tuple[tuple[str, Any], ...] = ()) -> dict:
    """Minimise `objective` over `parameter` within `bounds` for one variant, with the other scenario
    keys `fixed` set as given (key, value) pairs; xatol is relative to the span. A variant that removes
    the parameter's section (`spring: null` for spring.stiffness) has no optimum: the record then holds
    `optimum` None and `not_applicable`, saying why, and nothing runs."""
    path = canonical(parameter)
    section = setup.removed(variant, path)
    if section is not None:
        return {"parameter": path, "optimum": None, "objective": objective, "value": None, "estimate": None,
                "not_applicable": removed_message(path, section)}
    lo, hi = (si_value(setup, variant, path, b) for b in bounds)
    if not lo < hi:
        raise ScenarioError([f"{setup.path}: tune bounds: expected lower < upper, got {bounds}"])
    inside = lo + (hi - lo) / math.pi  # a value between the bounds that no integer key takes
    try:
        si_value(setup, variant, path, inside)
    except ScenarioError as exc:
        raise ScenarioError([f"{setup.path}: {path}: a tuning varies a real number between the bounds, and "
                             f"{inside:.6g} is refused ({exc.lines[0].rsplit(': ', 1)[-1]})"]) from None
    evaluations: list[tuple[float, float]] = []

    def f(x: float) -> float:
        point = SweepPoint(variant, fixed + ((path, float(x)),))
        r = evaluate_point(str(setup.path), setup.variant_raw(point), point)
        if r.error is not None:
            raise RunError(f"{setup.path}: variant {variant!r} at {path} = {x:.6g}: {r.error}")
        if objective not in r.metrics:
            raise ScenarioError([f"{setup.path}: objective {objective!r} is not a metric; have {sorted(r.metrics)}"])
        evaluations.append((float(x), r.metrics[objective]))
        return r.metrics[objective]

    # Brent's tolerance is xatol of the span searched; a span many times the optimum (bounds 1-1e9 rad/s)
    # would leave the optimum known to less than its own size (537 rad/s for 47.7), so the search is repeated
    # inside the bracket the last one left (it holds the minimum of a unimodal objective: fminbound ends
    # with a bracket under 4/3 of its tolerance) until the span is within 10 times the optimum
    a, b, converged = lo, hi, True
    for _ in range(6):
        tol = xatol * (b - a)
        res = minimize_scalar(f, bounds=(a, b), method="bounded", options={"xatol": tol, "maxiter": 200})
        converged &= bool(res.success)
        x = float(res.x)
        if b - a <= 10 * abs(x) or b - a <= 3 * tol:
            break
        a, b = max(lo, x - 3 * tol), min(hi, x + 3 * tol)
    return {"parameter": path, "optimum": x, "objective": objective, "value": float(res.fun),
            "estimate": estimate(setup, variant, path, x, fixed), "bounds": [lo, hi],
            # the last search's tolerance, with fminbound's own relative part (sqrt(eps) |x|, in its tol1 / 3)
            "on_bound": on_bound(x, lo, hi, (tol + 3 * math.sqrt(np.finfo(float).eps) * abs(x)) / (hi - lo)),
            "evaluations": len(evaluations), "converged": converged}


def on_bound(x: float, lo: float, hi: float, xatol: float = 1e-6) -> str | None:
    """"lower" or "upper" when the bounded minimiser's result `x` lies at a bound of [lo, hi], within
    ten times its tolerance `xatol` (relative to the span): the bounded Brent method never evaluates a
    bound itself, it closes in on it to about xatol when the objective still falls there, so such an
    optimum is the bound and the true minimum may lie beyond it. None for an interior optimum."""
    near = 10 * xatol * (hi - lo)
    return "lower" if x - lo <= near else "upper" if hi - x <= near else None
