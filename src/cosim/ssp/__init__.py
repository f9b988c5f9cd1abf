"""SSP (System Structure and Parameterization, 1.0 and 2.0): read a system of FMUs, its connections and
parameter sets (`description`, `plan`), safely out of its archive (`archive`), and write one
(`export`). The fixed-step master that runs it is `cosim.engine.fixed_step`."""

from .archive import SspError
from .description import SspSystem, read_ssd
from .plan import SspPlan, embedded_scenario, open_ssp, plan_ssp

__all__ = ["SspError", "SspSystem", "SspPlan", "read_ssd", "open_ssp", "plan_ssp", "embedded_scenario"]
