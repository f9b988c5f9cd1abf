"""Command line: ``cosim run SCENARIO.yaml [--out DIR]``.

Exit codes: 0 success, 1 the simulation failed, 2 bad input (scenario file, arguments).
Errors are one line each on stderr, never a traceback.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from tqdm import tqdm

from .results import summary_dict, write_results
from .scenario.loader import ScenarioError, load_scenario
from .simulate import SimulationError, run_variant

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT = 0, 1, 2


def _error(message: str) -> None:
    print(f"cosim: error: {message}", file=sys.stderr)


def cmd_run(args: argparse.Namespace) -> int:
    try:
        scenario = load_scenario(args.scenario)
    except ScenarioError as exc:
        for problem in exc.problems:
            _error(problem)
        return EXIT_BAD_INPUT
    out_dir = Path(args.out) if args.out else Path("out") / scenario.name
    started = time.perf_counter()
    results = []
    bar = tqdm(scenario.variants, desc=scenario.name, unit="variant", disable=args.quiet or None, leave=False)
    try:
        for cfg in bar:
            bar.set_postfix_str(cfg.name)
            results.append(run_variant(cfg, progress=not args.quiet))
    except SimulationError as exc:
        _error(f"{scenario.path}: {exc}")
        return EXIT_FAILED
    finally:
        bar.close()
    summary = summary_dict(scenario.name, scenario.path, scenario.sha256, scenario.spec.mechanism.type,
                           results, time.perf_counter() - started)
    try:
        write_results(out_dir, summary, results)
    except OSError as exc:
        _error(f"{out_dir}: cannot write results ({exc.strerror or exc})")
        return EXIT_FAILED
    if not args.quiet:
        for r in results:
            m = r.metrics
            print(f"{scenario.name} [{r.name}]: torque peak {m['torque_peak']:.4g} N*m, "
                  f"rms {m['torque_rms']:.4g} N*m, work/cycle {m['work_per_cycle']:.4g} J")
        print(f"results in {out_dir}/ (summary.json, timeseries.csv)")
    return EXIT_OK


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line and exit code 2, as for bad scenarios
        _error(message)
        sys.exit(EXIT_BAD_INPUT)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="cosim", description="Resonance-balanced slider-crank and Scotch-yoke co-simulation")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    run = sub.add_parser("run", help="run every variant of a scenario file")
    run.add_argument("scenario", help="scenario YAML file")
    run.add_argument("--out", help="output directory (default: out/<scenario name>)")
    run.add_argument("-q", "--quiet", action="store_true", help="no progress bar or result lines")
    run.set_defaults(func=cmd_run)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except KeyboardInterrupt:
        _error("interrupted")
        return 130


if __name__ == "__main__":
    sys.exit(main())
