"""The one published-vs-simulated check: a scenario's `published:` values against its run's metrics,
read from the run's summary.json (where the run recorded them)."""

from __future__ import annotations


def published_rows(run: dict) -> list[dict]:
    """Published values of the scenario (`published:` section) against the run's metrics."""
    rows = []
    summary = run["summary"]
    default_tol = float(summary.get("published_tolerance") or 0.03)
    for variant, values in (summary.get("published") or {}).items():
        metrics = run["summary"]["variants"].get(variant, {}).get("metrics", {})
        for metric, entry in (values or {}).items():
            entry = entry if isinstance(entry, dict) else {"value": entry}
            value = float(entry["value"])
            tol = float(entry.get("tolerance") if entry.get("tolerance") is not None else default_tol)
            absolute = float(entry.get("absolute") or 0.0)
            sim = metrics.get(metric)
            if sim is None:
                rows.append({"variant": variant, "metric": metric, "published": value, "simulated": None,
                             "deviation": None, "tolerance": tol, "passed": False, "note": "metric not in the run"})
                continue
            deviation = (sim - value) / value if value else None
            passed = abs(sim - value) <= tol * abs(value) + absolute
            note = entry.get("note", "")
            if not passed and not note and deviation is not None and abs(deviation) > 0.05:
                note = "UNEXPLAINED deviation over 5 %"
            rows.append({"variant": variant, "metric": metric, "published": value, "simulated": sim,
                         "deviation": deviation, "tolerance": tol, "passed": passed, "note": note})
    return rows
