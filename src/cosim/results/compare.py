"""Compare the summary metrics of two `cosim reproduce` (or `cosim run`) output folders.

    python -m cosim.results.compare OLD_DIR NEW_DIR [--rtol 1e-9]

Every summary.json under OLD_DIR is matched by its relative path under NEW_DIR; every metric of
every variant must agree to `rtol` relative, or to `atol` absolute (SI units) for values that are
zero up to round-off (a work per cycle of 1e-7 J that cancels from terms of 1 J). Prints one line per difference and exits 1 if there is any (a missing run or metric counts),
0 otherwise. Used to show a refactoring leaves every result unchanged.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path


def _metrics(path: Path) -> dict[str, dict[str, float]]:
    summary = json.loads(path.read_text())
    return {v: d.get("metrics", {}) for v, d in summary.get("variants", {}).items()}


def compare(old: Path, new: Path, rtol: float = 1e-9, atol: float = 1e-12) -> tuple[list[str], int]:
    """Differences between the run folders under `old` and `new`, and the number of values compared."""
    differences, compared = [], 0
    old_runs = sorted(p.relative_to(old) for p in Path(old).rglob("summary.json"))
    if not old_runs:
        return [f"{old}: no summary.json below it"], 0
    for rel in old_runs:
        if not (new / rel).is_file():
            differences.append(f"{rel}: missing in {new}")
            continue
        before, after = _metrics(old / rel), _metrics(new / rel)
        for variant, metrics in before.items():
            if variant not in after:
                differences.append(f"{rel} [{variant}]: variant missing")
                continue
            for name, a in metrics.items():
                b = after[variant].get(name)
                compared += 1
                if b is None:
                    differences.append(f"{rel} [{variant}] {name}: missing (was {a!r})")
                elif not math.isclose(a, b, rel_tol=rtol, abs_tol=atol):
                    rel_diff = abs(b - a) / max(abs(a), 1e-300)
                    differences.append(f"{rel} [{variant}] {name}: {a!r} -> {b!r} (relative {rel_diff:.3g})")
    return differences, compared


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m cosim.results.compare", description=__doc__.splitlines()[0])
    parser.add_argument("old", type=Path)
    parser.add_argument("new", type=Path)
    parser.add_argument("--rtol", type=float, default=1e-9)
    parser.add_argument("--atol", type=float, default=1e-12, help="absolute floor, SI (default 1e-12)")
    args = parser.parse_args(argv)
    differences, compared = compare(args.old, args.new, args.rtol, args.atol)
    for line in differences:
        print(line)
    print(f"{compared} metrics compared, {len(differences)} differences (rtol {args.rtol:g}, atol {args.atol:g})")
    return 1 if differences else 0


if __name__ == "__main__":
    sys.exit(main())
