"""The one published-vs-simulated check, used by `cosim report`, the study reports and the tests.

A scenario's `published:` section (one place per published value) gives, per variant and metric,
the published value, its rounding (half a unit of the last printed digit, or a plot's reading
error), the model tolerance fixed in advance (at most 2 %), and the verdict the evidence is expected
to support with its cause or fitted parameter. The verdict of a row follows from the numbers:

* **reproduced**: |simulated - published| <= rounding + tolerance |published|;
* **fitted**: a parameter was chosen to match this value (the row names it);
* **not reproducible**: the text's data contradict each other (the row says how);
* **deviates**: outside the allowance; the cause is given, or the row reads UNEXPLAINED.

A row whose computed verdict differs from the scenario's `expect` is `inconsistent`: the tests
fail on it, so a model change that moves a result across its allowance is noticed.
"""

from __future__ import annotations

import html
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Row:
    source: str  # scenario (or study) name
    variant: str
    metric: str
    published: float
    simulated: float | None
    rounding: float
    tolerance: float
    expect: str
    cause: str = ""
    fitted: str | None = None
    where: str = ""  # the table or figure of the dissertation
    computed_by: str = ""  # a study that computes the quantity (else a run metric)
    unit: str = ""  # the value's SI unit where the metric's name does not give it
    same_as: str = ""  # SCENARIO/VARIANT/METRIC of the same computation published in another table
    reading: str = ""  # how the published number is read where the text leaves a choice

    @property
    def read_as(self) -> str:
        """The reading a reader sees: what the metric is (a run metric's definition, or the study computing
        it), and the declared reading of the published number."""
        from ..results.metrics import metric_definition
        what = f"computed by the {self.computed_by} study" if self.computed_by else metric_definition(self.metric)
        return "; ".join(part for part in (what, self.reading) if part) or "-"

    @property
    def allowance(self) -> float:
        return self.rounding + self.tolerance * abs(self.published)

    @property
    def deviation(self) -> float | None:
        if self.simulated is None or self.published == 0:
            return None
        return (self.simulated - self.published) / self.published

    @property
    def within(self) -> bool:
        return self.simulated is not None and abs(self.simulated - self.published) <= self.allowance

    @property
    def verdict(self) -> str:
        if self.simulated is None:
            return "deviates"
        if self.expect == "not reproducible":
            return "not reproducible"
        if self.expect == "fitted":
            return "fitted"
        return "reproduced" if self.within else "deviates"

    @property
    def explanation(self) -> str:
        if self.simulated is None:
            return "metric not in the run"
        if self.verdict == "fitted":
            return f"fitted: {self.fitted}" + (f"; {self.cause}" if self.cause else "")
        if self.verdict in ("deviates", "not reproducible"):
            return self.cause or "UNEXPLAINED"
        return self.cause

    @property
    def consistent(self) -> bool:
        """The computed verdict is the one the scenario expects (a reproduced row reproduces, a
        row declared as deviating really is outside its allowance)."""
        if self.simulated is None:
            return False
        if self.expect == "reproduced":
            return self.within
        if self.expect == "deviates":
            return not self.within and bool(self.cause)
        if self.expect == "not reproducible":  # one that the model now reproduces is noticed
            return not self.within and bool(self.cause)
        return bool(self.fitted)  # a fit names the parameter chosen and what it was fitted on


def rows_for(source: str, published: dict[str, dict[str, dict[str, Any]]], default_tolerance: float,
             metrics: dict[str, dict[str, float]], study: str = "") -> list[Row]:
    """Rows of a published section (as recorded in summary.json) against metrics per variant: the run
    metrics' rows, or with `study` the rows of the quantities that study computes."""
    rows = []
    for variant, values in (published or {}).items():
        for metric, entry in (values or {}).items():
            if entry.get("computed_by", "") != study:
                continue
            tolerance = entry.get("tolerance")
            rows.append(Row(source, variant, metric, float(entry["value"]),
                            metrics.get(variant, {}).get(metric), float(entry.get("rounding") or 0.0),
                            float(default_tolerance if tolerance is None else tolerance),
                            entry.get("expect", "reproduced"), entry.get("cause", ""), entry.get("fitted"),
                            entry.get("source", ""), study, entry.get("unit", ""), entry.get("same_as", ""),
                            entry.get("reading", "")))
    return rows


def scenario_rows(scenario, runs: dict, study: str = "", extra: dict[str, dict[str, float]] | None = None) -> list[Row]:
    """Rows of a parsed scenario's published section against its runs ({variant: Run}); with `study`,
    the rows of the quantities that study computes, from `extra` ({variant: {quantity: value}})."""
    published = {v: {m: p.model_dump() for m, p in values.items()} for v, values in (scenario.spec.published or {}).items()}
    metrics = {v: dict(r.metrics) for v, r in runs.items()}
    for v, values in (extra or {}).items():
        metrics.setdefault(v, {}).update(values)
    return rows_for(scenario.name, published, scenario.spec.published_tolerance, metrics, study)


#: the fields of a Row as summary.json records them (`row_record`), besides its computed verdict
_ROW_FIELDS = ("source", "variant", "metric", "published", "simulated", "rounding", "tolerance", "expect", "cause",
               "fitted", "where", "computed_by", "unit", "same_as", "reading")


def row_record(r: Row) -> dict[str, Any]:
    """A row as summary.json records it: its fields, and the verdict, deviation and allowance computed
    from them (what `cosim run` counts, the report shows and a user reads are this one computation)."""
    return {**{f: getattr(r, f) for f in _ROW_FIELDS}, "verdict": r.verdict, "deviation": r.deviation,
            "allowance": r.allowance, "explanation": r.explanation}


def published_rows(run: dict) -> list[Row]:
    """The rows of a run folder read by results.files.read_run: the rows the run recorded
    (`published_rows`, with their verdicts), else those of its recorded published values and metrics."""
    s = run["summary"]
    recorded = s.get("published_rows")
    if isinstance(recorded, list):
        return [Row(**{f: entry.get(f) if f in ("simulated", "fitted") else entry.get(f, "") for f in _ROW_FIELDS})
                for entry in recorded if isinstance(entry, dict)]
    return rows_for(s["scenario"], s.get("published") or {}, float(s.get("published_tolerance", 0.015)),
                    {v: d.get("metrics", {}) for v, d in s["variants"].items()})


def verdict_lines(scenario_name: str, rows: list[Row]) -> list[str]:
    """One line per variant with published values: its verdict counts."""
    lines = []
    for variant in dict.fromkeys(r.variant for r in rows):
        tally = ", ".join(f"{n} {v}" for v, n in counts([r for r in rows if r.variant == variant]).items())
        lines.append(f"{scenario_name} [{variant}]: published values: {tally}")
    return lines


#: a value below this fraction of its quantity's scale (at least 1 SI unit) is round-off of an exact zero
#: (a Scotch-yoke at resonance: 1e-15 N m), shown as 0 beside this floor, never as a number
NOISE_FLOOR = 1e-12


def noise_floor(scale: float) -> float:
    return NOISE_FLOOR * max(1.0, abs(scale))


def shown(value: float, scale: float, fmt: str = "{:.5g}") -> str:
    """A value for a table: formatted, or '0 (< floor)' when it is round-off at `scale`."""
    return f"0 (< {noise_floor(scale):.0e})" if abs(value) <= noise_floor(scale) else fmt.format(value)


HEAD = ["source", "variant", "metric", "unit", "published", "cosim", "deviation", "allowance", "verdict",
        "cause / fitted", "reading"]

#: 1 rpm in rad/s
RPM = 2 * 3.141592653589793 / 60


def display_unit(unit: str) -> tuple[str, float]:
    """The unit a table shows an SI value in and the factor to it: pressures in bar (the dissertation's),
    speeds in rad/s with rpm beside them (`shown_in`); others as they are."""
    return ("bar", 1e-5) if unit == "Pa" else ("rad/s (rpm)", 1.0) if unit == "rad/s" else (unit, 1.0)


def shown_in(value: float, unit: str, scale: float, fmt: str = "{:.5g}") -> str:
    """An SI value in its table unit (`display_unit`): a pressure in bar, a speed in rad/s and rpm."""
    shown_unit, factor = display_unit(unit)
    text = shown(value * factor, scale * factor, fmt)
    return f"{text} ({value / RPM:.5g})" if unit == "rad/s" and not text.startswith("0 (<") else text


def row_key(r: Row) -> str:
    """A row's identity across reports: its scenario or study, the table it is published in, its variant
    and metric (a study can give one metric of one variant in two tables)."""
    return f"{r.source}|{r.where}|{r.variant}|{r.metric}"


def fit_record(rows: list[Row]) -> dict[str, float]:
    """The deviation each fitted row had when its fit was made or last checked (row_key -> relative
    deviation), kept in verdicts.json beside the verdicts: `drifted_fits` holds later runs to it."""
    return {row_key(r): r.deviation for r in rows if r.verdict == "fitted" and r.deviation is not None}


def drifted_fits(rows: list[Row], record: dict[str, float]) -> list[str]:
    """The fitted rows that moved away from their fit: deviation now against the one recorded
    (`fit_record`), by more than the row's allowance (relative to the published value); a fitted row with
    no record is named too (its fit is not on file yet: `cosim reproduce` writes it)."""
    problems = []
    for r in rows:
        if r.verdict != "fitted" or r.deviation is None:
            continue
        key = row_key(r)
        if key not in record:
            problems.append(f"{key}: fitted, but no recorded fit")
        elif abs(r.deviation - float(record[key])) > r.allowance / abs(r.published):
            problems.append(f"{key}: drifted from its fit ({100 * float(record[key]):+.3g} % then, "
                            f"{100 * r.deviation:+.3g} % now, allowance {100 * r.allowance / abs(r.published):.3g} %)")
    return problems


def cells(r: Row, previous: dict[str, str] | None = None) -> list[str]:
    """A row's table cells (pressures in bar, speeds in rad/s and rpm: `display_unit`); its verdict says
    what it was when `previous` (row_key -> verdict of the last report) had another one."""
    from ..results.metrics import metric_unit
    verdict = r.verdict
    before = (previous or {}).get(row_key(r))
    if before is not None and before != verdict:
        verdict = f"{verdict} (changed: was {before})"
    unit = r.unit or metric_unit(r.metric)
    shown_unit, factor = display_unit(unit)
    return [f"{r.source}{' (' + r.where + ')' if r.where else ''}", r.variant, r.metric, shown_unit or "-",
            shown_in(r.published, unit, 0.0),
            "-" if r.simulated is None else shown_in(r.simulated, unit, r.published),
            "-" if r.deviation is None else f"{100 * r.deviation:+.2f} %",
            f"{r.rounding * factor:.3g} + {100 * r.tolerance:.1f} %", verdict, r.explanation, r.read_as]


def readings(rows: list[Row]) -> list[str]:
    """The distinct readings of a table's rows, in order: a table states each once, its rows refer to them
    by number (`reading_note`)."""
    return list(dict.fromkeys(r.read_as for r in rows))


def reading_ref(r: Row, notes: list[str]) -> str:
    """A row's reading cell: the number of its reading among the table's `notes` ([1], [2], ...)."""
    return f"[{notes.index(r.read_as) + 1}]"


def markdown_table(rows: list[Row], previous: dict[str, str] | None = None) -> list[str]:
    """The rows as a Markdown table; each reading stated once under it, the rows giving its number."""
    notes = readings(rows)
    lines = ["| " + " | ".join(HEAD) + " |", "|" + " --- |" * len(HEAD)]
    lines += ["| " + " | ".join(c.replace("|", "/") for c in [*cells(r, previous)[:-1], reading_ref(r, notes)]) + " |"
              for r in rows]
    return lines + ([""] + [f"* Reading [{i}]: {note}" for i, note in enumerate(notes, 1)] if rows else [])


def html_table(rows: list[Row], previous: dict[str, str] | None = None, links: dict[str, str] | None = None) -> str:
    """The rows as an HTML table; a row whose verdict changed since `previous` is marked (class changed),
    its source links to `links[row_key]` (the plot of its quantity) or else `links[source]` (a study's report).
    Each reading is stated once, under the table; the rows give its number."""
    notes = readings(rows)
    head = "".join(f"<th>{html.escape(h)}</th>" for h in HEAD)
    body = []
    for r in rows:
        values = [*cells(r, previous)[:-1], reading_ref(r, notes)]
        first = html.escape(values[0])
        target = (links or {}).get(row_key(r)) or (links or {}).get(r.source)
        if target:
            first = f'<a href="{html.escape(target)}">{first}</a>'
        changed = " class=\"changed\"" if "(changed: was" in values[8] else ""
        body.append(f"<tr{changed}><td>{first}</td>" + "".join(f"<td>{html.escape(c)}</td>" for c in values[1:]) + "</tr>")
    note = "".join(f"<li>[{i}] {html.escape(n)}</li>" for i, n in enumerate(notes, 1))
    return f"<table><tr>{head}</tr>{''.join(body)}</table>" + (f'<ul class="reading">{note}</ul>' if notes else "")


#: the four verdicts, in the order the tables and the scoreboard give them
VERDICTS = ("reproduced", "fitted", "deviates", "not reproducible")


def distinct(rows: list[Row]) -> list[Row]:
    """The rows without those that show a computation another table publishes too (`same_as`)."""
    return [r for r in rows if not r.same_as]


def counts(rows: list[Row]) -> dict[str, int]:
    out = {v: 0 for v in VERDICTS}
    for r in rows:
        out[r.verdict] += 1
    return out
