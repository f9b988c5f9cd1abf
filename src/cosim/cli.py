"""Command line: ``cosim COMMAND ...`` (``cosim --help``). Each command parses its input, makes one
call into the package and writes what it returns.

Exit codes: 0 success, 1 the simulation failed (`RunError`), 2 bad input (`InputError`: scenario
file, arguments), 130 interrupted (Ctrl-C), 143 terminated (SIGTERM; 129 for SIGHUP, a closed
terminal): interrupted or terminated, a command leaves no temporary file and no half-written result.
Errors are one line each on stderr, never a traceback.
"""

from __future__ import annotations

import argparse
import errno
import gc
import math
import re
import sys
import time
from pathlib import Path

from .errors import CosimError, InputError, ScenarioError, SimulationError

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT = 0, 1, 2

#: set by `entry`: this process ends when the command does (the console script, python -m cosim.cli)
_ONE_SHOT = False
#: the process `entry` runs in, whose SIGTERM / SIGHUP raise `Terminated` (forked workers have another pid)
_MAIN_PID = -1


def _error(message: str) -> None:
    """One line on stderr: a control character (a newline or a terminal escape in a file name) is shown
    escaped, never acted on."""
    shown = "".join(c if c.isprintable() else repr(c)[1:-1] for c in str(message))
    print(f"cosim: error: {shown}", file=sys.stderr)


def _start_up_done() -> None:
    """The end of a one-shot process's start-up (see `entry`): what the imports and the scenario
    parsing built is long-lived, so it is frozen out of every later garbage-collector pass
    (gc.freeze), and the collector, paused until now, runs again. Once per process; a no-op for
    in-process callers of `main` (tests, notebooks)."""
    global _ONE_SHOT
    if _ONE_SHOT:
        _ONE_SHOT = False
        gc.freeze()
        gc.enable()


def _load(path: str, package: Path | None = None):
    """Parse and assemble a scenario file (extracted from the SSP `package`, when given): every problem
    is found before any work starts."""
    from .assemble import assemble_scenario
    from .scenario.loader import load_scenario
    try:
        scenario = load_scenario(path, package)
        return scenario, assemble_scenario(scenario)
    finally:
        _start_up_done()


def _run_all(scenario, systems, progress: bool):
    """Run every variant; a solver failure names the scenario file."""
    from .engine.run import run_system
    from .progress import progress_bar
    bar = progress_bar(systems, show=progress, desc=scenario.name, unit="variant", leave=False)
    results = []
    try:
        for system in bar:
            bar.set_postfix_str(system.name)
            results.append(run_system(system, progress=progress))
    except SimulationError as exc:
        raise SimulationError(f"{scenario.label}: {exc}") from None
    finally:
        bar.close()
    return results


def cmd_ssp_run(args: argparse.Namespace, system) -> int:
    """`cosim run SYSTEM.ssp`: the SSP system (read by cmd_run) on its own with the fixed-step master."""
    from .engine.fixed_step import run_ssp
    from .results.files import RUN_FILES, check_out_dir, exclusive, results_folder, safe_file_name, write_results
    from .results.inputs import refuse_overwriting_inputs, ssp_inputs
    from .ssp import plan_ssp
    path = Path(args.scenario)
    _start_up_done()
    if args.fmu_timeout is not None and args.isolation != "process":
        raise InputError(f"{path}: --fmu-timeout acts with --isolation process only")
    plan = plan_ssp(system)  # every problem of the file, before any work
    for note in system.notes:
        print(f"cosim: warning: {note}", file=sys.stderr)
    out_dir = check_out_dir(Path(args.out) if args.out else Path("out") / safe_file_name(path.stem))
    refuse_overwriting_inputs([results_folder(out_dir) / f for f in RUN_FILES], ssp_inputs(path, plan))
    if not args.out:
        _refuse_another_files_run(out_dir, path)
    with exclusive(out_dir):
        started = time.perf_counter()
        try:
            run = run_ssp(plan, args.stop, args.step, args.master or "jacobi", args.isolation or "none",
                          60.0 if args.fmu_timeout is None else args.fmu_timeout)
        except ValueError as exc:
            raise InputError(str(exc)) from None
        summary = {"ssp_file": str(path), "status": "complete" if run.complete else "incomplete", "kind": "ssp",
                   **({} if run.complete else {"error": run.message}), **run.info,
                   "provenance": {"wall_time_s": round(time.perf_counter() - started, 3)}}
        write_results(out_dir, summary, [run], digits=None)  # exact: to be compared with another tool's
    if not run.complete:
        _error(f"{path}: stopped at t = {run.series['time'][-1] if len(run.series['time']) else 0.0:.6g} s: "
               f"{run.message}; the partial time series is in {out_dir}/ (summary.json says incomplete)")
        return EXIT_FAILED
    if not args.quiet:
        ended = f", ended early: {run.info['terminated']}" if "terminated" in run.info else ""
        print(f"{path.name}: {run.info['master']['steps']} fixed steps of {run.info['master']['step']:g} s "
              f"({args.master or 'jacobi'}){ended}; results in {out_dir}/ (summary.json, timeseries.csv)")
    return EXIT_OK


def cmd_export_ssp(args: argparse.Namespace) -> int:
    """`cosim export-ssp SCENARIO --out FILE.ssp`: one variant as an SSP package."""
    from .results.inputs import refuse_overwriting_inputs, scenario_inputs
    from .ssp.export import export_ssp
    scenario, systems = _load(args.scenario)
    names = [s.name for s in systems]
    variant = args.variant or names[0]
    if variant not in names:
        raise InputError(f"{args.scenario}: no variant named {variant!r}; have {names}")
    out = Path(args.out)
    if out.suffix.lower() != ".ssp":
        raise InputError(f"--out {out}: an SSP package is a .ssp file")
    if out.exists() and not out.is_file():
        raise InputError(f"--out {out}: exists and is not a file")
    system = next(s for s in systems if s.name == variant)
    refuse_overwriting_inputs([out], scenario_inputs(scenario, systems))
    if out.parent.is_dir():  # the temporary a killed export left (.NAME.cosim-PID-....tmp) goes, as a run's
        from .results.files import _clean_stale
        _clean_stale(out.parent)
    spec = next(v.spec for v in scenario.variants if v.name == variant)
    export_ssp(scenario.raw, variant, spec, system.plan, scenario.path.parent, out, system.gas_parameters)
    print(f"{scenario.name} [{variant}]: wrote {out} ({len(system.plan.fmus) if system.plan else 0} FMUs)")
    others = _not_fmi2_co_simulation(system.plan.fmus if system.plan else [])
    if others:
        print(f"cosim: note: libcosim runs FMI 2 Co-Simulation FMUs only; {', '.join(others)} "
              f"{'needs' if len(others) == 1 else 'need'} another SSP tool there (cosim reads the package back "
              "either way)", file=sys.stderr)
    return EXIT_OK


def _not_fmi2_co_simulation(fmus) -> list[str]:
    """The planned FMUs that are not FMI 2 Co-Simulation ones, each as "name (FMI v, interfaces)"."""
    from .fmi.description import FMU
    out = []
    for f in fmus:
        with FMU(f.path, f.name) as fmu:
            if fmu.fmi_version.startswith("2") and fmu.supports_co_simulation:
                continue
            kinds = [k for k, has in (("Model Exchange", fmu.supports_model_exchange),
                                      ("Co-Simulation", fmu.supports_co_simulation)) if has]
            out.append(f"{f.name!r} (FMI {fmu.fmi_version}, {' and '.join(kinds)})")
    return out


def _run_package_with_options(args: argparse.Namespace, package: Path, scenario: Path) -> int:
    """`cosim run PACKAGE.ssp --master ORDER --isolation I --fmu-timeout S` on a package cosim export-ssp
    wrote: its scenario with the fixed-step master in that order, that isolation and timeout (set in the
    scenario cosim extracted, a file of its own), or one line naming the options and why the package
    cannot run so."""
    import yaml

    from .scenario.loader import read_yaml
    original, tree = read_yaml(scenario)  # cosim's own reading (unique keys, bounded); a problem names it
    simulation = tree.get("simulation") or {}
    if not isinstance(simulation, dict):
        _load(str(scenario), package)  # the schema names it
        raise InputError(f"{package}: its cosim scenario's simulation is not a mapping")
    settings, options = {}, []
    if args.master is not None:
        settings |= {"master": "fixed-step", "order": args.master}
        options.append(f"--master {args.master}")
    if args.isolation is not None:
        settings["isolation"] = args.isolation
        options.append(f"--isolation {args.isolation}")
    if args.fmu_timeout is not None:
        settings["fmu_timeout"] = args.fmu_timeout  # SI seconds
        options.append(f"--fmu-timeout {args.fmu_timeout:g}")
    tree["simulation"] = {**simulation, **settings}
    scenario.write_text(yaml.safe_dump(tree, sort_keys=False, allow_unicode=True), encoding="utf-8")
    try:
        return cmd_run(args, package)
    except ScenarioError as exc:
        scenario.write_text(original, encoding="utf-8")
        _load(str(scenario), package)  # the package's own problems first, as they are
        first = exc.problems[0].removeprefix(f"{package} (its cosim scenario): ")
        own = ", ".join(f"{k}: {simulation.get(k, v)}" for k, v in
                        (("master", "error-controlled"), ("isolation", "none")))
        raise InputError(f"{package}: {' '.join(options)}: the package's scenario cannot run so ({first}); run it "
                         f"without them (its own {own})") from None


def cmd_run(args: argparse.Namespace, package: Path | None = None) -> int:
    if package is None and Path(args.scenario).suffix.lower() in (".ssp", ".ssd"):
        from contextlib import ExitStack

        from .ssp import embedded_scenario, open_ssp
        with ExitStack() as stack:  # cosim's own export runs as the scenario it keeps
            system = open_ssp(Path(args.scenario), stack)
            scenario = embedded_scenario(system)
            if scenario is None:
                return cmd_ssp_run(args, system)
            if args.stop is not None or args.step is not None:
                raise InputError(f"{args.scenario}: --stop and --step set an SSP system's experiment; this package "
                                 "is a cosim scenario (export-ssp), which runs its own simulation.duration and "
                                 "output_step: export it again with them changed")
            package, args.scenario = Path(args.scenario), str(scenario)
            if args.master is None and args.isolation is None and args.fmu_timeout is None:
                return cmd_run(args, package)
            return _run_package_with_options(args, package, scenario)
    if package is None and (args.stop is not None or args.step is not None):
        raise InputError(f"{args.scenario}: --stop and --step are for an SSP system; a scenario sets "
                         "simulation.duration and its steps")
    if package is None and (args.isolation is not None or args.fmu_timeout is not None):
        raise InputError(f"{args.scenario}: --isolation and --fmu-timeout are for an SSP system; a scenario sets "
                         "simulation.isolation and simulation.fmu_timeout")
    if package is None and args.master is not None:
        raise InputError(f"{args.scenario}: --master is for an SSP system; a scenario sets simulation.master and "
                         "simulation.order")
    from .report.published import verdict_lines
    from .results.files import (RUN_FILES, check_out_dir, exclusive, results_folder, safe_file_name, summary_dict,
                                write_results)
    from .results.inputs import refuse_overwriting_inputs, scenario_inputs
    scenario, systems = _load(args.scenario, package)
    out_dir = check_out_dir(Path(args.out) if args.out else Path("out") / safe_file_name(scenario.name))
    refuse_overwriting_inputs([results_folder(out_dir) / f for f in RUN_FILES], scenario_inputs(scenario, systems))
    if not args.out:
        _refuse_another_files_run(out_dir, scenario.package or scenario.path)
    with exclusive(out_dir):  # held from before the run until its files are in place
        started = time.perf_counter()
        results = _run_all(scenario, systems, not args.quiet)
        summary = summary_dict(scenario, results, time.perf_counter() - started)
        rows = _record_verdicts(summary, scenario, {r.name: r for r in results})
        try:
            write_results(out_dir, summary, results)
        except OSError as exc:
            _error(f"{out_dir}: cannot write results ({exc.strerror or exc})")
            return EXIT_FAILED
    failed = [r for r in results if not r.complete]
    for r in failed:
        _error(f"{scenario.label}: variant {r.name!r} stopped at t = {r.series['time'][-1]:.6g} s: {r.error}; "
               f"the partial time series is in {out_dir}/ (summary.json says incomplete)")
    if failed:
        return EXIT_FAILED
    for r in results:  # never a silently missing metric: said even with -q
        if "cycle_metrics" in r.info:
            print(f"cosim: warning: {scenario.label}: variant {r.name!r}: cycle metrics {r.info['cycle_metrics']}",
                  file=sys.stderr)
        if r.info.get("communication", {}).get("warning"):
            print(f"cosim: warning: {scenario.label}: variant {r.name!r}: {r.info['communication']['warning']}",
                  file=sys.stderr)
    if not args.quiet:
        for r in results:
            m = r.metrics
            if "cycle_metrics" in r.info:
                continue
            if not r.window.complete:
                print(f"{scenario.name} [{r.name}]: no full monotonic crank revolution, so no cycle metrics")
                continue
            print(f"{scenario.name} [{r.name}]: torque peak {m['torque_peak']:.4g} N*m, "
                  f"rms {m['torque_rms']:.4g} N*m, work/cycle {m['work_per_cycle']:.4g} J")
        for line in verdict_lines(scenario.name, rows):
            print(line)
        print(f"results in {out_dir}/ (summary.json, timeseries.csv)")
    return EXIT_OK


def _refuse_another_files_run(out_dir: Path, source: Path) -> None:
    """InputError when the default output folder `out_dir` (out/<scenario name>, out/<SSP file stem>) holds
    the results of another scenario or SSP file (`summary.json`'s scenario_file or ssp_file) than `source`:
    a run replaces them only when asked (--out)."""
    import json
    import os
    try:
        summary = json.loads((out_dir / "summary.json").read_text())
        made_from = summary.get("scenario_file") or summary.get("ssp_file")
    except (OSError, ValueError, AttributeError):
        return  # no run there, or not one cosim could read: write_results leaves what it did not make alone
    if isinstance(made_from, str) and os.path.realpath(made_from) != os.path.realpath(source):
        raise InputError(f"{out_dir}: holds the results of {made_from}, not of {source}; give --out {out_dir} "
                         "to replace them, or another --out")


def _record_verdicts(summary: dict, scenario, runs: dict) -> list:
    """The published-vs-simulated rows of a scenario's run metrics, recorded in its summary with their
    verdicts and deviations (`published_rows`); returns the rows."""
    from .report.published import row_record, scenario_rows
    rows = scenario_rows(scenario, runs)
    if rows:
        summary["published_rows"] = [row_record(r) for r in rows]
    return rows


def _grid(args: argparse.Namespace, setup) -> tuple[dict[str, list], list[str], list[str] | None]:
    """Grid from --param options, or else from the scenario's sweep: section."""
    from .analysis.sweep import MAX_FORCED_POINTS, canonical, parse_values
    section = setup.scenario.spec.sweep
    specs = args.param or [f"{k}={v if isinstance(v, str) else ','.join(map(str, v))}"
                           for k, v in (section.parameters if section else {}).items()]
    if not specs:
        raise InputError(f"{setup.path}: no parameters to sweep: give --param KEY=start:stop:step[unit] "
                         "or a sweep: section")
    grid: dict[str, list] = {}
    for spec in specs:
        key, sep, values = spec.partition("=")
        if not sep or not key.strip():
            raise InputError(f"{setup.path}: --param {spec!r}: expected KEY=start:stop:step[unit], "
                             "e.g. drive.speed=10:120:2rad/s")
        try:
            limit = MAX_FORCED_POINTS if getattr(args, "force", False) else None
            grid[canonical(key.strip())] = parse_values(values, limit)
        except ValueError as exc:
            raise InputError(f"{setup.path}: --param {spec!r}: {exc}") from None
        if not any(re.match(r"\s*[-+]?(\d|\.\d)", v) for v in grid[canonical(key.strip())]):
            raise InputError(f"{setup.path}: --param {spec!r}: expected numbers or quantities (a sweep's rows are "
                             f"plotted against them); give kinds and layouts as variants")
    metrics = args.metric or (section.metrics if section else None) or ["torque_rms", "torque_peak", "power_positive_mean"]
    variants = args.variant or (section.variants if section else None)
    return grid, list(dict.fromkeys(metrics)), list(dict.fromkeys(variants)) if variants else None


def cmd_sweep(args: argparse.Namespace) -> int:
    from .analysis.sweep import MAX_FORCED_POINTS, SweepSetup, canonical, run_points
    from .analysis.sweep_output import not_applicable_notes, write_sweep
    from .results.files import check_out_dir, exclusive, results_folder, safe_file_name
    from .results.inputs import refuse_overwriting_inputs, scenario_inputs
    from .assemble import assemble_scenario
    from .analysis.sweep import check_workers
    from .results.catalogue import known_metrics
    setup = SweepSetup(args.scenario)
    if args.force:
        setup.max_points = MAX_FORCED_POINTS
    systems = assemble_scenario(setup.scenario)  # the scenario itself must be valid
    if args.scheduler and args.workers is not None:  # the cluster's workers run it: --workers cannot act
        raise InputError(f"--workers {args.workers}: acts on local worker processes only; with --scheduler the "
                         "cluster's workers run the points (start more there)")
    workers = 1 if args.scheduler else check_workers(args.workers, args.force)
    if args.scheduler:
        from .analysis.sweep import check_scheduler
        check_scheduler(args.scheduler)
    grid, metrics, variants = _grid(args, setup)
    setup.check_paths(grid)
    names = known_metrics(systems)
    unknown = [m for m in metrics if m not in names]
    if unknown:
        raise InputError(f"{setup.path}: --metric {unknown[0]}: not a metric of this scenario; expected one of "
                         f"{sorted(names)[:12]}...")
    points = setup.points(grid, variants)
    given = [canonical(spec.partition("=")[0].strip()) for spec in args.param or []]
    twice = next((k for k in given if given.count(k) > 1), None)
    if twice:  # the first grid would be dropped without a word (each grid is checked on its own first)
        raise InputError(f"{setup.path}: --param {twice}: given twice; give each key once (a comma-separated "
                         "list or start:stop:step holds all its values)")
    setup.check_any_valid(points)
    out_dir = check_out_dir(Path(args.out) if args.out else Path("out") / f"{safe_file_name(setup.path.stem)}-sweep")
    refuse_overwriting_inputs([results_folder(out_dir) / f for f in ("sweep.csv", "sweep.png", "sweep.parquet")],
                              scenario_inputs(setup.scenario, systems))
    for line in [] if args.quiet else not_applicable_notes(points):
        print(f"{setup.path}: {line}")
    started = time.perf_counter()
    with exclusive(out_dir):
        results = run_points(setup, points, workers=workers, scheduler=args.scheduler, progress=not args.quiet)
        failed = [r for r in results if r.error is not None]
        by_reason: dict[str, list] = {}
        for r in failed:  # one line per reason, naming its points (the first few) and how many
            by_reason.setdefault(r.error, []).append(r.point)
        for reason, lost in by_reason.items():
            named = "; ".join(f"{p.variant} " + ", ".join(f"{k}={v}" for k, v in p.overrides) for p in lost[:5])
            more = f" and {len(lost) - 5} more" if len(lost) > 5 else ""
            _error(f"{setup.path}: {len(lost)} point(s) failed ({named}{more}): {reason}")
        if len(failed) == len(results):
            _error(f"{setup.path}: every point failed; {out_dir}/ is left as it was")
            return EXIT_FAILED
        files = write_sweep(out_dir, results, metrics)
    if not args.quiet:
        print(f"{len(results) - len(failed)} of {len(results)} points in {time.perf_counter() - started:.2f} s; "
              f"wrote {', '.join(str(f) for f in files)}")
    if failed:  # exit 1: the table is not the whole grid (its failed rows say so and why)
        print(f"cosim: note: {setup.path}: {len(failed)} of {len(results)} points failed; their rows in "
              f"{files[0]} have status failed and the reason (exit 1: not every point ran)", file=sys.stderr)
        return EXIT_FAILED
    return EXIT_OK


def cmd_tune(args: argparse.Namespace) -> int:
    from .analysis.sweep import SweepSetup, canonical
    from .analysis.sweep_output import write_tune
    from .analysis.tune import tune
    from .assemble import assemble_scenario
    from .results.metrics import metric_unit
    from .scenario.schema import key_dimension
    from .units import format_quantity
    setup = SweepSetup(args.scenario)
    systems = assemble_scenario(setup.scenario)
    if args.out:  # before any work: a folder that can be written, and not over an input
        from .results.files import check_out_dir, results_folder
        from .results.inputs import refuse_overwriting_inputs, scenario_inputs
        check_out_dir(Path(args.out))
        refuse_overwriting_inputs([results_folder(Path(args.out)) / "tune.json"],
                                  scenario_inputs(setup.scenario, systems))
    section = setup.scenario.spec.tune
    vary = args.vary or (section.vary if section else None)
    bounds = args.bounds or (section.bounds if section else None)
    if not vary or not bounds:
        raise InputError(f"{args.scenario}: give --vary KEY and --bounds LOW HIGH, or a tune: section")
    objective = args.minimise or (section.minimise if section else "torque_rms")
    variants = list(dict.fromkeys(args.variant or (section.variants if section else None) or list(setup.variants)))
    unknown = [v for v in variants if v not in setup.variants]
    if unknown:
        raise InputError(f"{args.scenario}: no variant named {unknown[0]!r}; have {list(setup.variants)}")
    setup.check_applies(canonical(vary), variants, "--vary")
    from contextlib import nullcontext
    from .results.files import exclusive
    with exclusive(Path(args.out)) if args.out else nullcontext():  # one cosim at a time writes a folder
        try:
            results = {v: tune(setup, v, vary, tuple(bounds), objective) for v in variants}
        except CosimError:
            raise
        except ValueError as exc:
            raise InputError(f"{args.scenario}: {exc}") from None
        if args.out:
            write_tune(Path(args.out), setup.scenario.name, results)
    for v, r in results.items():
        if r["optimum"] is None:
            print(f"{v}: no optimum: {r['not_applicable']}")
            continue
        dimension, unit = key_dimension(r["parameter"]), setup.written_unit(r["parameter"], v, bounds)
        shown = lambda x: format_quantity(x, dimension, unit)  # noqa: E731  (in the unit the user wrote)
        side = r.get("on_bound")
        found = (f"at the {side} bound {shown(r['bounds'][0 if side == 'lower' else 1])} (the optimum may lie "
                 "beyond it)" if side else f"optimum {shown(r['optimum'])}")
        objective = format_quantity(r["value"], None) + (f" {metric_unit(r['objective'])}" if metric_unit(r["objective"]) else "")
        est = "n/a" if r["estimate"] is None else shown(r["estimate"])
        print(f"{v}: {r['parameter']} {found}, {r['objective']} {objective}; Eq. 2.3 estimate {est}")
        if not r["converged"]:  # Brent's iterations ran out: no optimum to report as one
            _error(f"{args.scenario}: variant {v!r}: the search for the least {r['objective']} did not converge")
    if any(r["optimum"] is not None and not r["converged"] for r in results.values()):
        return EXIT_FAILED
    return EXIT_OK


def cmd_design(args: argparse.Namespace) -> int:
    """Size the spring of a scenario's design section (Fig. 4.13) and write design.json / design.html."""
    from .analysis.design import NoSpringError, run_design
    from .analysis.sweep import check_workers
    from .report.design import FILES, write_design
    from .report.published import verdict_lines
    from .results.files import check_out_dir, exclusive, results_folder
    from .results.inputs import refuse_overwriting_inputs
    workers = check_workers(args.workers)
    out = check_out_dir(Path(args.out))
    refuse_overwriting_inputs([results_folder(out) / f for f in FILES], _scenario_inputs(args.scenario))
    with exclusive(out):
        try:
            record = run_design(args.scenario, args.variant, workers=workers, progress=not args.quiet)
        except NoSpringError as exc:
            page, _ = write_design(results_folder(out), exc.record)
            _error(f"{exc} (report: {page})")
            return EXIT_FAILED
        page, rows = write_design(results_folder(out), record)
    if not args.quiet:
        s = record["steps"]
        print(f"{record['scenario']} [{record['variant']}]: k = {s['stiffness']['optimum']:.6g} N/m "
              f"(Eq. 2.3: {s['stiffness']['estimate_eq_2_3']:.6g} N/m), preload {s['preload']['preload']:.4g} N, "
              f"{s['forces']['arrangement']} arrangement")
        for side, e in s["spring"]["sides"].items():
            d = e["design"]
            print(f"  spring {side}: {e['count']} x {d['material']} d = {d['d'] * 1e3:.4g} mm, D = {d['D'] * 1e3:.4g} mm, "
                  f"n = {d['n']:g}, L0 = {d['free_length'] * 1e3:.4g} mm, R = {d['rate'] / 1e3:.5g} N/mm, "
                  f"{d['mass'] * 1e3:.4g} g")
        v = s["verify"]["torque_rms"]
        print(f"  torque RMS {v['conventional']:.4g} -> {v['resonance']:.4g} N*m; {record['verdict']['summary']}")
        for line in verdict_lines(record["scenario"], rows):
            print(line)
        print(f"report: {page}")
    return EXIT_OK


def cmd_calibrate(args: argparse.Namespace) -> int:
    """Identify a scenario's calibration parameters from measured points; write calibration.json/html."""
    from .analysis.calibrate import CalibrationFailed, run_calibration
    from .analysis.sweep import check_scheduler, check_workers
    from .report.calibration import FILES, write_calibration
    from .results.files import check_out_dir, exclusive, results_folder
    from .results.inputs import refuse_overwriting_inputs
    workers = check_workers(args.workers)
    if args.scheduler:
        check_scheduler(args.scheduler)
    out = check_out_dir(Path(args.out))
    refuse_overwriting_inputs([results_folder(out) / f for f in FILES], _scenario_inputs(args.scenario))
    with exclusive(out):
        try:
            record = run_calibration(args.scenario, workers=workers, scheduler=args.scheduler, progress=not args.quiet)
        except CalibrationFailed as exc:
            page = write_calibration(results_folder(out), exc.record)
            _error(f"{exc} (report: {page})")
            return EXIT_FAILED
        page = write_calibration(results_folder(out), record)
    if record["status"] != "converged":  # said even with -q: these values carry no standard error
        notes = "; ".join(f"{k}: {p['note']}" for k, p in record["parameters"].items() if "note" in p)
        print(f"cosim: warning: {args.scenario}: {record['status']}: {notes}", file=sys.stderr)
    if not args.quiet:
        chi2 = "" if record["reduced_chi2"] is None else f", reduced chi^2 {record['reduced_chi2']:.4g}"
        print(f"{record['scenario']}: {record['status']} after {record['evaluations']} evaluations "
              f"({record['runs']} runs){chi2}")
        from .analysis.sweep import SweepSetup, canonical
        from .scenario.schema import key_dimension
        from .units import format_quantity
        setup = SweepSetup(args.scenario)
        written = {canonical(k): [*(v.get("bounds") or []), v.get("start")]
                   for k, v in ((setup.raw.get("calibration") or {}).get("parameters") or {}).items() if isinstance(v, dict)}
        exact = record["status"].startswith("exactly")
        for name, p in record["parameters"].items():
            dimension, unit = key_dimension(name), setup.written_unit(name, given=written.get(name, ()))
            if p["standard_error"] is not None:
                shown = format_quantity(p["value"], dimension, unit, p["standard_error"], _plus_minus())
            else:
                shown = format_quantity(p["value"], dimension, unit) + (
                    ", no uncertainty (exactly determined)" if exact else ", not identifiable")
            side = (" (on its lower bound)" if abs(p["value"] - p["bounds"][0]) <= abs(p["value"] - p["bounds"][1])
                    else " (on its upper bound)") if p["on_bound"] else ""
            print(f"  {name} = {shown}{side}")
        print(f"report: {page}")
    return EXIT_OK


def _plus_minus() -> str:
    """"±" where standard output can print it, else "+-"."""
    try:
        "±".encode(getattr(sys.stdout, "encoding", None) or "utf-8")
        return "±"
    except (UnicodeEncodeError, LookupError):
        return "+-"


def cmd_force_spline(args: argparse.Namespace) -> int:
    """Run a scenario and export each variant's steady slider force vs crank angle as a CSV spline."""
    from .results.files import check_out_dir, exclusive, results_folder
    from .results.inputs import refuse_overwriting_inputs, scenario_inputs
    scenario, systems = _load(args.scenario)
    if any(s.multi_slider for s in systems):
        raise InputError(f"{scenario.label}: force-spline exports one slider's force; a multi-slider machine's "
                         "units each take theirs (export a unit's single-mechanism scenario)")
    selected = [s for s in systems if not args.variant or s.name in args.variant]
    if args.variant and len(selected) != len(set(args.variant)):
        raise InputError(f"{scenario.label}: --variant: no such variant; have {[s.name for s in systems]}")
    out_dir = check_out_dir(Path(args.out))
    refuse_overwriting_inputs([results_folder(out_dir) / f"{s.name}.csv" for s in selected],
                              scenario_inputs(scenario, systems))
    from .analysis.splines import written_by_force_spline
    foreign = [p for s in selected if (p := results_folder(out_dir) / f"{s.name}.csv").exists()
               and not written_by_force_spline(p)]
    if foreign:  # no command touches a file it did not make
        raise InputError(f"{foreign[0]}: exists and is not a spline cosim force-spline wrote (variant "
                         f"{foreign[0].stem!r} would replace it); move it or choose another --out")
    with exclusive(out_dir):
        return _force_splines(args, scenario, selected, out_dir)


def _force_splines(args: argparse.Namespace, scenario, selected, out_dir: Path) -> int:
    from .analysis.splines import cycle_force, no_delivery, write_force_spline
    from .engine.run import run_system
    tables = []  # every variant runs before any file is written: all the splines appear, or none
    for system in selected:
        try:
            result = run_system(system, progress=not args.quiet)
        except SimulationError as exc:
            raise SimulationError(f"{scenario.label}: {exc}") from None
        if not result.complete:
            _error(f"{scenario.label}: variant {system.name!r} stopped early: {result.error}")
            return EXIT_FAILED
        warning = no_delivery(result)
        if warning and not args.allow_no_delivery:
            raise InputError(f"{scenario.label}: variant {system.name!r}: {warning}; this operating point is a gas "
                             "spring, not a compressor: give --allow-no-delivery to export it anyway")
        angles, forces = cycle_force(result, args.step)
        w = result.window
        comment = (f"slider force along +x [N] vs crank angle [deg, 0 = TDC], last full revolution "
                   f"t = {w.start_time:.6g}-{w.end_time:.6g} s\nfrom {scenario.label} variant {system.name} "
                   f"(sha256 {scenario.sha256[:12]}), written by cosim force-spline"
                   + (f"\nWARNING: {warning} (exported with --allow-no-delivery)" if warning else ""))
        tables.append((out_dir / f"{system.name}.csv", angles, forces, comment))
    from .results.files import staged_files
    with staged_files(out_dir, tuple(path.name for path, *_ in tables)) as stage:  # they appear together
        for path, angles, forces, comment in tables:
            write_force_spline(stage / path.name, angles, forces, comment)
    for path, angles, forces, comment in tables if not args.quiet else []:
        print(f"{path}: force {forces.min():.1f} to {forces.max():.1f} N")
    return EXIT_OK


def cmd_study(args: argparse.Namespace) -> int:
    """Run one application study and write its report with figures (index.html, and README.md for GitHub)."""
    from .report.studies import study_builder
    from .report.studies.common import scenarios_dir
    from .results.files import check_out_dir, exclusive
    from .results.inputs import folder_inputs, refuse_overwriting_inputs
    out = check_out_dir(Path(args.out))
    refuse_overwriting_inputs([], folder_inputs(scenarios_dir(args.study), f"scenarios of study {args.study}"), [out])
    with exclusive(out):
        print(f"report: {study_builder(args.study)(out, progress=not args.quiet).page}")
    return EXIT_OK


def cmd_report(args: argparse.Namespace) -> int:
    from .report.html import REPORT_FILES, build_report
    from .results.files import check_out_dir, exclusive, results_folder, timeseries_path
    from .results.inputs import refuse_overwriting_inputs
    out = check_out_dir(Path(args.out))
    refuse_overwriting_inputs([results_folder(out) / f for f in REPORT_FILES],
                              [(p, "a run folder") for f in args.results
                               for p in (Path(f) / "summary.json", timeseries_path(Path(f)))])
    with exclusive(out):
        print(f"report: {build_report([Path(f) for f in args.results], out)}")
    return EXIT_OK


def cmd_reproduce(args: argparse.Namespace) -> int:
    """Run every committed scenario and every registered study, then build the report (the README's
    main job). Each scenario runs once: the studies reuse the runs (cosim.api.run_scenario)."""
    from .report.html import REPORT_FILES
    from .report.studies import STUDIES
    from .report.studies.common import scenarios_dir
    from .results.files import check_out_dir, exclusive
    from .results.inputs import folder_inputs, refuse_overwriting_inputs
    out = check_out_dir(Path(args.out))
    files = sorted(Path(args.scenarios).rglob("*.yaml"))
    if not files:
        raise InputError(f"{args.scenarios}: no scenario files")
    inputs = folder_inputs(Path(args.scenarios), "--scenarios")
    inputs += [i for name in STUDIES for i in folder_inputs(scenarios_dir(name), f"scenarios of study {name}")]
    for f in files:
        inputs += _scenario_inputs(f, reproduce=True)
    refuse_overwriting_inputs([out / f for f in REPORT_FILES], inputs,
                              [out / "runs", out / "design", *(out / name for name in STUDIES)])
    with exclusive(out):
        return _reproduce(args, out, files)


def _scenario_inputs(path: str | Path, reproduce: bool = False) -> list:
    """The files the scenario at `path` names and its assembled systems open (results.inputs.scenario_inputs),
    for a command that parses the scenario itself later (design, calibrate): a problem of the file is raised
    (InputError); a variant that does not assemble adds the files its spec names (the command reports what
    is wrong with it). For `cosim reproduce` (`reproduce`), a file that does not parse gives [] (reproduce
    reports it in its turn and runs the others), and only the spec's files count (assembling all 45 twice
    would add 2 s)."""
    from .assemble import assemble_scenario
    from .results.inputs import scenario_inputs
    from .scenario.loader import load_scenario
    try:
        scenario = load_scenario(path)
    except CosimError:
        if not reproduce:
            raise
        return []
    try:
        systems = [] if reproduce else assemble_scenario(scenario)
    except CosimError:
        systems = []
    return scenario_inputs(scenario, systems)


def _reproduce(args: argparse.Namespace, out: Path, files: list[Path]) -> int:
    from .analysis.design import NoSpringError, run_design
    from .api import run_scenario
    from .report.design import write_design
    from .assemble import assemble_scenario
    from .progress import progress_bar
    from .report.html import build_report
    from .report.studies import STUDIES, study_builder
    from .results.files import summary_dict, write_results
    from .scenario.loader import load_scenario
    started = time.perf_counter()
    run_dirs, failed, designs = [], [], []
    bar = progress_bar(files, show=not args.quiet, desc="reproduce", unit="scenario")
    for f in bar:
        bar.set_postfix_str(f.stem)
        try:
            scenario = load_scenario(f)
            runs, wall = run_scenario(scenario, assemble_scenario(scenario))
        except CosimError as exc:
            for line in exc.lines:
                _error(line if line.startswith(str(f)) else f"{f}: {line}")
            failed.append(f)
            continue
        if scenario.spec.design is not None:
            designs.append(f)
        target = out / "runs" / f.parent.name / f.stem
        summary = summary_dict(scenario, runs.values(), wall)
        _record_verdicts(summary, scenario, runs)
        write_results(target, summary, list(runs.values()), compress=True)  # 252 MB of CSV text -> 108 MB
        run_dirs.append(target)
    bar.close()
    studies, study_rows, findings = {}, [], {}
    for name in STUDIES:
        if not args.quiet:
            print(f"study {name} ...", flush=True)
        report = study_builder(name)(out / name, progress=False)
        studies[name] = report.page.relative_to(out)
        study_rows += report.rows
        findings[name] = report.findings
    for f in designs:  # every committed design: `cosim design` of its scenario
        if not args.quiet:
            print(f"design {f.stem} ...", flush=True)
        try:
            page, rows = write_design(out / "design" / f.stem, run_design(f))
        except NoSpringError as exc:
            page, rows = write_design(out / "design" / f.stem, exc.record)
            _error(str(exc))
            failed.append(f)
        except CosimError as exc:
            for line in exc.lines:
                _error(line)
            failed.append(f)
            continue
        studies[f"design {f.stem}"] = page.relative_to(out)
        study_rows += rows
    path = build_report(run_dirs, out, studies, study_rows, findings)
    print(f"{len(run_dirs)} of {len(files)} scenarios and {len(studies)} studies in "
          f"{time.perf_counter() - started:.0f} s; report: {path}")
    return EXIT_FAILED if failed else EXIT_OK


def cmd_build_fmus(args: argparse.Namespace) -> int:
    """Rebuild fmus/ from Modelica/ (or, with --check, fail if fmus/ is stale)."""
    try:
        from .fmu_build import MODELS, ModelicaExportError, build_all, differing_fmus
        from .fmu_build.export import FMUBuildError
    except ImportError as exc:
        raise InputError(f"cosim build-fmus needs the build extra ({exc.name} is missing): "
                         "pip install 'cosim[build]'") from None
    modelica, fmus = Path(args.modelica), Path(args.fmus)
    if not (modelica / "Cosim" / "package.mo").is_file():
        raise InputError(f"{modelica}: no Modelica package Cosim/package.mo here")
    if not args.check:
        from .results.files import check_out_dir
        check_out_dir(fmus, "--fmus")
    models = tuple(dict.fromkeys(args.model)) if args.model else MODELS
    unknown = [m for m in models if m not in MODELS]
    if unknown:
        raise InputError(f"--model {unknown[0]}: not an exported model; expected one of {list(MODELS)}")
    started = time.perf_counter()
    report = None if args.quiet else (lambda r: print(
        f"{r.path}: {r.states} states, {r.inputs} inputs, {r.outputs} outputs, {r.parameters} parameters"))
    try:
        if args.check:
            stale = differing_fmus(modelica, fmus, models)
            if stale:
                _error(f"{fmus}: stale or missing FMUs {stale}; run `cosim build-fmus` and commit fmus/")
                return EXIT_FAILED
            print(f"fmus/ is up to date with {modelica}/ ({len(models)} FMUs, {time.perf_counter() - started:.1f} s)")
            return EXIT_OK
        from .results.files import exclusive
        with exclusive(fmus):  # a second build-fmus into the folder is refused, as a second run is
            build_all(modelica, fmus, models, progress=report)
    except (ModelicaExportError, FMUBuildError) as exc:
        raise type(exc)(str(exc).splitlines()[0]) from None
    if not args.quiet:
        print(f"built {len(models)} FMUs in {time.perf_counter() - started:.1f} s")
    return EXIT_OK


def _seconds(text: str) -> float:
    """A finite time [s] (argparse type of --stop and --step)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a time in seconds, got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"expected a finite time in seconds, got {text!r}")
    return value


def _angle_step(text: str) -> float:
    try:
        step = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an angle step in degrees, got {text!r}") from None
    if not 0.001 <= step <= 90.0:
        raise argparse.ArgumentTypeError(f"expected an angle step between 0.001 and 90 deg, got {text!r}")
    return step


class _StoreOnce(argparse._StoreAction):
    """An option of one value given twice (`--out a --out b`) is an error: argparse kept the last silently."""

    def __call__(self, parser, namespace, values, option_string=None):
        given = namespace.__dict__.setdefault("_given", {})
        if self.dest in given and option_string:
            parser.error(f"argument {option_string}: given twice ({given[self.dest]!r}, then {values!r}); give it once")
        given[self.dest] = values
        super().__call__(parser, namespace, values, option_string)


class _Parser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.register("action", None, _StoreOnce)
        self.register("action", "store", _StoreOnce)

    def error(self, message: str) -> None:  # one line and exit code 2, as for bad scenarios
        _error(message)
        sys.exit(EXIT_BAD_INPUT)


def build_parser() -> argparse.ArgumentParser:
    from .report.studies import STUDIES
    parser = _Parser(prog="cosim", description="Resonance-balanced slider-crank and Scotch-yoke co-simulation")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    run = sub.add_parser("run", help="run every variant of a scenario file, or an SSP system")
    run.add_argument("scenario", help="scenario YAML file, or an SSP system (.ssp archive or .ssd)")
    run.add_argument("--out", help="output directory (default: out/<scenario name>, unless it holds another "
                                   "file's run)")
    run.add_argument("-q", "--quiet", action="store_true", help="no progress bar or result lines")
    run.add_argument("--stop", type=_seconds, help="SSP: stop time [s] (default: the SSD's DefaultExperiment)")
    run.add_argument("--step", type=_seconds, help="SSP: communication step [s] (default: the SSD's fixed-step annotation)")
    run.add_argument("--master", choices=("jacobi", "gauss-seidel"),
                     help="SSP: the fixed-step master's order (default jacobi, libcosim's); a package cosim "
                          "export-ssp wrote runs its scenario with the fixed-step master in this order")
    run.add_argument("--isolation", choices=("none", "process"),
                     help="SSP: process runs the FMUs in a watched child process, so that a crash or a hang ends "
                          "the run incomplete with the samples before it, not cosim (default none)")
    run.add_argument("--fmu-timeout", type=_seconds, metavar="SECONDS",
                     help="SSP, with --isolation process: an FMU call that does not return within this is a hang "
                          "(default 60)")
    run.set_defaults(func=cmd_run, loads_scenario=True)

    sweep = sub.add_parser("sweep", help="steady-state runs over a parameter grid, in parallel")
    sweep.add_argument("scenario")
    sweep.add_argument("--param", action="append", metavar="KEY=GRID",
                       help="e.g. drive.speed=10:120:2rad/s or spring.stiffness=625,1250,2500N/m (repeatable)")
    sweep.add_argument("--metric", action="append", help="metric to plot (repeatable; default torque_rms, ...)")
    sweep.add_argument("--variant", action="append", help="only these variants (repeatable)")
    sweep.add_argument("--out", help="output directory (default: out/<scenario>-sweep)")
    sweep.add_argument("--workers", type=int, help="local worker processes (default: available cores)")
    sweep.add_argument("--force", action="store_true",
                       help="allow more workers than cores and grids over 100,000 points (up to 2,000,000)")
    sweep.add_argument("--scheduler", help="run on an existing Dask cluster, e.g. tcp://127.0.0.1:8786")
    sweep.add_argument("-q", "--quiet", action="store_true")
    sweep.set_defaults(func=cmd_sweep)

    tune = sub.add_parser("tune", help="find the parameter value that minimises a metric (Tables 2.3-2.5)")
    tune.add_argument("scenario")
    tune.add_argument("--vary", help="drive.speed, slider.mass or spring.stiffness (or any numeric key)")
    tune.add_argument("--bounds", nargs=2, metavar=("LOW", "HIGH"), help="e.g. 1rad/s 80rad/s")
    tune.add_argument("--minimise", "--minimize", dest="minimise", help="metric to minimise (default torque_rms)")
    tune.add_argument("--variant", action="append", help="only these variants (repeatable)")
    tune.add_argument("--out", help="write DIR/tune.json")
    tune.set_defaults(func=cmd_tune)

    design = sub.add_parser("design", help="size a spring that can be ordered, with its checks (Fig. 4.13, EN 13906-1)")
    design.add_argument("scenario", help="scenario YAML file with a design: section")
    design.add_argument("--variant", help="the variant to design (default: design.variant, else the first with a spring)")
    design.add_argument("--out", required=True, help="folder for design.json, design.html and the plots")
    design.add_argument("--workers", type=int, help="local worker processes for the maps (default: available cores)")
    design.add_argument("-q", "--quiet", action="store_true")
    design.set_defaults(func=cmd_design)

    calibrate = sub.add_parser("calibrate", help="identify unknown scenario keys from measurements, then predict (chapter 4)")
    calibrate.add_argument("scenario", help="scenario YAML file with a calibration: section")
    calibrate.add_argument("--out", required=True, help="folder for calibration.json, calibration.html and the plot")
    calibrate.add_argument("--workers", type=int, help="local worker processes (default: available cores)")
    calibrate.add_argument("--scheduler", help="run on an existing Dask cluster, e.g. tcp://127.0.0.1:8786")
    calibrate.add_argument("-q", "--quiet", action="store_true")
    calibrate.set_defaults(func=cmd_calibrate)

    spline = sub.add_parser("force-spline", help="export the steady slider force vs crank angle to CSV splines")
    spline.add_argument("scenario")
    spline.add_argument("--out", required=True, help="folder for <variant>.csv")
    spline.add_argument("--variant", action="append", help="only these variants (repeatable)")
    spline.add_argument("--step", type=_angle_step, default=1.0, help="angle step of the table [deg] (default 1)")
    spline.add_argument("--allow-no-delivery", action="store_true",
                        help="export an operating point where the compressor stage delivers (almost) no air")
    spline.add_argument("-q", "--quiet", action="store_true")
    spline.set_defaults(func=cmd_force_spline, loads_scenario=True)

    study = sub.add_parser("study", help="run an application study and write its report (Markdown + PNG)")
    study.add_argument("study", choices=list(STUDIES))
    study.add_argument("--out", required=True, help="report folder (the committed one is reports/<study>)")
    study.add_argument("-q", "--quiet", action="store_true")
    study.set_defaults(func=cmd_study)

    report = sub.add_parser("report", help="HTML and Markdown report of run folders")
    report.add_argument("results", nargs="+", help="folders written by cosim run")
    report.add_argument("--out", required=True, help="report folder (index.html, report.md, verdicts.json)")
    report.set_defaults(func=cmd_report)

    export = sub.add_parser("export-ssp", help="write one variant as an SSP package (FMUs, parameters, connections)")
    export.add_argument("scenario", help="scenario YAML file")
    export.add_argument("--variant", help="the variant (default: the only or first one)")
    export.add_argument("--out", required=True, help="the .ssp file to write")
    export.set_defaults(func=cmd_export_ssp, loads_scenario=True)

    reproduce = sub.add_parser("reproduce", help="run every committed scenario and study, and build the report")
    reproduce.add_argument("--out", default="reports", help="report folder (default reports)")
    reproduce.add_argument("--scenarios", default="scenarios", help="scenario folder (default scenarios)")
    reproduce.add_argument("-q", "--quiet", action="store_true")
    reproduce.set_defaults(func=cmd_reproduce)

    build = sub.add_parser("build-fmus", help="rebuild the FMUs in fmus/ from the Modelica sources")
    build.add_argument("--modelica", default="Modelica", help="folder holding the Cosim package (default Modelica)")
    build.add_argument("--fmus", default="fmus", help="output folder (default fmus)")
    build.add_argument("--model", action="append", help="only this model (repeatable)")
    build.add_argument("--check", action="store_true", help="rebuild into a temporary folder and fail if fmus/ differs")
    build.add_argument("-q", "--quiet", action="store_true")
    build.set_defaults(func=cmd_build_fmus)
    return parser


def main(argv: list[str] | None = None) -> int:
    import os
    args = build_parser().parse_args(argv)
    args.__dict__.pop("_given", None)
    empty = next((k for k, v in vars(args).items() if any(isinstance(x, str) and not x.strip()
                                                           for x in (v if isinstance(v, list) else [v]))), None)
    if empty:  # `--out ""` (an unset shell variable) would be the current folder or the default silently
        _error(f"{'--' + empty.replace('_', '-') if empty not in ('scenario', 'results', 'study') else empty}: "
               "empty; expected a path or a value")
        return EXIT_BAD_INPUT
    if not getattr(args, "loads_scenario", False):
        _start_up_done()  # the others' start-up ends here; these end it once their scenario is parsed
    try:
        return args.func(args)
    except CosimError as exc:  # bad input (exit 2) or a failed run (exit 1): one line per problem
        for line in exc.lines:
            _error(line)
        return exc.exit_code
    except Terminated as exc:
        _error(f"terminated ({exc.name}); the results already in place are left as they were")
        return exc.exit_code
    except KeyboardInterrupt:
        _error("interrupted")
        return 130
    except OSError as exc:  # the machine refused (a full disk, a folder gone): one line naming the file
        if os.environ.get("COSIM_DEBUG"):
            raise
        if exc.filename is None:  # standard output (`cosim run ... | head -1`, > /dev/full), after or before the
            # files were written: 'the results in place are left as they were' would be false after a whole run
            _quiet_stdout()
            where = "standard output: " if exc.errno == errno.EPIPE else ""
            _error(f"{where}{exc.strerror or exc}; no half-written result is left")
            return EXIT_FAILED
        _error(f"{exc.filename}: {exc.strerror or exc}; the results already in place are left as they were")
        return EXIT_FAILED
    except Exception as exc:  # a bug in cosim, not bad input: one line, traceback on request
        if os.environ.get("COSIM_DEBUG"):
            raise
        _error(f"internal error: {type(exc).__name__}: {exc} (set COSIM_DEBUG=1 for the traceback)")
        return EXIT_FAILED


def _quiet_stdout() -> None:
    """Point a standard output that failed (a closed pipe, a full device) at /dev/null, so that the
    interpreter's last flush does not fail again with a traceback."""
    import os
    try:
        sys.stdout.flush()
    except (OSError, ValueError):
        try:
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, sys.stdout.fileno())
            os.close(devnull)
        except (OSError, ValueError, AttributeError):
            pass


class Terminated(KeyboardInterrupt):
    """SIGTERM (or SIGHUP), raised in the main thread of the cosim process (`entry`) so that it unwinds as
    Ctrl-C does: every temporary file is removed, every worker and child process stopped, nothing
    half-written left. Exit status 128 + the signal's number (143 for SIGTERM), as a shell reports it."""

    def __init__(self, signum: int):
        import signal
        super().__init__(signum)
        self.name = signal.Signals(signum).name
        self.exit_code = 128 + signum


def _terminate(signum, frame) -> None:
    """The SIGTERM / SIGHUP handler of `entry`'s process. A forked worker (a sweep's pool, engine.isolation's
    child) inherits it and dies of the signal as before (its parent cleans up); the cosim process raises
    Terminated once; the same signal again during the unwinding kills it at once."""
    import os
    import signal
    signal.signal(signum, signal.SIG_DFL)
    if os.getpid() != _MAIN_PID:
        os.kill(os.getpid(), signum)
        return
    raise Terminated(signum)


#: seconds the main thread has to unwind after SIGTERM, SIGHUP or SIGINT before the process ends without it
UNWIND_GRACE_S = 5.0


def _watch_unwinding(signals: list[int]) -> None:
    """A signal's Python handler runs only between the main thread's bytecodes, so an FMU call that never
    returns (a hung doStep without simulation.isolation: process) kept SIGTERM and Ctrl-C from ever acting:
    cosim ran until SIGKILL. The interpreter's C handler writes each signal's number to a wakeup pipe at
    once; a daemon thread reads it and, when the process is still there UNWIND_GRACE_S after one of
    `signals`, prints one line and ends it with 128 + the signal (nothing has been written: results appear
    only when a command completes, and the temporaries of a dead process are removed by the next write)."""
    import os
    import signal
    import threading
    import time
    if not signals:
        return
    read, write = os.pipe()
    os.set_blocking(write, False)
    try:
        signal.set_wakeup_fd(write, warn_on_full_buffer=False)
    except ValueError:  # not the main thread (an embedding program): nothing to watch
        os.close(read), os.close(write)
        return

    def forked() -> None:  # a forked worker's signals (a pool stopping its workers) are not this process's
        try:
            signal.set_wakeup_fd(-1)
        except ValueError:
            pass
        os.close(read), os.close(write)
    os.register_at_fork(after_in_child=forked)

    def watch() -> None:
        while True:
            try:
                data = os.read(read, 64)
            except OSError:
                return
            hit = [n for n in data if n in signals]
            if hit:
                time.sleep(UNWIND_GRACE_S)
                name = signal.Signals(hit[0]).name
                try:
                    sys.stderr.write(f"cosim: error: terminated ({name}): the command did not stop within "
                                     f"{UNWIND_GRACE_S:g} s of the signal (a call into an FMU that never returns "
                                     "cannot be interrupted), so cosim ended without unwinding and wrote no results; "
                                     "simulation.isolation: process (--isolation process) stops a hung FMU itself\n")
                    sys.stderr.flush()
                except (OSError, ValueError):
                    pass
                os._exit(128 + hit[0])
    threading.Thread(target=watch, name="cosim-unwind-watch", daemon=True).start()


def entry() -> None:
    """The `cosim` console script and `python -m cosim.cli`: `main` in a process that exits after it.

    Start-up (imports, parsing) allocates long-lived objects only, so the cyclic garbage collector
    is paused until it ends (`_start_up_done`: 20-35 ms of collector passes over them here), and
    everything still alive is frozen before exit, so the interpreter's final pass does not walk
    every object (50-200 ms here); files are closed and flushed by then."""
    global _ONE_SHOT, _MAIN_PID
    import os
    import signal
    _ONE_SHOT = True
    _MAIN_PID = os.getpid()
    handled = [s for s in (signal.SIGTERM, signal.SIGHUP) if signal.getsignal(s) == signal.SIG_DFL]
    for signum in handled:  # one the parent ignores (nohup) stays ignored
        signal.signal(signum, _terminate)
    _watch_unwinding(handled + ([signal.SIGINT] if signal.getsignal(signal.SIGINT) is signal.default_int_handler
                                else []))
    gc.disable()
    code = None

    def over(signum, frame) -> None:  # the command is over: a signal ends the exit at once, with its code
        for stream in (sys.stdout, sys.stderr):
            try:
                stream.flush()
            except (OSError, ValueError):
                pass
        os._exit(128 + signum if code is None else code)
    try:
        try:
            code = main()  # has ended the start-up (`main` or `_load` calls `_start_up_done`)
        finally:  # from here a signal has nothing to stop, and no traceback to print
            interrupt = [signal.SIGINT] if signal.getsignal(signal.SIGINT) is signal.default_int_handler else []
            for signum in interrupt + handled:
                signal.signal(signum, over)
    except KeyboardInterrupt as exc:  # before the command started, or as it returned (its code stands)
        if code is None:
            _error(f"terminated ({exc.name})" if isinstance(exc, Terminated) else "interrupted")
            code = getattr(exc, "exit_code", 130)
    gc.freeze()
    sys.exit(code)


if __name__ == "__main__":
    entry()
