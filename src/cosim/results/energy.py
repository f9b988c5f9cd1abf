"""The energy books of one run over its window (the last full revolution): where the energy went, and
whether the books balance.

Every flow is integrated from the recorded samples; every store is the difference of its value at
the window's two ends. With every sign taken out of the mechanism (a sink is positive),

    residual = W_drive - sum dKE_body - dPE_spring - dPE_gravity - sum W_friction_joint - W_damping
               - W_load - sum W_bond                                                        [J]

and it is recorded relative to the energy that flowed through the window, the throughput
sum over flows of int |P| dt plus sum over stores of their total variation [J]. The residual of a
correct run is the error of the quadrature plus the solver's; the bound (`balance_bound`) is derived
from both (docs/energy.md), and a run over it is marked incomplete.

Quadrature: composite Simpson (scipy.integrate.simpson's formula, `simpson`, non-uniform samples allowed),
O(h^4). Its error on the net power is estimated by Richardson's comparison with Simpson on every other sample
(S_h - S_2h = 15 E_h for an O(h^4) rule); the bound takes |S_h - S_2h|, 15 times that estimate.
Units: J, W, s.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

#: the multiple of the solver's relative tolerance the balance may miss by (docs/energy.md): each
#: error-controlled step keeps the local error of the crank's state below rtol of its size, and the
#: energy is quadratic in the speed, so 2 rtol per step of the energy that flows in it, summed over the
#: steps of the window, is at most 2 rtol of the throughput per step in the worst case; the bound takes
#: 2 rtol per output sample of the window (the steps are at most the output step)
SOLVER_FACTOR = 2.0
#: the floor of the bound [relative]: the round-off of the sums (a few hundred terms of 1e-16)
ROUND_OFF = 1e-12


def _simpson(t: np.ndarray, p: np.ndarray) -> float:
    """Composite Simpson over the samples; split where two samples share a time (an event's before and
    after), each piece on its own (a zero-length interval carries no work)."""
    cuts = np.flatnonzero(np.diff(t) <= 0) + 1
    if len(cuts):
        pieces = zip(np.concatenate([[0], cuts]), np.concatenate([cuts, [len(t)]]))
        return sum(_simpson(t[a:b], p[a:b]) for a, b in pieces)
    if len(t) < 3:
        return float(np.trapezoid(p, t)) if len(t) == 2 else 0.0
    return simpson(t, p)


def simpson(t: np.ndarray, y: np.ndarray) -> float:
    """Composite Simpson's rule on increasing, irregularly spaced samples: scipy.integrate.simpson's formula
    (the parabola through each pair of intervals; with an odd number of intervals, the last one by
    Cartwright's correction), written out here because importing scipy.integrate costs a mechanism run
    0.2 s of its start-up (tests/test_start_up.py); tests/test_energy_balance.py holds it to scipy's."""
    h = np.diff(t)
    n = len(y)
    m = n - 1 if n % 2 == 0 else n  # the samples the paired intervals cover
    h0, h1 = h[0:m - 1:2], h[1:m - 1:2]
    hsum = h0 + h1
    total = float(np.sum(hsum / 6.0 * (y[0:m - 2:2] * (2.0 - h1 / h0) + y[1:m - 1:2] * (hsum * hsum / (h0 * h1))
                                       + y[2:m:2] * (2.0 - h0 / h1))))
    if n % 2 == 0:  # the last interval
        a, b = h[-2], h[-1]
        alpha = (2 * b * b + 3 * a * b) / (6 * (a + b))
        beta = (b * b + 3 * a * b) / (6 * a)
        eta = b ** 3 / (6 * a * (a + b))
        total += float(alpha * y[-1] + beta * y[-2] - eta * y[-3])
    return total


def integral(t: np.ndarray, p: np.ndarray) -> float:
    """int p dt over the samples [J from W], by composite Simpson."""
    return _simpson(t, p)


def quadrature_error(t: np.ndarray, p: np.ndarray) -> float:
    """|S_h - S_2h| of int p dt: 15 times Richardson's estimate of Simpson's error on these samples [J]."""
    if len(t) < 5:
        return float("inf")
    fine = _simpson(t, p)
    if len(t) % 2:  # an even number of intervals: every other sample keeps both ends
        return abs(fine - _simpson(t[::2], p[::2]))
    # an odd number: one end interval stays at the fine spacing, where the comparison cannot see its error;
    # once the last (every other sample from the start), once the first (from the end), the larger taken
    ends = (np.r_[t[0:-1:2], t[-1]], np.r_[p[0:-1:2], p[-1]]), (np.r_[t[0], t[1::2]], np.r_[p[0], p[1::2]])
    return max(abs(fine - _simpson(tc, pc)) for tc, pc in ends)


def jump_intervals(t: np.ndarray, reversing: list[np.ndarray], events: np.ndarray) -> np.ndarray:
    """The sample intervals [t_i, t_i+1] a jump of the power may fall in (bool per interval): where a joint
    with Coulomb friction or a velocity-reversing load (a stroke profile) reverses (one of `reversing`, its
    relative velocity, changes sign between the two samples), and where an FMU event falls strictly inside
    the interval (an event on a sample is split there by the quadrature already)."""
    flagged = np.zeros(max(len(t) - 1, 0), dtype=bool)
    for v in reversing:
        flagged |= np.signbit(v[1:]) != np.signbit(v[:-1])
    if len(events) and len(t) > 1:
        inside = np.searchsorted(t, events, side="right") - 1  # the interval each event time falls in
        keep = (inside >= 0) & (inside < len(t) - 1)
        inside, times = inside[keep], events[keep]
        flagged[inside[(times > t[inside]) & (times < t[inside + 1])]] = True
    return flagged


def jump_error(t: np.ndarray, p: np.ndarray, flagged: np.ndarray) -> float:
    """The quadrature's error bound from jumps of the net power `p` inside the `flagged` sample intervals [J]
    (jump_intervals). Where a sliding joint with Coulomb friction reverses, its friction force changes sign
    within the stiction velocity, far faster than the samples, and every joint force and friction power
    jumps with it; at an FMU event between samples its output jumps. Simpson's rule over a jump J inside a
    pair of intervals of size h errs by up to 2/3 h |J| (a unit step at x in [0, 2h]: h/3 (f0 + 4 f1 + f2)
    - (2h - x) lies in [-h/3, 2h/3]), and Richardson's comparison does not bound it (the error depends on
    where the jump falls, not on h^4). The jump is the power's change over the interval it falls in less
    the smooth change the neighbouring intervals' slopes give it: with dp_i = J + h_i p' + O(h^2 p''),
    J_i = dp_i - h_i/2 (dp_i-1 / h_i-1 + dp_i+1 / h_i+1) = J + O(h^2 p''); each flagged interval adds
    h_i |J_i| >= 2/3 h |J| (a margin of 3/2 for the O(h^2) rest). A kink (a load's |v|, the jump smoothed)
    errs by less, h^2 |dp'| / 8. The net power, not each flow: under a prescribed motion the flows' jumps
    cancel in it (it is the stores' smooth rate of change), and the term vanishes as it should."""
    h, dp = np.diff(t), np.diff(p)
    if not np.any(flagged):
        return 0.0
    slope = np.divide(dp, h, out=np.zeros_like(dp), where=h > 0)  # each interval's mean slope [W/s]
    if len(slope) < 3:
        return float(np.sum(h[flagged] * np.abs(dp[flagged])))
    left, right = np.r_[slope[1], slope[:-1]], np.r_[slope[1:], slope[-2]]  # an end interval: its one neighbour
    jump = dp - 0.5 * h * (left + right)
    return float(np.sum(h[flagged] * np.abs(jump[flagged])))


@dataclass
class Bond:
    """A power bond: effort times flow, positive into the FMU (out of the mechanism) [W]."""

    name: str
    power: np.ndarray
    description: str = ""


@dataclass
class Books:
    """What goes into the books of one run: every series over the whole run (the window is cut here).

    drive: power into the mechanism from its drive [W]; stores: energies {name: J} (kinetic per body,
    spring and gravity potential); dissipation: {name: W >= 0} (friction per joint, damping); load:
    power into the slider load [W]; bonds: power into each FMU [W]."""

    time: np.ndarray
    drive: np.ndarray
    kinetic: dict[str, np.ndarray]
    potential: dict[str, np.ndarray]
    dissipation: dict[str, np.ndarray]
    load: np.ndarray
    bonds: list[Bond] = field(default_factory=list)
    #: sliding velocities [m/s] of the joints with Coulomb friction: where one changes sign, the powers jump
    reversing: list[np.ndarray] = field(default_factory=list)
    #: the times of the FMUs' events [s]: the power may jump there
    events: np.ndarray = field(default_factory=lambda: np.zeros(0))


def _bond_figures(t: np.ndarray, p: np.ndarray, period: float) -> dict[str, float]:
    into, out = np.maximum(p, 0.0), np.maximum(-p, 0.0)
    work = integral(t, p)
    return {"work": work, "work_in": integral(t, into), "work_out": integral(t, out),
            "power_mean": work / period if period > 0 else 0.0,
            "power_peak_in": float(np.max(into)), "power_peak_out": float(np.max(out))}


def energy_books(books: Books, start: int, stop: int, rtol: float | None = None) -> dict:
    """The books over samples [start, stop] (inclusive): every term [J], the residual [J] and
    `balance_residual` relative to the throughput, each store's swing (largest less least) [J], with the bound it is held to (`balance_bound`):
    the quadrature's |S_h - S_2h| of the net power, plus SOLVER_FACTOR rtol per output sample of the
    window for a run through an error-controlled solver (rtol None: a prescribed motion, exact at its
    samples), both relative to the throughput, never below ROUND_OFF."""
    sl = slice(start, stop + 1)
    t = books.time[sl]
    period = float(t[-1] - t[0]) if len(t) > 1 else 0.0
    drive = integral(t, books.drive[sl])
    kinetic = {k: float(v[stop] - v[start]) for k, v in books.kinetic.items()}
    swing = {k: float(np.ptp(v[sl])) for k, v in (*books.kinetic.items(), *books.potential.items())}
    potential = {k: float(v[stop] - v[start]) for k, v in books.potential.items()}
    dissipated = {k: integral(t, v[sl]) for k, v in books.dissipation.items()}
    load = integral(t, books.load[sl])
    bonds = {b.name: _bond_figures(t, b.power[sl], period) | ({"description": b.description} if b.description else {})
             for b in books.bonds}
    residual = (drive - sum(kinetic.values()) - sum(potential.values()) - sum(dissipated.values()) - load
                - sum(b["work"] for b in bonds.values()))
    flows = [books.drive[sl], books.load[sl], *(v[sl] for v in books.dissipation.values()),
             *(b.power[sl] for b in books.bonds)]
    throughput = (sum(float(np.trapezoid(np.abs(p), t)) for p in flows)
                  + sum(float(np.sum(np.abs(np.diff(v[sl])))) for v in (*books.kinetic.values(), *books.potential.values())))
    net = books.drive[sl] - books.load[sl] - sum((v[sl] for v in books.dissipation.values()), np.zeros(len(t)))
    net = net - sum((b.power[sl] for b in books.bonds), np.zeros(len(t)))
    quadrature = quadrature_error(t, net)
    jumps = jump_error(t, net, jump_intervals(t, [v[sl] for v in books.reversing], np.asarray(books.events, float)))
    stored = sum((v[sl] for v in (*books.kinetic.values(), *books.potential.values())), np.zeros(len(t)))
    local = np.diff(stored) - 0.5 * np.diff(t) * (net[1:] + net[:-1])  # each sample interval's imbalance [J]
    worst = int(np.argmax(np.abs(local))) if len(local) else 0
    relative = abs(residual) / throughput if throughput > 0 else 0.0
    solver = SOLVER_FACTOR * rtol * (stop - start) if rtol is not None else 0.0
    bound = max(ROUND_OFF, ((quadrature + jumps) / throughput if throughput > 0 else 0.0) + solver)
    return {
        "drive_work": drive, "kinetic_energy_change": kinetic, "potential_energy_change": potential,
        "dissipated": dissipated, "load_work": load, "bonds": bonds, "swing": swing,
        "residual": residual, "throughput": throughput, "balance_residual": relative, "balance_bound": bound,
        "bound_terms": {"quadrature": quadrature / throughput if throughput > 0 else 0.0,
                        "friction_reversals": jumps / throughput if throughput > 0 else 0.0, "solver": solver,
                        "round_off": ROUND_OFF},
        "window": {"start_time": float(t[0]), "end_time": float(t[-1]), "samples": len(t)},
        "largest_interval": {"start_time": float(t[worst]), "end_time": float(t[min(worst + 1, len(t) - 1)]),
                             "imbalance": float(local[worst]) if len(local) else 0.0},
        "power_profile": power_profile(t, {"drive": books.drive[sl], "load": books.load[sl],
                                           **{k: v[sl] for k, v in books.dissipation.items()},
                                           **{b.name: b.power[sl] for b in books.bonds}}),
    }


#: the most evenly spaced samples of a window `power_profile` keeps (every k-th recorded sample, the window's last
#: kept; besides them each flow's largest and least): a reproduce's summaries carry one per variant
PROFILE_SAMPLES = 181
#: the significant digits of a power profile's values (a plot's; the books' figures are integrals of the full series)
PROFILE_DIGITS = 5


def power_profile(t: np.ndarray, flows: dict[str, np.ndarray], most: int = PROFILE_SAMPLES) -> dict:
    """The power through each of the books' flows over the window, for a plot [W]: `time` from the window's
    start [s] and `power` {flow: W} (drive in, the load, each friction joint and damping, each FMU bond: into
    the FMU), at every k-th recorded sample (at most `most`, the last one always) and where each flow is
    largest and least (a spike between them kept): the books' own series at those samples, to PROFILE_DIGITS
    significant digits, not integrated or recomputed (the books' figures are integrals of the full series)."""
    if not len(t):
        return {"time": [], "power": {k: [] for k in flows}}
    extremes = [i for v in flows.values() if len(v) for i in (int(np.argmax(v)), int(np.argmin(v)))]
    keep = np.unique(np.concatenate([np.arange(0, len(t), max(1, -(-len(t) // (most - 1)))), [len(t) - 1],
                                     extremes]).astype(int))
    digits = f"{{:.{PROFILE_DIGITS}g}}"
    return {"time": [float(digits.format(x)) for x in t[keep] - t[0]],
            "power": {k: [float(digits.format(x)) for x in np.asarray(v)[keep]] for k, v in flows.items()}}


def balance_failure(energy: dict) -> str | None:
    """The one-line reason a run's books do not balance, or None when they do."""
    if energy["balance_residual"] <= energy["balance_bound"]:
        return None
    w, worst = energy["window"], energy["largest_interval"]
    start = (", which begins at the run start: give a longer simulation.duration, so that the last revolution "
             "leaves the start-up, or a smaller simulation.output_step") if w["start_time"] == 0.0 else ""
    return (f"energy balance residual {energy['balance_residual']:.3g} exceeds bound {energy['balance_bound']:.3g}: "
            f"{energy['residual']:.6g} J of {energy['throughput']:.6g} J flowed over t = "
            f"{w['start_time']:.6g}-{w['end_time']:.6g} s is unaccounted for, most ({worst['imbalance']:.3g} J) between "
            f"t = {worst['start_time']:.6g} and {worst['end_time']:.6g} s (a force applied but not recorded, a lost "
            f"event, or a transient faster than simulation.output_step{start})")


def _column(group: str, name: str) -> str:
    """`energy_<group>_<name>`, a multi-slider unit's prefix kept in front (`c1.energy_kinetic_crank`)."""
    unit, _, own = name.rpartition(".")
    return f"{unit + '.' if unit else ''}energy_{group}_{own}"


def sink_metrics(energy: dict) -> dict[str, float]:
    """The books as flat metric columns for a sweep [J]: energy_drive_work, energy_load_work,
    energy_kinetic_<body>, energy_potential_<store>, energy_dissipated_<friction_J | damping>,
    energy_bond_<bond>, and energy_balance_residual (relative)."""
    out = {"energy_drive_work": energy["drive_work"], "energy_load_work": energy["load_work"]}
    out |= {_column("kinetic", k): v for k, v in energy["kinetic_energy_change"].items()}
    out |= {_column("potential", k): v for k, v in energy["potential_energy_change"].items()}
    out |= {_column("dissipated", k): v for k, v in energy["dissipated"].items()}
    out |= {_column("bond", k): v["work"] for k, v in energy["bonds"].items()}
    out["energy_balance_residual"] = energy["balance_residual"]
    return out


def unit_books(time: np.ndarray, dyn, params, fmu_force: np.ndarray | float = 0.0, prefix: str = "",
               bond_name: str = "slider_force", reversing_load: bool = False) -> Books:
    """The books' terms of one mechanism (a multi-slider machine's unit, prefixed `NAME.`) from its inverse
    dynamics `dyn` (cosim.mechanism.Dynamics) and parameters (MechanismParameters), with no drive:
    kinetic energy per body, spring and gravity potential, friction per friction joint, damping c v^2,
    the slider load's power (the external force less the FMUs' `fmu_force` [N], into the load) and,
    where an FMU pushes the slider, its bond (-F v, into the FMU); the relative speeds whose reversal makes
    a friction force jump, and the slider's velocity where `reversing_load` (a stroke profile load)."""
    v = dyn.kin.slider_velocity
    fmu = np.broadcast_to(np.asarray(fmu_force, dtype=float), v.shape)
    dissipation = {f"{prefix}friction_{j}": dyn.joint_losses[j] for j in dyn.joint_losses if j in params.friction}
    if params.slider_damping:
        dissipation[f"{prefix}damping"] = params.slider_damping * v * v
    bonds = [Bond(f"{prefix}{bond_name}", -fmu * v, "FMU force on the slider times the slider velocity")] \
        if np.any(fmu != 0.0) else []
    sliding = _relative_speeds(dyn.kin) if any(j in params.friction for j in dyn.joint_losses) else []
    if reversing_load:  # a stroke profile turns with the slider's velocity
        sliding.append(np.asarray(v, dtype=float))
    return Books(time, np.zeros_like(time), {f"{prefix}{k}": e for k, e in dyn.body_kinetic.items()},
                 {f"{prefix}spring": dyn.spring_energy, f"{prefix}gravity": dyn.gravity_energy},
                 dissipation, -(dyn.external_force - fmu) * v, bonds, sliding)


def _relative_speeds(kin) -> list[np.ndarray]:
    """Every relative speed of the mechanism's joints whose sign change reverses a Coulomb friction
    (cosim.mechanism's slider_crank and scotch_yoke friction functions): the crank's (joint A), the rod's
    relative to the crank and to the slider (B, C), the slider's (its guide D; the yoke's C, E) and the
    crank pin's along the Scotch yoke's slot (B) [rad/s or m/s]; the signs are all that is used."""
    speeds = [kin.speed, kin.slider_velocity]
    if getattr(kin, "rod_speed", None) is not None:
        speeds += [kin.rod_speed, kin.rod_speed - kin.speed]
    if getattr(kin, "pin_velocity", None) is not None:
        speeds.append(kin.pin_velocity[:, 1])
    return [np.asarray(v, dtype=float) for v in speeds]


def merge(time: np.ndarray, drive: np.ndarray, parts: list[Books], bonds: list[Bond] = (), events=()) -> Books:
    """One machine's books from its units' and the drive's power into it [W]."""
    return Books(time, drive, {k: e for b in parts for k, e in b.kinetic.items()},
                 {k: e for b in parts for k, e in b.potential.items()},
                 {k: e for b in parts for k, e in b.dissipation.items()},
                 sum((b.load for b in parts), np.zeros_like(time)), [x for b in parts for x in b.bonds] + list(bonds),
                 [v for b in parts for v in b.reversing], np.asarray(events, dtype=float))


def motor_books(time: np.ndarray, split: dict[str, np.ndarray], start: int, stop: int) -> dict:
    """A motor's books over samples [start, stop] [J] from its power split (cosim.drives.MotorLosses.
    power_split): electrical work in = shaft work out + drag + copper + refused, and the residual."""
    sl = slice(start, stop + 1)
    work = {k: integral(time[sl], v[sl]) for k, v in split.items()}
    out = {"electrical_work": work["electrical"], "shaft_work": work["shaft"], "drag_loss": work["drag"],
           "copper_loss": work["copper"], "refused": work["refused"]}
    out["residual"] = work["electrical"] - work["shaft"] - work["drag"] - work["copper"] - work["refused"]
    return out


def fmu_bonds(time: np.ndarray, series: dict[str, np.ndarray], bonds: dict[str, tuple[str, str, int]],
              start: int, stop: int) -> dict[str, dict[str, float]]:
    """The FMU-FMU bonds over samples [start, stop]: per bond, sign * effort * flow [W] integrated both ways
    [J], its mean and peaks each way [W] (outside the mechanism's balance: the energy passes between FMUs)."""
    sl = slice(start, stop + 1)
    t = time[sl]
    period = float(t[-1] - t[0]) if len(t) > 1 else 0.0
    return {name: _bond_figures(t, sign * series[effort][sl] * series[flow][sl], period) | {
        "effort": effort, "flow": flow, "sign": sign} for name, (effort, flow, sign) in bonds.items()}


@dataclass(frozen=True)
class SavingRow:
    """One row of `saving_table`: a term of the books of two runs [J] and the saving in it (conventional
    less resonance; positive: the resonance setup has less of it). `group`: "sink" (a friction joint,
    damping, the load, an FMU bond: what the drive pays for), "store" (a kinetic or potential energy
    change over the window, about 0 over a revolution at constant speed), "residual" (the balance's),
    "drive" (the drive's work, and an FMU's on the crank, `crank_torque in (FMU drive)`: the bond's work
    negated, the energy it puts in; together the sum of the rows above them), "motor" (a DC motor's electrical books:
    electrical work = shaft work + drag + copper + refused, and its residual), "outside" (an FMU-FMU bond:
    outside the mechanism's balance, not summed)."""

    term: str
    group: str
    conventional: float
    resonance: float

    @property
    def saving(self) -> float:
        return self.conventional - self.resonance


def _energy_of(run) -> dict:
    """A run's books: a Run's `energy`, a summary.json variant's `energy`, or the books themselves."""
    energy = getattr(run, "energy", None) if not isinstance(run, dict) else run.get("energy", run)
    if not isinstance(energy, dict) or "drive_work" not in energy:
        raise ValueError("saving_table: a run without energy books (no full last revolution)")
    return energy


def _terms(energy: dict) -> dict[tuple[str, str], float]:
    """Every term of one run's books as {(group, term): J}, sinks positive (docs/energy.md)."""
    out = {("sink", f"dissipated {k}"): v for k, v in energy["dissipated"].items()}
    out[("sink", "load_work")] = energy["load_work"]
    out |= {("sink", f"bond {k}"): b["work"] for k, b in energy["bonds"].items() if not drives_crank(k)}
    out |= {("store", f"kinetic {k}"): v for k, v in energy["kinetic_energy_change"].items()}
    out |= {("store", f"potential {k}"): v for k, v in energy["potential_energy_change"].items()}
    out[("residual", "residual")] = energy["residual"]
    out[("drive", "drive_work")] = energy["drive_work"]
    # an FMU that drives the crank (a servo, a motor on a VFD) is the drive: its bond's work into the mechanism
    out |= {("drive", f"{k} in (FMU drive)"): -b["work"] for k, b in energy["bonds"].items() if drives_crank(k)}
    motor = energy.get("motor")
    if motor:
        out |= {("motor", f"motor {k}"): motor[k] for k in ("shaft_work", "drag_loss", "copper_loss", "refused",
                                                             "residual", "electrical_work")}
    out |= {("outside", f"fmu_bond {k}"): b["work"] for k, b in (energy.get("fmu_bonds") or {}).items()}
    return out


def drives_crank(bond: str) -> bool:
    """An FMU's torque on the crank: the drive's energy (the bond's work out of the mechanism, negated)."""
    return bond.rpartition(".")[2] == "crank_torque"


#: the order of the groups in a saving table: what sums to the drive's work, then the drive, the motor, the rest
GROUP_ORDER = ("sink", "store", "residual", "drive", "motor", "outside")


def saving_table(conventional, resonance) -> list[SavingRow]:
    """The saving in drive work explained, term by term (issue 38 item 4): per term of the books of a
    conventional and a resonance run (each a Run, a summary.json variant or its `energy` mapping) its
    value in each [J] and the saving (conventional less resonance). A term one run has and the other not
    is 0 in that one. The sink, store and residual rows' savings sum to the drive_work row's (the books'
    definition of the residual; `saving_check` says by how much it misses, the round-off of the sums);
    a motor's rows sum to its electrical work likewise. An FMU driving the crank (a bond `crank_torque`) is a
    drive row, not a sink: a servo's or a VFD motor's energy is the drive's. Nothing is recomputed: every value
    is the books'."""
    a, b = _terms(_energy_of(conventional)), _terms(_energy_of(resonance))
    keys = list(dict.fromkeys([*a, *b]))
    keys.sort(key=lambda k: GROUP_ORDER.index(k[0]))
    return [SavingRow(term, group, a.get((group, term), 0.0), b.get((group, term), 0.0)) for group, term in keys]


def saving_check(rows: list[SavingRow]) -> dict[str, float]:
    """How well a saving table adds up [J]: `drive_saving` (the drive rows'), `explained` (the sum of
    the sink and store rows' savings), `residual_saving` (the residual row's) and `miss` (drive_saving less
    explained less residual_saving: round-off, about 1e-16 of the terms); with a motor's rows also
    `electrical_saving` and `electrical_miss` (it less the savings of shaft work, drag, copper, refused and
    the motor's residual)."""
    drive = sum(r.saving for r in rows if r.group == "drive")
    explained = sum(r.saving for r in rows if r.group in ("sink", "store"))
    residual = sum(r.saving for r in rows if r.group == "residual")
    out = {"drive_saving": drive, "explained": explained, "residual_saving": residual,
           "miss": drive - explained - residual}
    motor = {r.term: r.saving for r in rows if r.group == "motor"}
    if motor:  # a motor's books: electrical work = shaft work + drag + copper + refused + its residual
        out["electrical_saving"] = motor["motor electrical_work"]
        out["electrical_miss"] = motor["motor electrical_work"] - sum(v for k, v in motor.items()
                                                                      if k != "motor electrical_work")
    return out


def pairs(variants) -> list[tuple[str, str]]:
    """The (conventional, resonance) pairs among variant names: a name with `conventional` in it and the one
    with `resonance` (else `spring`) in its place (conventional/resonance, b-conventional/b-resonance,
    conventional-punching/resonance-punching, 1bar-126.4-conventional/1bar-126.4-spring)."""
    names = list(variants)
    out = []
    for n in (n for n in names if "conventional" in n):
        other = next((n.replace("conventional", w) for w in ("resonance", "spring")
                      if n.replace("conventional", w) in names), None)
        if other:
            out.append((n, other))
    return out
