"""`cosim design`: the design method of Fig. 4.13 / Section 6.2 from a scenario's `design:` section to
a spring that can be ordered. SI units throughout; the record is what design.json holds.

Steps, in order, each recorded with its numbers:
1. the external load (from a run of the machine without spring at the target speed);
2. the target speed;
3. the reciprocating mass m2 + m3, plus a third of the springs' own mass (iterated);
4. the stiffness: Eq. 2.3 (k = m w^2), then the minimum of `design.minimise` by `cosim tune`;
5. the preload (Eq. 2.61 for 'auto'), the travel, the spring forces, force reversal and the
   arrangement it needs, and the EN 13906-1 spring (cosim.analysis.spring);
6. operation at the target speed against the machine without spring; body stresses (Section 3.4)
   when `design.bodies` gives sections; the production tolerances; the operating window.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..assemble import build_variant
from ..errors import InputError, RunError, ScenarioError
from ..mechanism.registry import JOINTS
from ..results.metrics import metric_names
from ..scenario.loader import removed_message
from ..progress import progress_bar
from ..spring_materials import rate_tolerance
from .spring import Duty, Limits, SpringDesign, choose, search
from .sweep import SweepPoint, SweepSetup, parse_values, run_points
from .tune import tune

#: spring-mass iterations of the tuning (step 3 <-> 5) and their tolerance on the moving mass (relative)
MAX_ITERATIONS, MASS_TOLERANCE = 8, 1e-4
#: metrics compared between the machine with and without spring
COMPARED = ("torque_peak", "torque_rms", "power_positive_mean", "power_rms", "power_peak",
            "shaking_force_peak", "shaking_moment_rms")


class NoSpringError(RunError):
    """No spring passes every check; the design record (with the reasons) is still written."""

    def __init__(self, message: str, record: dict):
        super().__init__(message)
        self.record = record


@dataclass
class _Problem:
    setup: SweepSetup
    variant: str
    section: Any  # cosim.scenario.schema.DesignSection
    speed: float
    base_slider_mass: float
    load: str
    window_speeds: list[float] | None
    window_stiffness: list[float] | None


def _problem(path: str | Path, variant: str | None) -> _Problem:
    """Parse the scenario and its design section; every input problem before any run."""
    setup = SweepSetup(path)
    spec = setup.scenario.spec
    where = setup.path
    section = spec.design
    if section is None:
        raise InputError(f"{where}: design: the scenario has no design section (docs/scenarios.md, 'design')")
    names = list(setup.variants)
    chosen = variant or section.variant
    if chosen is None:
        with_spring = [v.name for v in setup.scenario.variants if v.spec.spring is not None]
        chosen = with_spring[0] if with_spring else names[0]
    if chosen not in setup.variants:
        key = "--variant" if variant else "design.variant"
        raise InputError(f"{where}: {key}: no variant named {chosen!r}; have {names}")
    removed = setup.removed(chosen, "spring.stiffness")
    if removed is not None:
        key = "--variant" if variant else "design.variant" if section.variant else "design"
        raise InputError(f"{where}: {key}: variant {chosen!r}: {removed_message('spring.stiffness', removed)}; a "
                         f"design sizes the spring of a variant that keeps one")
    vspec = next(v.spec for v in setup.scenario.variants if v.name == chosen)
    speed = section.speed
    if speed is None:
        if vspec.drive.type != "constant-speed":
            raise InputError(f"{where}: design.speed: the variant {chosen!r} has a {vspec.drive.type} drive; "
                             f"give the target speed, e.g. 25 rad/s")
        speed = vspec.drive.speed
    if vspec.fmus:
        raise InputError(f"{where}: design: the variant {chosen!r} couples FMUs; a design runs hundreds of "
                         f"steady-state points: give the load as force splines (cosim force-spline) instead")
    if section.minimise not in metric_names(JOINTS[vspec.mechanism.type]):
        raise InputError(f"{where}: design.minimise: {section.minimise!r} is not a metric of a run")
    if section.minimise.startswith("electrical_power") and vspec.motor is None:
        raise InputError(f"{where}: design.minimise: {section.minimise!r} is a metric of a motor; the variant "
                         f"{chosen!r} has no motor: section (docs/scenarios.md, 'motor')")
    system, _, problems = build_variant(chosen, setup.variant_raw(SweepPoint(chosen, ())), setup.path.parent)
    if system is None or problems:  # a missing spline file, ...: said before any run, under its own key
        prefix = f"variants.{chosen}." if setup.scenario.raw.get("variants") else ""
        raise ScenarioError([f"{where}: {prefix}{m}" for m in problems])
    if not system.mechanism.reciprocating_mass > 0:
        raise InputError(f"{where}: mechanism: the reciprocating mass m2 + m3 (rod and slider) of variant {chosen!r} "
                         f"is 0 kg: a spring has nothing to balance (Eq. 2.3: k = (m2 + m3) w^2 = 0)")
    for v, values in (spec.published or {}).items():  # a published design quantity names a body with a section
        for metric, value in values.items():
            body = metric.split("_", 1)[0]
            if value.computed_by == "design" and body not in section.bodies:
                raise InputError(f"{where}: published.{v}.{metric}: computed by the design from the {body}'s "
                                 f"section, which design.bodies.{body} does not give (docs/design.md, 'Body stresses')")
    load = "none" if vspec.load is None else ", ".join(f"{k}: {v}" for k, v in vspec.load.model_dump().items())
    speeds = _grid(where, section.window.speed, "design.window.speed", "angular_velocity")
    stiffness = _grid(where, section.window.stiffness, "design.window.stiffness", "stiffness")
    return _Problem(setup, chosen, section, float(speed), float(vspec.mechanism.slider.mass), load, speeds, stiffness)


def _run(setup: SweepSetup, variant: str, overrides: tuple[tuple[str, Any], ...]):
    """One steady-state run of the variant with scenario keys overridden: (system, Run)."""
    from ..engine.run import run_system
    point = SweepPoint(variant, overrides)
    system, _, problems = build_variant(variant, setup.variant_raw(point), setup.path.parent)
    if system is None:
        raise ScenarioError([f"{setup.path}: {dict(overrides)}: {p}" for p in problems])
    run = run_system(system, progress=False)
    if not run.complete or not run.metrics:
        raise RunError(f"{setup.path}: variant {variant!r} with {dict(overrides)}: {run.message}")
    return system, run


def _cycle(run) -> slice:
    return slice(run.window.start, run.window.stop + 1)


def _cycle_angle(run) -> np.ndarray:
    """Crank angle over the last revolution from its start [rad]."""
    return run.series["crank_angle"][_cycle(run)] - run.series["crank_angle"][run.window.start]


def _springless(p: _Problem) -> tuple[tuple[str, Any], ...]:
    return (("drive.speed", p.speed), ("spring", None))


def _with_spring(p: _Problem, stiffness: float, moving_mass: float) -> tuple[tuple[str, Any], ...]:
    """Overrides of the designed machine: target speed, the springs' moving mass on the slider, the
    design's preload (with the scenario's free offset) and the stiffness."""
    return (("drive.speed", p.speed), ("mechanism.slider.mass", p.base_slider_mass + moving_mass),
            ("spring.preload", p.section.preload), ("spring.stiffness", stiffness))


# ------------------------------------------------------------------ step 5: forces and arrangement
def arrangement(force_low: float, force_high: float, stiffness: float, reserve: float, count: int,
                drive_frequency: float, spec) -> dict:
    """How the spring force on the slider along +x, between `force_low` and `force_high` [N] over a
    cycle, is carried by compression springs; the duty of each spring.

    One side (springs pushing +x, or -x) when the force keeps one sign with at least `reserve` times
    the force change to spare; otherwise an opposed pair (one set each side, each of half the rate,
    pre-compressed so that each keeps `reserve` of its own force change)."""
    change = force_high - force_low
    stroke = change / stiffness
    mid = (force_high + force_low) / 2.0
    base = dict(drive_frequency=drive_frequency, harmonics=spec.harmonics, surge_margin=spec.surge_margin)
    if force_low >= reserve * change:
        sides = {"pushing +x": Duty(force_low / count, force_high / count, stiffness / count, **base)}
        kind = "single"
    elif -force_high >= reserve * change:
        sides = {"pushing -x": Duty(-force_high / count, -force_low / count, stiffness / count, **base)}
        kind = "single"
    else:
        half = stiffness / 2.0
        margin = reserve * half * stroke
        outer_mid = half * stroke / 2.0 + margin + max(0.0, -mid)
        inner_mid = outer_mid + mid
        amplitude = half * stroke / 2.0
        sides = {"pushing +x": Duty((inner_mid - amplitude) / count, (inner_mid + amplitude) / count, half / count, **base),
                 "pushing -x": Duty((outer_mid - amplitude) / count, (outer_mid + amplitude) / count, half / count, **base)}
        kind = "opposed"
    reverses = force_low < 0.0 < force_high
    amplitude_total = change / 2.0
    if reverses:
        why = (f"k r = {amplitude_total:.4g} N exceeds the preload |F_p| = {abs(mid):.4g} N: the spring force "
               f"changes sign over a cycle ({force_low:.4g} to {force_high:.4g} N). A compression spring cannot "
               f"pull: use opposed pre-compressed springs (designed here) or a tension/compression spring "
               f"fixed at both ends")
    elif kind == "opposed":
        why = (f"the spring force keeps one sign but falls to {min(abs(force_low), abs(force_high)):.4g} N, less than "
               f"the reserve {reserve:.0%} of its change: opposed pre-compressed springs (designed here)")
    else:
        why = f"the spring force keeps one sign ({force_low:.4g} to {force_high:.4g} N): one set of compression springs"
    return {"force_low": force_low, "force_high": force_high, "force_change": change, "stroke": stroke,
            "preload_mid_stroke": mid, "force_reversal": reverses, "arrangement": kind, "springs_per_side": count,
            "explanation": why, "duties": sides}


def _limits(spec) -> Limits:
    return Limits(material=spec.material, ends=spec.ends, seating=spec.seating, shot_peened=spec.shot_peened,
                  solid_safe=spec.solid_safe, max_outer_diameter=spec.max_outer_diameter,
                  min_inner_diameter=spec.min_inner_diameter, max_free_length=spec.max_free_length,
                  index_range=tuple(spec.index))


def _size_springs(arr: dict, limits: Limits) -> tuple[dict[str, SpringDesign | None], dict[str, list[SpringDesign]], int]:
    chosen, near, candidates = {}, {}, 0
    for side, duty in arr["duties"].items():
        found = search(duty, limits)
        candidates += len(found)
        chosen[side], near[side] = choose(found)
    return chosen, near, candidates


# ------------------------------------------------------------------ the design
def run_design(path: str | Path, variant: str | None = None, workers: int | None = None,
               progress: bool = False) -> dict:
    """Run the whole design; the record (design.json). NoSpringError when no spring passes."""
    p = _problem(path, variant)
    bar = progress_bar(show=progress, total=6, desc=f"design {p.setup.path.stem}", unit="step", leave=False)
    try:
        return _design(p, bar, workers, progress)
    finally:
        bar.close()


def _design(p: _Problem, bar, workers: int | None, progress: bool) -> dict:
    sec = p.section
    omega = p.speed
    f0 = omega / (2.0 * math.pi)
    record: dict[str, Any] = {"scenario": p.setup.scenario.name, "file": str(p.setup.path), "variant": p.variant,
                              "units": "SI (m, kg, s, N, Pa, J, W, Hz)", "steps": {}}
    steps = record["steps"]

    # 1. the external load, 2. the target speed, 3. the reciprocating mass
    conv_system, conv = _run(p.setup, p.variant, _springless(p))
    cyc = _cycle(conv)
    ext = conv.series["external_force"][cyc]
    steps["load"] = {"description": p.load,
                     "force_peak": float(np.max(np.abs(ext))), "force_mean": float(np.mean(ext)),
                     "work_per_cycle": float(-np.trapezoid(ext * conv.series["slider_velocity"][cyc],
                                                            conv.series["time"][cyc]))}
    steps["speed"] = {"target": omega, "rpm": omega * 60 / (2 * math.pi), "frequency": f0}
    mech = conv_system.mechanism
    m_t = mech.reciprocating_mass
    steps["mass"] = {"rod": mech.rod.mass, "slider": mech.slider_mass, "reciprocating": m_t, "crank": mech.crank.mass}
    bar.update(1)
    bar.set_postfix_str("stiffness and spring")

    # 4./5. stiffness and spring, iterated with the springs' moving mass
    limits = _limits(sec.spring)
    moving, history = 0.0, []
    chosen: dict = {}
    near: dict = {}
    for iteration in range(MAX_ITERATIONS):
        k_est = (m_t + moving) * omega ** 2
        lo, hi = sec.stiffness_bounds or (0.5 * k_est, 2.0 * k_est)
        fixed = _with_spring(p, k_est, moving)[:-1]
        tuned = tune(p.setup, p.variant, "spring.stiffness", (lo, hi), sec.minimise, fixed=fixed)
        k = tuned["optimum"]
        system, res = _run(p.setup, p.variant, _with_spring(p, k, moving))
        f_spring = res.series["spring_force"][_cycle(res)]
        arr = arrangement(float(f_spring.min()), float(f_spring.max()), k, sec.spring.reserve, sec.spring.count, f0,
                          sec.spring)
        chosen, near, n_candidates = _size_springs(arr, limits)
        new_moving = sum(s.numbers["moving_mass"] * sec.spring.count for s in chosen.values() if s is not None)
        history.append({"iteration": iteration + 1, "moving_mass": moving, "estimate": k_est, "optimum": k,
                        "objective": tuned["value"], "evaluations": tuned["evaluations"],
                        "springs_moving_mass": new_moving})
        if any(s is None for s in chosen.values()) or abs(new_moving - moving) <= MASS_TOLERANCE * m_t:
            break
        moving = new_moving
    converged = abs(history[-1]["springs_moving_mass"] - history[-1]["moving_mass"]) <= MASS_TOLERANCE * m_t
    steps["stiffness"] = {"estimate_eq_2_3": history[-1]["estimate"], "optimum": history[-1]["optimum"],
                          "objective": sec.minimise, "objective_value": history[-1]["objective"],
                          "bounds": [lo, hi], "moving_mass_of_springs": history[-1]["moving_mass"],
                          "iterations": history, "mass_iteration_converged": converged}
    spring = system.mechanism.spring
    x = res.series["slider_position"][_cycle(res)]
    steps["preload"] = {"rule": "Eq. 2.61: F_p = -(m2 + m3) g_x" if sec.preload == "auto" else "given",
                        "preload": spring.preload, "gravity_along_slider": float(system.mechanism.gravity[0]),
                        "travel": float((x.max() - x.min()) / 2.0), "slider_min": float(x.min()),
                        "slider_max": float(x.max()), "mid_stroke": system.mechanism.mid_stroke,
                        "free_offset": spring.free_offset}
    duties = arr.pop("duties")
    steps["forces"] = arr
    springs = {}
    for side, duty in duties.items():
        s = chosen[side]
        springs[side] = {"duty": {"force_min": duty.force_min, "force_max": duty.force_max, "rate": duty.rate,
                                  "stroke": duty.stroke, "drive_frequency": duty.drive_frequency,
                                  "harmonics": duty.harmonics, "surge_margin": duty.surge_margin},
                         "count": sec.spring.count,
                         "design": None if s is None else s.record(),
                         "rate_tolerance": rate_tolerance(sec.tolerances.grade),
                         "tolerance_grade": sec.tolerances.grade,
                         "nearest_failing": [dict(n.record(), failures=n.failures()) for n in near[side]]}
    bar.update(2)
    steps["spring"] = {"material": sec.spring.material, "ends": sec.spring.ends, "seating": sec.spring.seating,
                       "shot_peened": sec.spring.shot_peened, "candidates": n_candidates, "sides": springs}
    failed = [side for side, s in chosen.items() if s is None]
    if failed:
        reasons = "; ".join(f"{side}: the lightest candidate fails {springs[side]['nearest_failing'][0]['failures']}"
                            if springs[side]["nearest_failing"] else
                            f"{side}: no candidate in the search (a rate of {springs[side]['duty']['rate']:.4g} N/m: no "
                            f"wire of the table with 2 to 40 coils and a spring index in "
                            f"{list(sec.spring.index)} gives it)"
                            for side in failed)
        record["status"] = "no spring passes"
        record["message"] = f"no spring of {sec.spring.material} passes every check ({reasons})"
        raise NoSpringError(f"{p.setup.path}: design: {record['message']}", record)

    # 6. operation at resonance against the machine without spring
    k, moving = steps["stiffness"]["optimum"], steps["stiffness"]["moving_mass_of_springs"]
    steps["verify"] = {name: {"conventional": conv.metrics.get(name), "resonance": res.metrics.get(name),
                              "reduction": _reduction(conv.metrics.get(name), res.metrics.get(name))}
                       for name in dict.fromkeys(COMPARED + tuple(f"joint_{j}_peak" for j in mech.joints)
                                                 + (sec.minimise,))}  # the objective's own row: the verdict's
    if sec.bodies:
        steps["bodies"] = body_stress_record(sec.bodies, conv_system, conv, system, res)
        record["computed"] = computed_quantities(steps["bodies"], p.variant)
    angle, conv_angle = _cycle_angle(res), _cycle_angle(conv)
    record["series"] = {"crank_angle": angle, "torque_resonance": res.series["torque"][_cycle(res)],
                        "torque_conventional": np.interp(angle, conv_angle, conv.series["torque"][cyc]),
                        "spring_force": res.series["spring_force"][_cycle(res)]}
    bar.update(1)
    bar.set_postfix_str("tolerances")
    steps["tolerances"] = tolerance_band(p, k, moving, workers, progress)
    bar.update(1)
    bar.set_postfix_str("operating window")
    steps["window"] = operating_window(p, k, moving, workers, progress)
    bar.update(1)
    record["status"] = "designed"
    record["verdict"] = verdict(steps, sec.minimise)
    record["message"] = "every check passes; " + record["verdict"]["summary"]
    return record


def verdict(steps: dict, objective: str) -> dict:
    """Is the spring worth it: does it lower the design objective against the machine without spring,
    and did the tuning end inside its bounds?"""
    conv = steps["verify"].get(objective, {}).get("conventional")
    tuned = steps["stiffness"]["objective_value"]
    reduction = _reduction(conv, tuned)
    lo, hi = steps["stiffness"]["bounds"]
    k = steps["stiffness"]["optimum"]
    on_bound = min(k - lo, hi - k) <= 1e-3 * (hi - lo)
    worth = reduction is not None and reduction > 0
    if worth:
        summary = f"the spring lowers {objective} by {reduction:.1%} at the target speed"
    elif reduction is None:  # 0 without the spring: no relative change to give (never "raises it by 0.0%")
        summary = (f"not worth it: {objective} is {conv!r} without the spring, so the spring cannot lower it "
                   f"(with the spring: {tuned:.4g})")
    else:
        summary = (f"not worth it: no stiffness in [{lo:.4g}, {hi:.4g}] N/m lowers {objective} at the target speed "
                   f"and load (the best raises it by {-(reduction or 0):.1%})")
    if on_bound:
        summary += f"; the optimum {k:.4g} N/m lies on a bound of the search: widen design.stiffness_bounds to see beyond it"
    return {"worth_it": worth, "objective": objective, "reduction": reduction, "optimum_on_bound": on_bound,
            "summary": summary}


def _reduction(conventional: float | None, resonance: float | None) -> float | None:
    if conventional is None or resonance is None or conventional == 0:
        return None
    return 1.0 - resonance / conventional


def body_stress_record(bodies: dict, conv_system, conv, res_system, res) -> dict:
    """Peak axial, bending and combined stress and the peak and mean strain energy of each body with a
    section, without spring and with the designed one (cosim.analysis.beams)."""
    from ..mechanism.dynamics import Mechanism
    from .beams import body_stresses, section
    out = {}
    for name, spec in bodies.items():
        sec = section(spec.section)
        entry = {"section": {"shape": sec.shape, "area": sec.area, "second_moment": sec.second_moment,
                             "fibre": sec.fibre}, "modulus": spec.modulus}
        for label, system, run in (("conventional", conv_system, conv), ("resonance", res_system, res)):
            cyc = _cycle(run)
            params = system.mechanism
            kin = Mechanism(params).kinematics(run.series["crank_angle"][cyc], run.series["crank_speed"][cyc],
                                               run.series["crank_acceleration"][cyc])
            joints = {j: np.stack([run.series[f"joint_{j}_x"][cyc], run.series[f"joint_{j}_y"][cyc]], axis=1)
                      for j in params.joints}
            b = body_stresses(params, kin, joints, name, sec, spec.modulus)
            t = run.series["time"][cyc]
            entry[label] = {"axial_stress_peak": float(b.axial_stress.max()),
                            "bending_stress_peak": float(b.bending_stress.max()),
                            "combined_stress_peak": float(b.combined_stress.max()),
                            "strain_energy_peak": float(b.strain_energy.max()),
                            "strain_energy_mean": float(np.trapezoid(b.strain_energy, t) / (t[-1] - t[0]))}
        out[name] = entry
    return out


def computed_quantities(bodies: dict, variant: str) -> dict[str, dict[str, float]]:
    """The body quantities a scenario's `published:` section can name with `computed_by: design`, per
    variant ('conventional' is the machine without spring): BODY_strain_energy_peak / _mean [J],
    BODY_combined_stress_peak [Pa], and under the designed variant BODY_strain_energy_peak_reduction /
    _mean_reduction (1 - resonance / conventional)."""
    out: dict[str, dict[str, float]] = {"conventional": {}, variant: {}}
    for body, e in bodies.items():
        for q in ("strain_energy_peak", "strain_energy_mean", "combined_stress_peak"):
            out["conventional"][f"{body}_{q}"] = e["conventional"][q]
            out[variant][f"{body}_{q}"] = e["resonance"][q]
        for q in ("strain_energy_peak", "strain_energy_mean"):
            out[variant][f"{body}_{q}_reduction"] = _reduction(e["conventional"][q], e["resonance"][q])
    return out


def tolerance_band(p: _Problem, stiffness: float, moving: float, workers: int | None, progress: bool) -> dict:
    """Torque RMS and power over the production tolerances of the rate (EN 15800 grade), the slider
    mass and the speed: a full grid of `samples` levels per axis, or a Latin hypercube with a seed."""
    t = p.section.tolerances
    spans = {"spring.stiffness": rate_tolerance(t.grade), "mechanism.slider.mass": t.mass, "drive.speed": t.speed}
    nominal = {"spring.stiffness": stiffness, "mechanism.slider.mass": p.base_slider_mass + moving,
               "drive.speed": p.speed}
    if t.method == "grid":
        levels = np.linspace(-1.0, 1.0, t.samples)
        unit = np.array(np.meshgrid(levels, levels, levels, indexing="ij")).reshape(3, -1).T
    else:
        from scipy.stats import qmc
        unit = 2.0 * qmc.LatinHypercube(d=3, seed=t.seed).random(t.samples) - 1.0
    keys = list(spans)
    points = []
    for row in unit:
        values = {k: nominal[k] * (1.0 + spans[k] * u) for k, u in zip(keys, row)}
        overrides = dict(_with_spring(p, values["spring.stiffness"], 0.0))
        overrides.update(values)
        points.append(SweepPoint(p.variant, tuple(overrides.items())))
    results = run_points(p.setup, points, workers=workers, progress=progress)
    metrics = ("torque_rms", "torque_peak", "power_positive_mean", "power_mean")
    rows = [{**{k: dict(r.point.overrides)[k] for k in keys}, **{m: r.metrics.get(m) for m in metrics}, "error": r.error}
            for r in results]
    good = [r for r in rows if r["error"] is None]
    band = {m: {"min": min(r[m] for r in good), "max": max(r[m] for r in good)} for m in metrics} if good else {}
    return {"method": t.method, "samples": len(points), "seed": t.seed if t.method == "lhs" else None,
            "relative_spans": spans, "nominal": nominal, "band": band, "points": rows,
            "failed_points": len(rows) - len(good)}


def operating_window(p: _Problem, stiffness: float, moving: float, workers: int | None, progress: bool) -> dict:
    """Torque RMS and mean positive power against speed and stiffness (with the designed preload and
    moving mass), and the machine without spring at each speed: where resonance beats it, and by how much."""
    speeds = p.window_speeds or [float(s) for s in np.linspace(0.5, 1.5, 21) * p.speed]
    stiffnesses = p.window_stiffness or [float(k) for k in np.linspace(0.25, 1.75, 13) * stiffness]
    points = [SweepPoint(p.variant, tuple(dict(dict(_springless(p)), **{"drive.speed": s}).items())) for s in speeds]
    points += [SweepPoint(p.variant, tuple(dict(dict(_with_spring(p, k, moving)), **{"drive.speed": s}).items()))
               for k in stiffnesses for s in speeds]
    results = run_points(p.setup, points, workers=workers, progress=progress)
    n = len(speeds)

    def grid(metric: str, rs) -> list[list[float | None]]:
        return [[rs[i * n + j].metrics.get(metric) for j in range(n)] for i in range(len(rs) // n)]

    conventional, resonance = results[:n], results[n:]
    out = {"speed": speeds, "stiffness": stiffnesses, "designed_stiffness": stiffness, "target_speed": p.speed}
    for metric in ("torque_rms", "power_positive_mean"):
        conv = [r.metrics.get(metric) for r in conventional]
        res = grid(metric, resonance)
        ratio = [[None if c in (None, 0) or v is None else v / c for v, c in zip(row, conv)] for row in res]
        out[metric] = {"conventional": conv, "resonance": res, "ratio": ratio}
        flat = [(r, stiffnesses[i], speeds[j]) for i, row in enumerate(ratio) for j, r in enumerate(row) if r is not None]
        best = min(flat) if flat else None
        out[metric]["best"] = None if best is None else {"ratio": best[0], "stiffness": best[1], "speed": best[2]}
        out[metric]["beats_conventional_fraction"] = (sum(1 for r, _, _ in flat if r < 1.0) / len(flat)) if flat else None
    out["failed_points"] = sum(1 for r in results if r.error is not None)
    return out


#: the largest operating-window axis
MAX_WINDOW_VALUES = 200


def _grid(where: Path, given, key: str, dimension: str) -> list[float] | None:
    """The values of an operating-window axis in SI, or None for the default."""
    if given is None:
        return None
    from ..units import to_si
    try:
        values = parse_values(given, limit=MAX_WINDOW_VALUES) if isinstance(given, str) else given
        out = [float(to_si(v, dimension)) for v in values]
    except (ValueError, InputError) as exc:
        raise InputError(f"{where}: {key}: {exc}") from None
    if not out or len(out) > MAX_WINDOW_VALUES or any(not v > 0 for v in out):
        raise InputError(f"{where}: {key}: expected 1 to {MAX_WINDOW_VALUES} positive values, got {given!r}")
    return out
