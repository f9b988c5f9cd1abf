"""cosim: co-simulation of resonance-balanced slider-crank and Scotch-yoke mechanisms.

Python API (see README, "Scripting from Python"): `cosim.load(path)` parses and assembles a
scenario, `.run(variant, **overrides)` returns a `Run` with `.metrics`, `.series`, `.units` and
`.to_dataframe()`; `cosim.sweep(path, grid)` runs a parameter grid; `cosim.run_ssp(path)` runs an SSP system with the
fixed-step master. Imported on first use, so
`import cosim` stays light.
"""

from .version import __version__

__all__ = ["load", "sweep", "run_ssp", "__version__"]


def __getattr__(name: str):
    if name in ("load", "sweep", "run_ssp"):
        from . import api
        return getattr(api, name)
    raise AttributeError(f"module 'cosim' has no attribute {name!r}")
