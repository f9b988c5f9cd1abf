"""Start-up: a mechanism-only run loads neither pint (its units come from the disk cache), scipy.integrate
nor the FMU stack, and a gas run does not import CoolProp once its constants are cached."""

import json
import subprocess
import sys

import pytest

from conftest import ROOT

PROBE = """
import sys, cosim
from cosim.cli import main
code = main(sys.argv[1:])
print(sorted(m for m in ("pint", "scipy.integrate", "fmpy", "CoolProp", "dask", "matplotlib", "tqdm") if m in sys.modules))
"""


def probe(tmp_path, *args) -> list[str]:
    env = {"COSIM_CACHE_DIR": str(tmp_path / "cache"), "PATH": "/usr/bin:/bin", "HOME": str(tmp_path)}
    done = subprocess.run([sys.executable, "-c", PROBE, *args], capture_output=True, text=True, cwd=ROOT, env=env)
    assert done.returncode == 0, done.stderr
    return eval(done.stdout.strip().splitlines()[-1])


def test_a_mechanism_run_loads_no_pint_scipy_integrate_or_fmpy_once_its_units_are_cached(tmp_path):
    args = ("run", "scenarios/chapter3/table-3.1-slider-crank.yaml", "--out", str(tmp_path / "out"), "-q")
    first = probe(tmp_path, *args)
    assert "pint" in first  # the first run converts its units with pint and caches them
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())["variants"]
    assert probe(tmp_path, *args) == []
    assert json.loads((tmp_path / "out" / "summary.json").read_text())["variants"] == summary
    assert probe(tmp_path, *args[:-1]) == []  # without -q: no terminal, so no progress bar and no tqdm


def test_progress_bars_only_on_a_terminal(monkeypatch, capsys):
    from cosim.progress import progress_bar
    monkeypatch.setattr("sys.stderr.isatty", lambda: False)
    bar = progress_bar([1, 2, 3], show=True, desc="x")
    assert list(bar) == [1, 2, 3] and type(bar).__name__ == "_Silent"
    bar.update(2.5)
    bar.set_postfix_str("y")
    bar.close()
    assert bar.n == 2.5 and capsys.readouterr().err == ""
    monkeypatch.setattr("sys.stderr.isatty", lambda: True)
    shown = progress_bar([1, 2], show=True, desc="x", leave=False)
    assert type(shown).__name__ == "tqdm" and list(shown) == [1, 2]
    shown.close()
    assert type(progress_bar([1], show=False)).__name__ == "_Silent"


def test_cached_unit_conversions_are_pints_to_the_last_bit(tmp_path, monkeypatch):
    import numpy as np
    from cosim import units
    monkeypatch.setenv("COSIM_CACHE_DIR", str(tmp_path))
    units._conversions.cache_clear()
    rng = np.random.default_rng(1)
    cases = [("mm", "length"), ("kg*mm^2", "inertia"), ("rpm", "angular_velocity"), ("bar", "pressure"),
             ("g", "mass"), ("N*s/m", "damping"), ("cm^3", "volume"), ("kN", "force"), ("deg", "angle")]
    for unit, dimension in cases:
        for x in rng.uniform(-1e3, 1e3, 50).tolist():
            text = f"{x!r} {unit}"
            through_pint = units._pint_si(units.parse_quantity(text, ""), text, dimension, "", "")
            assert units.to_si(text, dimension) == through_pint  # the first fills the cache
            assert units.to_si(text, dimension) == through_pint  # later ones read it
    stored = json.loads(next(tmp_path.glob("units-*.json")).read_text())
    assert {k.split("|")[1] for k in stored} >= {u for u, _ in cases}
    units._conversions.cache_clear()


def test_a_broken_cache_is_an_empty_cache(tmp_path, monkeypatch):
    from cosim import units
    monkeypatch.setenv("COSIM_CACHE_DIR", str(tmp_path))
    units._conversions.cache_clear()
    path = tmp_path / units._conversions().path.name
    path.write_text('{"length|mm": [1000.0, 0.0], "length|cm": "x"')  # wrong and truncated
    units._conversions.cache_clear()
    assert units.to_si("50 mm", "length") == pytest.approx(0.05, rel=1e-15)
    path.write_text('{"length|mm": "nonsense"}')
    units._conversions.cache_clear()
    assert units.to_si("50 mm", "length") == pytest.approx(0.05, rel=1e-15)
    units._conversions.cache_clear()


def test_coolprop_is_imported_once_per_gas_state(tmp_path):
    code = ("import sys; from cosim.gas import cp_coefficients, air_properties; "
            "print(cp_coefficients(293.15, 101300.0), air_properties().gamma, 'CoolProp' in sys.modules)")
    env = {"COSIM_CACHE_DIR": str(tmp_path), "PATH": "/usr/bin:/bin", "HOME": str(tmp_path)}
    first, second = (subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env).stdout
                     for _ in range(2))
    assert first.strip().endswith("True") and second.strip().endswith("False")
    assert first.rsplit(" ", 1)[0] == second.rsplit(" ", 1)[0]  # the same numbers, to the last digit


GC_PROBE = """
import gc, sys
import cosim.cli as cli
import cosim.engine.run as engine_run
seen = []
original = engine_run.run_system
def run_system(*args, **kwargs):
    seen.append((gc.isenabled(), gc.get_freeze_count() > 0))
    return original(*args, **kwargs)
engine_run.run_system = run_system
import atexit
atexit.register(lambda: print("while running:", sorted(set(seen))))
cli.entry()
"""


def test_a_one_shot_process_collects_garbage_again_once_started(tmp_path):
    """`cosim` pauses the garbage collector only while it imports and parses: every run starts with
    the collector enabled and the start-up objects frozen out of its passes."""
    args = ["run", "scenarios/chapter3/table-3.1-slider-crank.yaml", "--out", str(tmp_path / "o"), "-q"]
    done = subprocess.run([sys.executable, "-c", GC_PROBE, *args], capture_output=True, text=True, cwd=ROOT)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip().splitlines()[-1] == "while running: [(True, True)]"
    bad = subprocess.run([sys.executable, "-c", GC_PROBE, "run", str(tmp_path / "missing.yaml")],
                         capture_output=True, text=True, cwd=ROOT)
    assert bad.returncode == 2 and bad.stderr.count("\n") == 1 and "missing.yaml" in bad.stderr


def test_the_cache_folder_is_bounded(tmp_path, monkeypatch):
    """One use keeps at most MAX_FILES_PER_USE files (a new install's file removes the least recently
    written; another use's files are untouched), and the SSP extractions at most MAX_EXTRACTIONS, the
    least recently used removed."""
    import os
    import zipfile

    from cosim import cache
    from cosim.ssp import plan
    monkeypatch.setenv("COSIM_CACHE_DIR", str(tmp_path))
    for i in range(6):
        (tmp_path / f"units-pint-old{i}.json").write_text("{}")
        os.utime(tmp_path / f"units-pint-old{i}.json", (1000 + i, 1000 + i))
    (tmp_path / "gas-CoolProp-other.json").write_text("{}")
    cache.DiskCache("units", "pint-new").put("1 mm", [0.001, 0.0])
    kept = sorted(p.name for p in tmp_path.glob("units-*.json"))
    assert kept == ["units-pint-new.json", "units-pint-old3.json", "units-pint-old4.json", "units-pint-old5.json"]
    assert (tmp_path / "gas-CoolProp-other.json").is_file()
    monkeypatch.setattr(plan, "MAX_EXTRACTIONS", 2)
    ssd = ('<?xml version="1.0" encoding="UTF-8"?><ssd:SystemStructureDescription name="s{}" version="1.0" '
           'xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"><ssd:System name="s"/>'
           '</ssd:SystemStructureDescription>')
    archives = []
    for i in range(3):
        archives.append(tmp_path / f"s{i}.ssp")
        with zipfile.ZipFile(archives[-1], "w") as zf:
            zf.writestr("SystemStructure.ssd", ssd.format(i))
    first = plan.extracted_ssp(archives[0]).folder
    second = plan.extracted_ssp(archives[1]).folder
    os.utime(second, (2000, 2000))  # the second is now the least recently used ...
    plan.extracted_ssp(archives[0])  # ... the first used again
    third = plan.extracted_ssp(archives[2]).folder
    assert first.is_dir() and third.is_dir() and not second.exists()
