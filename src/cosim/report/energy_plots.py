"""The energy books in pictures and one table (issue 38 items 4 and 5), per scenario with a conventional
and a resonance variant (results.energy.pairs): the saving in drive work explained sink by sink
(results.energy.saving_table, the residual row shown), an energy-flow diagram of each variant
(matplotlib.sankey: the drive's work in, each sink out, every value the books') and the power through
each flow over the revolution (the books' `power_profile`). Every number is read from the books; none is
recomputed. Units: J, W, s."""

from __future__ import annotations

import html
from pathlib import Path

from ..plotting import colour, plt, save
from ..results.energy import SavingRow, drives_crank, pairs, saving_check, saving_table
from ..results.files import safe_file_name
from .published import noise_floor, shown

#: a flow smaller than this share of the largest is drawn in the diagram's "other" arrow (its sum)
SMALL_FLOW = 0.01
#: a diagram whose largest flow is below this share of the throughput has no net flow to draw
NO_FLOW = 1e-9
#: the share of a saving the residuals' difference may be before the check line says so
RESIDUAL_SHARE = 0.1
#: resolution of these figures (a report draws one per scenario pair)
FIGURE_DPI = 80
#: the colours of the flows other than the drive (drawn in its variant's colour): none of the variants' red and blue
FLOW_COLOURS = ["tab:green", "tab:orange", "tab:purple", "tab:brown", "tab:gray", "tab:olive", "tab:cyan", "tab:pink",
                "black"]
#: the groups of a saving table shown, and how they are named
GROUP_NAMES = {"sink": "sink", "store": "store change", "residual": "balance residual",
               "drive": "drive work (the saving)",
               "motor": "motor", "outside": "FMU-FMU bond (outside the balance)"}


def energy_pairs(energies: dict[str, dict | None]) -> list[tuple[str, str]]:
    """The (conventional, resonance) variant pairs of a scenario whose books both runs have."""
    return [(c, r) for c, r in pairs(energies) if _usable(energies.get(c)) and _usable(energies.get(r))]


def _usable(energy) -> bool:
    """Books of the form results.energy writes (a summary.json is read, never trusted: one without books, or
    with books of another form, has no energy section)."""
    numbers = ("drive_work", "load_work", "residual", "throughput")
    maps = ("dissipated", "kinetic_energy_change", "potential_energy_change", "swing", "bonds")
    return (isinstance(energy, dict) and all(isinstance(energy.get(k), (int, float)) for k in numbers)
            and all(isinstance(energy.get(k), dict) for k in maps)
            and all(isinstance(b, dict) and isinstance(b.get("work"), (int, float)) for b in energy["bonds"].values()))


def _sankey_flows(energy: dict) -> list[tuple[str, float]]:
    """The diagram's flows [J], inputs positive: the drive's work, each sink out (a negative sink is an input),
    the stores' change and the residual; flows under SMALL_FLOW of the largest summed into one "other"."""
    terms = [("drive", energy["drive_work"])]
    terms += [(k, -v) for k, v in energy["dissipated"].items()]
    terms += [("load", -energy["load_work"])] if energy["load_work"] else []
    terms += [(f"{k} (FMU drive)" if drives_crank(k) else f"bond {k}", -b["work"]) for k, b in energy["bonds"].items()]
    stored = sum(energy["kinetic_energy_change"].values()) + sum(energy["potential_energy_change"].values())
    terms += [("stored", -stored), ("residual", -energy["residual"])]
    largest = max(abs(v) for _, v in terms)
    big = [(k, v) for k, v in terms if abs(v) >= SMALL_FLOW * largest]
    other = sum(v for _, v in terms if abs(v) < SMALL_FLOW * largest)
    return big + ([("other (each < 1 %)", other)] if other else [])


def _largest(energy: dict) -> float:
    return max(abs(v) for _, v in _sankey_flows(energy))


def _sankey(ax, variant: str, energy: dict, scale: float) -> None:
    """One variant's energy-flow diagram on `ax`, its arrows' widths 1 per `scale` [J] (the pair's largest
    flow, so the two diagrams compare); a note instead when nothing flows net."""
    from matplotlib.sankey import Sankey
    ax.set_axis_off()
    ax.set_title(f"{variant}: energy over the revolution [J]", fontsize=9)
    flows = _sankey_flows(energy)
    largest = max(abs(v) for _, v in flows)
    if largest <= NO_FLOW * energy["throughput"]:
        swing = ", ".join(f"{k} {v:.3g} J" for k, v in energy["swing"].items() if v > NO_FLOW * energy["throughput"])
        work = shown(energy["drive_work"], energy["throughput"], "{:.2g}")
        ax.text(0.5, 0.5, f"no net energy flow: drive work {work} J\n(the energy swings between"
                f" the stores:\n{swing})", ha="center", va="center", fontsize=8, wrap=True, transform=ax.transAxes)
        return
    outputs = [i for i, (_, v) in enumerate(flows) if v < 0]
    orientations = [0] * len(flows)
    for n, i in enumerate(sorted(outputs, key=lambda i: flows[i][1])[1:]):  # the largest out straight on
        orientations[i] = 1 if n % 2 == 0 else -1
    inputs = [i for i, (_, v) in enumerate(flows) if v > 0]
    for n, i in enumerate(sorted(inputs, key=lambda i: -flows[i][1])[1:]):
        orientations[i] = -1 if n % 2 == 0 else 1
    sankey = Sankey(ax=ax, scale=1.0 / scale, unit=None, format="%.3g", gap=0.35, margin=0.3,
                    tolerance=1e-6 * largest, offset=0.15)
    sankey.add(flows=[v for _, v in flows], labels=[f"{k}\n{abs(v):.3g}" for k, v in flows],
               orientations=orientations, pathlengths=[0.25 + 0.35 * (n % 2) for n in range(len(flows))], facecolor=colour(variant), alpha=0.35,
               edgecolor=colour(variant))
    for d in sankey.finish():
        for t in d.texts:
            t.set_fontsize(7)
    ax.set_aspect("equal", adjustable="box")  # Sankey's 'datalim' against the limits it fixed: a logged warning


def _power(ax, variant: str, energy: dict) -> None:
    """The power through each flow of one variant over the revolution [W] (the books' power_profile)."""
    profile = energy.get("power_profile")
    if not isinstance(profile, dict) or not isinstance(profile.get("power"), dict):
        ax.set_axis_off()
        ax.text(0.5, 0.5, f"{variant}: no power profile in its summary.json (written before cosim recorded one)",
                ha="center", va="center", fontsize=8, transform=ax.transAxes)
        return
    others = iter(FLOW_COLOURS * (1 + len(profile["power"]) // len(FLOW_COLOURS)))
    for flow, power in profile["power"].items():
        c = colour(variant) if flow == "drive" else next(others)  # the same flow the same colour in both panels
        if any(power):
            ax.plot(profile["time"], power, lw=1.4 if flow == "drive" else 0.9, label=flow, color=c)
    ax.axhline(0.0, color="black", lw=0.5)
    ax.set(xlabel="time from the revolution's start [s]", ylabel="power [W]",
           title=f"{variant}: power through each flow (drive in; sinks, bonds out)")
    ax.title.set_fontsize(9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=6)


def pair_figure(scenario: str, conventional: str, resonance: str, energies: dict[str, dict], out: Path) -> str:
    """Write <scenario>-energy-<conventional>.png: each variant's energy-flow diagram over its power through
    each flow, side by side; returns the file name."""
    pyplot = plt()
    fig, axes = pyplot.subplots(2, 2, figsize=(9, 5.8), gridspec_kw={"height_ratios": [1.2, 1]})
    axes[1, 0].sharey(axes[1, 1])
    scale = max(_largest(energies[v]) for v in (conventional, resonance))
    for col, variant in enumerate((conventional, resonance)):
        _sankey(axes[0, col], variant, energies[variant], scale)
        _power(axes[1, col], variant, energies[variant])
    fig.suptitle(f"{scenario}: where the drive's energy goes", fontsize=10)
    fig.subplots_adjust(left=0.08, right=0.99, bottom=0.09, top=0.92, wspace=0.22, hspace=0.3)
    name = f"{safe_file_name(scenario)}-energy-{safe_file_name(conventional)}.png"
    return save(fig, out / name, dpi=FIGURE_DPI, tight=False, palette=True)


def _rows_shown(rows: list[SavingRow], scale: float) -> list[list[str]]:
    """The rows' cells, each value in J to 6 digits, or 0 with the noise floor when it is round-off at `scale`
    (the pair's throughput: report.published.shown)."""
    def j(x: float) -> str:
        return shown(x, scale, "{:.6g}")
    return [[GROUP_NAMES[r.group], r.term, j(r.conventional), j(r.resonance), j(r.saving)] for r in rows]


HEAD = ["", "term", "conventional [J]", "resonance [J]", "saving [J]"]


def _check_line(conventional: str, resonance: str, rows: list[SavingRow], scale: float) -> str:
    """The saving and what explains it, in a sentence (values as `_rows_shown`)."""
    check = saving_check(rows)
    c = {k: shown(v, scale, "{:.6g}") for k, v in check.items()}
    line = (f"{conventional} against {resonance}: the drive saves {c['drive_saving']} J per revolution; the sinks "
            f"and stores explain {c['explained']} J, the balance residuals {c['residual_saving']} J (the sum misses "
            f"by {c['miss']} J).")
    if "electrical_saving" in check:
        line += (f" The motor's electrical work saves {c['electrical_saving']} J (the sum of its shaft work, drag, "
                 f"copper, refused and residual rows misses by {c['electrical_miss']} J).")
    unresolved = sum(abs(r.conventional) + abs(r.resonance) for r in rows if r.group == "residual")
    if abs(check["drive_saving"]) > noise_floor(scale) and abs(check["drive_saving"]) <= unresolved:
        line += (f" The saving is within the two runs' balance residuals together ({unresolved:.3g} J): these books do "
                 "not resolve it.")
    elif abs(check["residual_saving"]) > RESIDUAL_SHARE * abs(check["drive_saving"]) > noise_floor(scale):
        line += (f" The balance residuals are {abs(check['residual_saving'] / check['drive_saving']):.0%} of the saving: "
                 "the sinks explain it only to that.")
    return line


def saving_sections(scenario: str, energies: dict[str, dict | None], out: Path) -> tuple[list[str], str]:
    """Per conventional/resonance pair of a scenario's variants (`energies`: variant -> its books or None) its
    saving table, the check that it adds up and its figure (written into `out`): as Markdown lines and as
    HTML; ([], '') for a scenario without such a pair."""
    md, parts = [], []
    for c, r in energy_pairs(energies):
        rows = saving_table(energies[c], energies[r])
        scale = max(energies[c]["throughput"], energies[r]["throughput"])
        figure = pair_figure(scenario, c, r, energies, out)
        md += [f"### {scenario}: the saving explained, {c} against {r}", "", _check_line(c, r, rows, scale), "",
               "| " + " | ".join(HEAD) + " |", "|" + " --- |" * len(HEAD),
               *("| " + " | ".join(cells) + " |" for cells in _rows_shown(rows, scale)), "",
               f"![{scenario}: energy flows of {c} and {r}]({figure})", ""]
        table = ("<table><tr>" + "".join(f"<th>{html.escape(h)}</th>" for h in HEAD) + "</tr>"
                 + "".join("<tr>" + "".join(f"<td>{html.escape(x)}</td>" for x in cells) + "</tr>"
                           for cells in _rows_shown(rows, scale)) + "</table>")
        parts.append(f"<p>{html.escape(_check_line(c, r, rows, scale))}</p>{table}<img src=\"{html.escape(figure)}\" "
                     f"alt=\"{html.escape(scenario)}: energy flows of {html.escape(c)} and {html.escape(r)}\">")
    return md, "\n".join(parts)
