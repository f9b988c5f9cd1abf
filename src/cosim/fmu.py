"""Thin fmpy bindings for the co-simulation master: Model Exchange and Co-Simulation, FMI 2 and 3.

One class per concern (as FMPy does): `FMU` reads the model description, extracts the archive
into a temporary folder and frees everything on close (use it as a context manager). Its
`model_exchange()` / `co_simulation()` return instances with the few calls the master needs, on
preallocated ctypes buffers, so the hot loop does no allocation. FMI 2 and FMI 3 differences
live in small strategy classes. Every failed FMI call raises `FMUError` naming the FMU and the
function (fmpy's FMICallException is translated at this one choke point).
"""

from __future__ import annotations

import ctypes
import shutil
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from fmpy import read_model_description
from fmpy.fmi1 import FMICallException


class FMUError(RuntimeError):
    """An FMU could not be loaded, instantiated, initialised or evaluated."""

    def __init__(self, fmu: str, what: str):
        super().__init__(f"FMU {fmu!r}: {what}")
        self.fmu = fmu


@dataclass(frozen=True)
class VariableInfo:
    name: str
    value_reference: int
    causality: str
    variability: str
    unit: str
    description: str
    start: float | None


class FMU:
    """An FMU archive: its model description and extracted binaries. Close it to clean up."""

    def __init__(self, path: str | Path, name: str | None = None):
        self.path = Path(path)
        self.name = name or self.path.stem
        if not self.path.is_file():
            raise FMUError(self.name, f"file not found: {self.path}")
        try:
            self.description = read_model_description(str(self.path))
        except Exception as exc:
            raise FMUError(self.name, f"cannot read {self.path}: {str(exc).splitlines()[0]}") from None
        md = self.description
        self.fmi_version = md.fmiVersion.split(".")[0]
        self.variables: dict[str, VariableInfo] = {}
        for v in md.modelVariables:
            start = None
            try:
                start = float(v.start) if v.start is not None else None
            except (TypeError, ValueError):
                pass
            self.variables[v.name] = VariableInfo(v.name, v.valueReference, v.causality or "local",
                                                  v.variability or "continuous", v.unit or "",
                                                  v.description or "", start)
        self.state_count = len(md.derivatives)
        self.state_names = [d.variable.derivative.name if d.variable.derivative is not None else d.variable.name
                            for d in md.derivatives]
        self._dir: Path | None = None

    # ----------------------------------------------------------------- variables
    def names(self, causality: str) -> list[str]:
        return [n for n, v in self.variables.items() if v.causality == causality]

    def variable(self, name: str) -> VariableInfo:
        try:
            return self.variables[name]
        except KeyError:
            raise FMUError(self.name, f"has no variable {name!r}") from None

    @property
    def supports_model_exchange(self) -> bool:
        return self.description.modelExchange is not None

    @property
    def supports_co_simulation(self) -> bool:
        return self.description.coSimulation is not None

    # ----------------------------------------------------------------- life cycle
    def _unzipped(self) -> Path:
        if self._dir is None:
            self._dir = Path(tempfile.mkdtemp(prefix=f"cosim-{self.name}-"))
            try:
                shutil.unpack_archive(str(self.path), str(self._dir), "zip")
            except Exception as exc:
                raise FMUError(self.name, f"cannot extract {self.path}: {exc}") from None
        return self._dir

    def close(self) -> None:
        if self._dir is not None:
            shutil.rmtree(self._dir, ignore_errors=True)
            self._dir = None

    def __enter__(self) -> "FMU":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def model_exchange(self, instance_name: str | None = None) -> "ModelExchangeInstance":
        if not self.supports_model_exchange:
            raise FMUError(self.name, "does not support Model Exchange")
        return ModelExchangeInstance(self, instance_name or self.name)

    def co_simulation(self, instance_name: str | None = None) -> "CoSimulationInstance":
        if not self.supports_co_simulation:
            raise FMUError(self.name, "does not support Co-Simulation")
        return CoSimulationInstance(self, instance_name or self.name)


class _Instance:
    """Common part of ME and CS instances: real-valued get/set on preallocated buffers."""

    kind = ""

    def __init__(self, fmu: FMU, instance_name: str):
        self.fmu = fmu
        self.name = fmu.name
        md = fmu.description
        interface = md.modelExchange if self.kind == "me" else md.coSimulation
        cls = self._class()
        try:
            self.raw = cls(guid=md.guid, unzipDirectory=str(fmu._unzipped()),
                           modelIdentifier=interface.modelIdentifier, instanceName=instance_name)
            self.raw.instantiate()
        except FMUError:
            raise
        except Exception as exc:
            raise FMUError(self.name, f"cannot instantiate: {exc}") from None
        self._component = self.raw.component
        self.fmi3 = fmu.fmi_version == "3"
        self._get = self.raw.fmi3GetFloat64 if self.fmi3 else self.raw.fmi2GetReal
        self._set = self.raw.fmi3SetFloat64 if self.fmi3 else self.raw.fmi2SetReal
        self.terminated = False

    def _class(self):
        raise NotImplementedError

    def _call(self, function: str, *args):
        try:
            return getattr(self.raw, function)(*args)
        except FMICallException as exc:
            raise FMUError(self.name, f"{exc}") from None
        except OSError as exc:
            raise FMUError(self.name, f"{function} crashed: {exc}") from None

    def reals(self, names: list[str]) -> "RealAccessor":
        """A reusable accessor for a fixed list of variables (fast repeated get/set)."""
        return RealAccessor(self, [self.fmu.variable(n).value_reference for n in names])

    def set_reals(self, values: dict[str, float]) -> None:
        if values:
            self.reals(list(values)).set(list(values.values()))

    def get_reals(self, names: list[str]) -> np.ndarray:
        return self.reals(names).get()

    def initialize(self, start_time: float, parameters: dict[str, float], tolerance: float | None = None,
                   stop_time: float | None = None) -> None:
        """Set parameters and start values, and run the initialisation mode."""
        try:
            if self.fmi3:
                self.raw.enterInitializationMode(tolerance=tolerance, startTime=start_time, stopTime=stop_time)
                self.set_reals(parameters)
                self.raw.exitInitializationMode()
            else:
                self.set_reals(parameters)
                self.raw.setupExperiment(tolerance=tolerance, startTime=start_time, stopTime=stop_time)
                self.raw.enterInitializationMode()
                self.raw.exitInitializationMode()
        except FMICallException as exc:
            raise FMUError(self.name, f"initialisation failed: {exc}") from None

    def close(self) -> None:
        try:
            if not self.terminated:
                self.raw.terminate()
                self.terminated = True
        except Exception:
            pass
        try:
            self.raw.freeInstance()
        except Exception:
            pass

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


class RealAccessor:
    """get/set of a fixed list of Float64 variables through preallocated ctypes arrays."""

    def __init__(self, instance: _Instance, refs: list[int]):
        self.instance = instance
        self.n = len(refs)
        self._refs = (ctypes.c_uint32 * self.n)(*refs)
        self._buf = (ctypes.c_double * self.n)()

    def get(self) -> np.ndarray:
        if self.n:
            inst = self.instance
            try:
                if inst.fmi3:
                    inst._get(inst._component, self._refs, self.n, self._buf, self.n)
                else:
                    inst._get(inst._component, self._refs, self.n, self._buf)
            except FMICallException as exc:
                raise FMUError(inst.name, f"{exc}") from None
        return np.frombuffer(self._buf, dtype=float, count=self.n).copy()

    def set(self, values) -> None:
        if not self.n:
            return
        self._buf[:] = [float(v) for v in values]
        inst = self.instance
        try:
            if inst.fmi3:
                inst._set(inst._component, self._refs, self.n, self._buf, self.n)
            else:
                inst._set(inst._component, self._refs, self.n, self._buf)
        except FMICallException as exc:
            raise FMUError(inst.name, f"{exc}") from None


class ModelExchangeInstance(_Instance):
    """States and derivatives of an ME FMU, evaluated inside the master's ODE right-hand side."""

    kind = "me"

    def _class(self):
        from fmpy.fmi2 import FMU2Model
        from fmpy.fmi3 import FMU3Model
        return FMU3Model if self.fmu.fmi_version == "3" else FMU2Model

    def initialize(self, start_time, parameters, tolerance=None, stop_time=None) -> None:
        super().initialize(start_time, parameters, tolerance, stop_time)
        try:
            if self.fmi3:
                self.raw.enterContinuousTimeMode()
            else:
                self.raw.enterContinuousTimeMode()
        except FMICallException as exc:
            raise FMUError(self.name, f"cannot enter continuous-time mode: {exc}") from None
        self.nx = self.fmu.state_count
        self._x = (ctypes.c_double * max(self.nx, 1))()
        self._dx = (ctypes.c_double * max(self.nx, 1))()
        if self.fmi3:
            self._set_time = self.raw.fmi3SetTime
            self._set_x = self.raw.fmi3SetContinuousStates
            self._get_x = self.raw.fmi3GetContinuousStates
            self._get_dx = self.raw.fmi3GetContinuousStateDerivatives
        else:
            self._set_time = self.raw.fmi2SetTime
            self._set_x = self.raw.fmi2SetContinuousStates
            self._get_x = self.raw.fmi2GetContinuousStates
            self._get_dx = self.raw.fmi2GetDerivatives

    def states(self) -> np.ndarray:
        if self.nx:
            self._checked(self._get_x, self._component, self._x, self.nx)
        return np.frombuffer(self._x, dtype=float, count=self.nx).copy()

    def set_time(self, t: float) -> None:
        self._checked(self._set_time, self._component, t)

    def set_states(self, x) -> None:
        if self.nx:
            self._x[:] = [float(v) for v in x]
            self._checked(self._set_x, self._component, self._x, self.nx)

    def derivatives(self) -> np.ndarray:
        if self.nx:
            self._checked(self._get_dx, self._component, self._dx, self.nx)
        return np.frombuffer(self._dx, dtype=float, count=self.nx).copy()

    def _checked(self, fn, *args):
        try:
            fn(*args)
        except FMICallException as exc:
            raise FMUError(self.name, f"{exc}") from None


class CoSimulationInstance(_Instance):
    """A CS FMU stepped at communication points; FMU state get/set when the FMU can."""

    kind = "cs"

    def _class(self):
        from fmpy.fmi2 import FMU2Slave
        from fmpy.fmi3 import FMU3Slave
        return FMU3Slave if self.fmu.fmi_version == "3" else FMU2Slave

    @property
    def can_get_and_set_state(self) -> bool:
        cs = self.fmu.description.coSimulation
        return bool(getattr(cs, "canGetAndSetFMUState", False) or getattr(cs, "canGetAndSetFMUstate", False))

    def do_step(self, t: float, h: float) -> None:
        try:
            self.raw.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        except FMICallException as exc:
            raise FMUError(self.name, f"step from t = {t:.6g} s (h = {h:.3g} s) failed: {exc}") from None

    def get_state(self):
        return self._call("getFMUState" if self.fmi3 else "getFMUstate")

    def set_state(self, state) -> None:
        self._call("setFMUState" if self.fmi3 else "setFMUstate", state)

    def free_state(self, state) -> None:
        self._call("freeFMUState" if self.fmi3 else "freeFMUstate", state)
