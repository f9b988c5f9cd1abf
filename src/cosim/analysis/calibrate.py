"""`cosim calibrate`: identify a machine's unknown scenario keys from measured operating points, then
predict what was not measured (chapter 4). SI units throughout; the record is calibration.json.

The fit is weighted least squares (scipy.optimize.least_squares, trust-region reflective, within the
bounds) on the parameters scaled to [0, 1] over their bounds. Each measured value y_i with model value
f_i(p) gives the residual (f_i - y_i) / sigma_i; sigma_i is the row's stated uncertainty, or |y_i| (a
relative residual) where none is stated. Every evaluation runs the points in parallel (the sweep's
workers, or a Dask cluster); the Jacobian is a forward difference, all of its columns in one batch.

Standard errors come from the covariance C = (J^T J)^-1 of the weighted residuals, scaled by the
reduced chi^2 unless every measured value states its uncertainty (then C is taken as it is, as
curve_fit's absolute_sigma). A parameter the data cannot determine is named as such and gets no
standard error: one along a singular direction of J (singular value below 1e-6 of the largest; the
record names each such combination), one correlated above 0.99 with another, or one whose standard
error exceeds its bounds' span. With n measured values for p parameters, n < p is refused before any
run; n = p (no degree of freedom) is "exactly determined, no uncertainty": the values are found but
no residual is left to estimate their errors, so none is given (and the reduced chi^2 is null).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..assemble import build_variant
from ..errors import InputError, RunError
from ..scenario.loader import removed_message
from ..scenario.schema import key_dimension
from ..units import example_unit, format_quantity, to_si
from .measurements import MeasuredPoint, read_points
from .sweep import SweepPoint, SweepSetup, canonical, run_points

#: relative step of the forward-difference Jacobian (of each parameter's span)
FD_STEP = 1e-5
#: a singular value below this fraction of the largest makes its direction unidentifiable
SINGULAR = 1e-6
#: a correlation above this makes the pair not separately identifiable
CORRELATED = 0.99


class CalibrationFailed(RunError):
    """The fit did not converge; the record of what it found is still written."""

    def __init__(self, message: str, record: dict):
        super().__init__(message)
        self.record = record


@dataclass(frozen=True)
class Parameter:
    path: str
    low: float
    high: float
    start: float

    def value(self, u: float) -> float:
        return self.low + u * (self.high - self.low)

    def unit(self, v: float) -> float:
        return (v - self.low) / (self.high - self.low)


@dataclass
class Problem:
    setup: SweepSetup
    parameters: list[Parameter]
    data: list[MeasuredPoint]
    predict: list[MeasuredPoint]
    resonance_search: float
    max_evaluations: int
    #: per point (data then predict): the parameter paths it takes (a variant without the key does not)
    applies: dict[str, list[bool]]


def _bound(where: str, key: str, which: str, value: Any, dimension: str) -> float:
    if isinstance(value, (int, float)) and not isinstance(value, bool) and dimension != "dimensionless":
        raise InputError(f"{where}: calibration.parameters.{key}.{which}: {value!r} has no unit; "
                         f"give a quantity such as '{value} {example_unit(dimension)}'")
    try:
        return float(to_si(value, dimension))
    except InputError as exc:
        raise InputError(f"{where}: calibration.parameters.{key}.{which}: {exc}") from None


def problem(path: str | Path) -> Problem:
    """Parse the scenario's calibration section and its CSV files: every input problem before any run."""
    setup = SweepSetup(path)
    where = str(setup.path)
    section = setup.scenario.spec.calibration
    if section is None:
        raise InputError(f"{where}: calibration: the scenario has no calibration section (docs/calibration.md)")
    params = []
    for key, spec in section.parameters.items():
        p = canonical(key)
        dimension = key_dimension(p)
        if dimension is None:
            raise InputError(f"{where}: calibration.parameters.{key}: not a scenario key with a quantity "
                             f"(e.g. mechanism.slider.mass, spring.stiffness)")
        lo, hi = (_bound(where, key, "bounds", b, dimension) for b in spec.bounds)
        if not lo < hi:
            raise InputError(f"{where}: calibration.parameters.{key}.bounds: expected [lower, upper] with lower < upper, "
                             f"got {list(spec.bounds)}")
        start = (lo + hi) / 2 if spec.start is None else _bound(where, key, "start", spec.start, dimension)
        if not lo <= start <= hi:
            raise InputError(f"{where}: calibration.parameters.{key}.start: {spec.start!r} lies outside the bounds")
        if p in [q.path for q in params]:
            raise InputError(f"{where}: calibration.parameters.{key}: {p} is given twice")
        params.append(Parameter(p, lo, hi, start))
    variants = list(setup.variants)
    joints = _joints(setup)
    base = setup.path.parent
    data = [p for f in section.data_files for p in read_points(base / f, variants, joints)]
    for point in data:  # a fitted 0 without its uncertainty has no relative residual (a predicted one is fine)
        for ob in point.observations:
            if ob.value == 0 and ob.sigma is None:
                raise InputError(f"{base / point.file}: row {point.row}, column {ob.column!r}: a measured 0 without "
                                 "its uncertainty; the residual is relative to the measured value where none is "
                                 f"given, so give sigma({ob.column.split(' [')[0]}) for this row")
    predict = [p for f in section.predict_files for p in read_points(base / f, variants, joints)]
    applies = {}
    for label, points in (("data", data), ("predict", predict)):
        for point in points:
            takes = [setup.removed(point.variant, q.path) is None for q in params]
            clash = [k for k, _ in point.overrides if k in {q.path for q in params}]
            if clash:
                raise InputError(f"{base / point.file}: row {point.row}: column {clash[0]!r} is a "
                                 f"calibrated parameter; a measured point cannot also set it")
            for key, _ in point.overrides:
                removed = setup.removed(point.variant, key)
                if removed is not None:
                    raise InputError(f"{base / point.file}: row {point.row}: column {key!r}: variant "
                                     f"{point.variant!r}: {removed_message(key, removed)}")
            applies[_key(label, point)] = takes
            sp = _sweep_point(params, [q.start for q in params], point, takes, section.resonance_search, None)
            _, _, problems = build_variant(point.variant, setup.variant_raw(sp), base)
            if problems:
                raise InputError(f"{base / point.file}: row {point.row}: {problems[0]}")
    # the fit may take any value within the bounds: each bound must make a valid scenario (a mass of -1 kg
    # was taken as a bound and only failed, or not, where the fit happened to go)
    first = {}
    for point in data + predict:
        first.setdefault(point.variant, point)
    for point in first.values():
        takes = applies[_key("data" if point in data else "predict", point)]
        for i, (q, spec) in enumerate(zip(params, section.parameters.values())):
            for bound, given in zip((q.low, q.high), spec.bounds):
                values = [r.start for r in params]
                values[i] = bound
                sp = _sweep_point(params, values, point, takes, section.resonance_search, None)
                _, _, problems = build_variant(point.variant, setup.variant_raw(sp), base)
                if problems:
                    raise InputError(f"{where}: calibration.parameters.{list(section.parameters)[i]}.bounds: "
                                     f"{given!r} makes variant {point.variant!r} invalid: {problems[0]}")
    values = sum(len(p.observations) for p in data)
    if values < len(params):
        raise InputError(f"{where}: calibration.data: {', '.join(section.data_files)} give {values} measured "
                         f"value{'s' if values != 1 else ''} for {len(params)} parameters; expected at least one "
                         "value per parameter (more, for standard errors)")
    return Problem(setup, params, data, predict, section.resonance_search, section.max_evaluations, applies)


def _key(label: str, point: MeasuredPoint) -> str:
    return f"{label}:{point.file}:{point.row}"


def _joints(setup: SweepSetup) -> tuple[str, ...]:
    from ..mechanism.registry import JOINTS
    return JOINTS[setup.scenario.variants[0].spec.mechanism.type]


def _sweep_point(params, values, point: MeasuredPoint, takes, search: float, observation) -> SweepPoint:
    overrides = tuple(point.overrides) + tuple((q.path, v) for q, v, t in zip(params, values, takes) if t)
    if observation is not None and observation.quantity == "resonance_speed":
        lo, hi = observation.value * (1 - search), observation.value * (1 + search)
        return SweepPoint(point.variant, overrides, (observation.resonance_of, lo, hi))
    return SweepPoint(point.variant, overrides)


def _tasks(prob: Problem, label: str, points: list[MeasuredPoint], values: list[float]):
    """The sweep points that evaluate every observation of `points` at parameter `values`, and for each
    observation (point index, observation, task index)."""
    tasks, where = [], []
    for i, point in enumerate(points):
        takes = prob.applies[_key(label, point)]
        plain = None
        for ob in point.observations:
            if ob.quantity == "resonance_speed":
                tasks.append(_sweep_point(prob.parameters, values, point, takes, prob.resonance_search, ob))
                where.append((i, ob, len(tasks) - 1))
            else:
                if plain is None:
                    tasks.append(_sweep_point(prob.parameters, values, point, takes, prob.resonance_search, None))
                    plain = len(tasks) - 1
                where.append((i, ob, plain))
    return tasks, where


class _Model:
    """Model values of the observations at many parameter vectors, each batch run in parallel."""

    def __init__(self, prob: Problem, workers: int | None, scheduler: str | None, progress: bool):
        self.prob, self.workers, self.scheduler, self.progress = prob, workers, scheduler, progress
        self.evaluations = 0
        self.runs = 0

    def values(self, label: str, points: list[MeasuredPoint], vectors: list[list[float]]) -> list[np.ndarray]:
        """For each parameter vector (SI), the model value of every observation of `points` (in order)."""
        all_tasks, layout = [], []
        for values in vectors:
            tasks, where = _tasks(self.prob, label, points, values)
            layout.append((len(all_tasks), where))
            all_tasks += tasks
        results = run_points(self.prob.setup, all_tasks, workers=self.workers, scheduler=self.scheduler,
                             progress=False)
        self.evaluations += len(vectors)
        self.runs += len(all_tasks)
        out = []
        for offset, where in layout:
            row = []
            for i, ob, t in where:
                r = results[offset + t]
                if r.error is not None:
                    raise RunError(f"{self.prob.setup.path}: {points[i].file} row {points[i].row} ({ob.column}): {r.error}")
                key = "resonance_speed" if ob.quantity == "resonance_speed" else ob.quantity
                if key not in r.metrics:  # bad input, though found by the first run
                    raise InputError(f"{self.prob.setup.path.parent / points[i].file}: row {points[i].row}, column "
                                     f"{ob.column!r}: variant {points[i].variant!r} computes no {key!r} (docs/scenarios.md "
                                     "says which sections add which metrics: `motor` adds electrical_power_mean)")
                row.append(r.metrics[key])
            out.append(np.array(row, dtype=float))
        return out


def _observations(points: list[MeasuredPoint]):
    return [(p, ob) for p in points for ob in p.observations]


def _as_given(path: Path) -> str:
    """A scenario's path for the record: relative to the working folder when it lies below it (what a user
    types, and the same on every clone of the project), else as it is."""
    path = Path(path)
    try:
        return str(path.resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)


@dataclass
class Identification:
    """Which parameters the data determine, from the Jacobian J of the weighted residuals (on the
    parameters scaled to [0, 1] over their bounds) at the solution, and why the others are not."""

    #: along a direction J (nearly) maps to zero: a singular value below SINGULAR of the largest
    singular: np.ndarray
    #: as many measured values as parameters (no degree of freedom): no residual is left for an uncertainty
    exact: bool
    #: per parameter index, why it gets no standard error
    notes: dict[int, str]
    #: the undetermined directions, each a unit vector over the scaled parameters
    directions: list[np.ndarray]

    def combinations(self, params: list[Parameter]) -> list[dict[str, float]]:
        """Each undetermined direction as {parameter: coefficient} over the parameters it moves
        (coefficients of the parameters as fractions of their bounds' spans)."""
        return [{params[j].path: float(v[j]) for j in np.flatnonzero(_involved(v))} for v in self.directions]


def _involved(v: np.ndarray) -> np.ndarray:
    """The parameters a direction moves appreciably (at least a tenth of its largest component)."""
    return np.abs(v) >= 0.1 * np.max(np.abs(v))


def _combination(v: np.ndarray, params: list[Parameter]) -> str:
    terms = [f"{'-' if v[j] < 0 else '+'} {abs(v[j]):.3g} {params[j].path}" for j in np.flatnonzero(_involved(v))]
    return " ".join(terms).removeprefix("+ ")


def identification(J: np.ndarray, dof: int, params: list[Parameter]) -> Identification:
    """The parameters J (n values x k parameters, weighted, scaled parameters) cannot determine: every
    direction with a singular value below SINGULAR of the largest (a zero Jacobian: every direction),
    found again on the columns left until those are well conditioned (at most k passes; each removes a
    parameter); and with dof = n - k = 0 every parameter is exactly determined, without uncertainty."""
    n, k = J.shape
    singular = np.zeros(k, dtype=bool)
    notes: dict[int, str] = {}
    directions: list[np.ndarray] = []
    finite = bool(np.isfinite(J).all())
    top = float(np.linalg.svd(J, compute_uv=False)[0]) if finite and k else 0.0
    for _ in range(k):
        idx = np.flatnonzero(~singular)
        if idx.size == 0:
            break
        if not finite or top <= 0.0:
            singular[:] = True
            for i in range(k):
                notes[i] = ("the measured values do not change with it at all (a zero or non-finite Jacobian): "
                            "not determined by these data")
            break
        _, sv, vt = np.linalg.svd(J[:, idx], full_matrices=True)  # vt: every direction, more than n too
        sv = np.concatenate([sv, np.zeros(idx.size - sv.size)])  # fewer values than parameters: zeros
        null = [vt[m] for m in range(idx.size) if sv[m] < SINGULAR * top]
        if not null:
            break
        for w in null:
            v = np.zeros(k)
            v[idx] = w / np.max(np.abs(w)) * np.sign(w[np.argmax(np.abs(w))])
            v /= np.linalg.norm(v)
            directions.append(v)
            for j in np.flatnonzero(_involved(v)):
                singular[j] = True
                notes.setdefault(j, "not determined by these data: along " + _combination(v, params)
                                 + " (fractions of the bounds' spans) the fit does not change, so its value is "
                                 "only one of many that fit as well")
    exact = dof == 0
    if exact:
        for i in range(k):
            notes.setdefault(i, f"exactly determined: {n} measured values for {k} parameters leave no residual, "
                                "so its uncertainty cannot be estimated (measure more points)")
    return Identification(singular, exact, notes, directions)


def run_calibration(path: str | Path, workers: int | None = None, scheduler: str | None = None,
                    progress: bool = False) -> dict:
    """Fit the parameters, predict the held-out points; the record. CalibrationFailed when the fit did
    not converge (its record keeps what was found)."""
    from scipy.optimize import least_squares

    from ..progress import progress_bar
    prob = problem(path)
    model = _Model(prob, workers, scheduler, progress)
    obs = _observations(prob.data)
    measured = np.array([ob.value for _, ob in obs])
    stated = np.array([ob.sigma is not None for _, ob in obs])
    sigma = np.array([ob.sigma if ob.sigma is not None else max(abs(ob.value), 1e-300) for _, ob in obs])
    params = prob.parameters
    n, k = len(obs), len(params)
    bar = progress_bar(show=progress, total=prob.max_evaluations, desc=f"calibrate {prob.setup.path.stem}", unit="eval")
    cache: dict[tuple, np.ndarray] = {}

    def physical(u) -> list[float]:
        return [q.value(float(x)) for q, x in zip(params, u)]

    def residuals(u: np.ndarray) -> np.ndarray:
        """Weighted residuals at u (cached: the Jacobian at an accepted step starts from them)."""
        key = tuple(np.round(u, 15))
        if key not in cache:
            if len(cache) > 64:
                cache.clear()
            cache[key] = (model.values("data", prob.data, [physical(u)])[0] - measured) / sigma
            bar.update(1)
        return cache[key]

    def jacobian(u: np.ndarray) -> np.ndarray:
        """Forward differences, every column's points in one parallel batch."""
        r0 = residuals(u)
        steps = [FD_STEP if x + FD_STEP <= 1.0 else -FD_STEP for x in u]
        values = model.values("data", prob.data, [physical(u + np.eye(k)[j] * steps[j]) for j in range(k)])
        return np.stack([((values[j] - measured) / sigma - r0) / steps[j] for j in range(k)], axis=1)

    u0 = np.array([q.unit(q.start) for q in params])
    try:
        fit = least_squares(residuals, u0, jac=jacobian, bounds=(0.0, 1.0),
                            method="trf", x_scale=1.0, max_nfev=prob.max_evaluations)
    finally:
        bar.close()
    u = np.clip(fit.x, 0.0, 1.0)
    r, J = fit.fun, fit.jac  # at the solution, as the fit left them (no second batch)
    values = physical(u)
    spans = np.array([q.high - q.low for q in params])
    dof = n - k  # >= 0: fewer values than parameters are refused by problem()
    chi2 = float(r @ r)
    absolute = bool(stated.all())
    scale = 1.0 if absolute else (chi2 / dof if dof > 0 else math.nan)
    identified = identification(J, dof, params)
    weak = identified.singular | identified.exact
    cov_u = np.full((k, k), np.nan)
    shape_u = np.full((k, k), np.nan)  # (J^T J)^-1 unscaled: the correlation, whatever the scale
    if not identified.singular.all():
        idx = np.flatnonzero(~identified.singular)
        inv = np.linalg.inv(J[:, idx].T @ J[:, idx])  # well conditioned: identification() checked it
        shape_u[np.ix_(idx, idx)] = inv
        if dof > 0:
            cov_u[np.ix_(idx, idx)] = inv * scale
    cov = cov_u * np.outer(spans, spans)
    std = np.sqrt(np.diag(cov))
    d = np.sqrt(np.diag(shape_u))
    corr = shape_u / np.outer(d, d)
    notes = dict(identified.notes)
    for i in range(k):
        if np.isfinite(std[i]) and std[i] > spans[i]:
            weak[i] = True  # the data do not narrow it within its bounds
            notes.setdefault(i, f"its standard error ({format_quantity(std[i], key_dimension(params[i].path))}) exceeds its "
                                f"bounds' span ({format_quantity(spans[i], key_dimension(params[i].path))}): the data do not "
                                "narrow it within them")
        for j in range(k):
            if i != j and np.isfinite(corr[i, j]) and abs(corr[i, j]) > CORRELATED:
                weak[i] = weak[j] = True
                for a, b in ((i, j), (j, i)):
                    notes.setdefault(a, f"correlated {corr[i, j]:+.4f} with {params[b].path}: not determined "
                                        "separately from it, its value only one of many that fit almost as well")
    on_bound = [bool(min(x, 1.0 - x) <= 1e-6) for x in u]
    for i in range(k):
        if on_bound[i] and not weak[i]:  # the linearised covariance holds at an interior minimum only
            weak[i] = True
            notes.setdefault(i, f"on its {'lower' if u[i] <= 0.5 else 'upper'} bound: the fit would take it beyond "
                                f"[{format_quantity(params[i].low, key_dimension(params[i].path))}, "
                                f"{format_quantity(params[i].high, key_dimension(params[i].path))}], so the value is the "
                                "bound's, not an estimate, and the linearised covariance (valid at an interior minimum) "
                                "gives it no standard error; widen the bounds if they are not physical limits")
    model_values = (r * sigma) + measured
    record: dict[str, Any] = {
        "scenario": prob.setup.scenario.name, "file": _as_given(prob.setup.path), "units": "SI",
        "method": "scipy.optimize.least_squares (trf, bounded), forward-difference Jacobian",
        "weights": "stated uncertainties" if absolute else "relative (|measured|) where no uncertainty is stated; "
                                                         "covariance scaled by the reduced chi^2",
        "status": "converged" if fit.status > 0 else "not converged",
        "message": str(fit.message), "optimizer_status": int(fit.status),
        "evaluations": model.evaluations, "runs": model.runs, "observations": n, "degrees_of_freedom": dof,
        "chi2": chi2, "reduced_chi2": chi2 / dof if dof > 0 else None,
        "parameters": {}, "correlation": {}, "residuals": [], "predictions": [],
    }
    for i, q in enumerate(params):
        entry = {"value": values[i], "standard_error": None if weak[i] or not np.isfinite(std[i]) else float(std[i]),
                 "on_bound": on_bound[i], "identifiable": not weak[i], "bounds": [q.low, q.high], "start": q.start}
        if weak[i]:
            entry["note"] = notes.get(i, "not determined by these data") + "; no standard error is given"
        record["parameters"][q.path] = entry
    record["unidentified_combinations"] = identified.combinations(params)
    record["correlation"] = {"parameters": [q.path for q in params],
                             "matrix": [[None if not np.isfinite(c) else float(c) for c in row] for row in corr]}
    for (point, ob), y, f, s, res in zip(obs, measured, model_values, sigma, r):
        record["residuals"].append({"file": point.file, "row": point.row, "variant": point.variant, "column": ob.column,
                                    "source": point.source,
                                    "overrides": dict(point.overrides), "measured": float(y), "model": float(f),
                                    "sigma": float(s), "sigma_stated": ob.sigma is not None, "residual": float(res)})
    if prob.predict:
        record["predictions"] = _predictions(prob, model, values, u, cov_u, weak)
    if fit.status <= 0:
        raise CalibrationFailed(f"{prob.setup.path}: calibration did not converge after {model.evaluations} "
                                f"evaluations ({fit.message}); the values found so far are in the record", record)
    if identified.exact and not identified.singular.any():
        record["status"] = "exactly determined, no uncertainty"
    elif weak.any():
        record["status"] = "converged, not identifiable"
    return record


def _predictions(prob: Problem, model: _Model, values: list[float], u: np.ndarray, cov_u: np.ndarray,
                 weak: np.ndarray) -> list[dict]:
    """The held-out points at the fitted values, each with its standard error from the parameter
    covariance (g C g^T, g the forward-difference gradient), none where a parameter is not identifiable."""
    k = len(prob.parameters)
    steps = [FD_STEP if x + FD_STEP <= 1.0 else -FD_STEP for x in u]
    vectors = [values] + [[q.value(float(x)) for q, x in zip(prob.parameters, u + np.eye(k)[j] * steps[j])]
                          for j in range(k)]
    out = model.values("predict", prob.predict, vectors)
    f0 = out[0]
    G = np.stack([(out[j + 1] - f0) / steps[j] for j in range(k)], axis=1)
    rows = []
    for i, (point, ob) in enumerate(_observations(prob.predict)):
        error = None
        if not weak.any():
            g = G[i]
            error = float(math.sqrt(max(float(g @ cov_u @ g), 0.0)))
        rows.append({"file": point.file, "row": point.row, "variant": point.variant, "column": ob.column,
                     "source": point.source,
                     "overrides": dict(point.overrides),
                     "measured": ob.value, "sigma": ob.sigma, "predicted": float(f0[i]), "standard_error": error})
    return rows
