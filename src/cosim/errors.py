"""The exceptions of cosim: one base, two kinds, mapped to exit codes by the CLI.

* `InputError` (exit 2): the user's input is wrong (scenario file, arguments, a results folder to
  report on). Found before any work starts; the message names the file and the key.
* `RunError` (exit 1): valid input, but the run failed (solver, FMU, coupling). A failed run keeps
  its samples where it can.

Every exception cosim raises on purpose derives from `CosimError`; anything else is a bug.
"""

from __future__ import annotations


class CosimError(Exception):
    """Base of every error cosim reports to the user."""

    exit_code = 1

    @property
    def lines(self) -> list[str]:
        """The message, one line per problem: one for a message (a newline in it, a file name's, is shown
        escaped by the CLI, not a second line); a ScenarioError has one per problem."""
        return [str(self) or type(self).__name__]


class InputError(CosimError, ValueError):
    """Bad input: a scenario, an argument or a file to read (exit code 2)."""

    exit_code = 2


class RunError(CosimError, RuntimeError):
    """A run of valid input failed (exit code 1)."""

    exit_code = 1


class ScenarioError(InputError):
    """One or more problems in a scenario file; `problems` holds one line each (file and key)."""

    def __init__(self, problems: list[str]):
        super().__init__("\n".join(problems))
        self.problems = list(problems)

    @property
    def lines(self) -> list[str]:
        return self.problems


class ResultsError(InputError):
    """A results folder to read (report, comparison) is missing, incomplete or malformed."""


class SimulationError(RunError):
    """The solver failed; the message names the variant and the time reached."""


class FMUError(RunError):
    """An FMU could not be loaded, instantiated, initialised or evaluated."""

    def __init__(self, fmu: str, what: str):
        super().__init__(f"FMU {fmu!r}: {what}")
        self.fmu = fmu


class CouplingError(RunError):
    """The coupled run failed (the samples recorded up to the failure are kept by the engine)."""


__all__ = ["CosimError", "InputError", "RunError", "ScenarioError", "ResultsError", "SimulationError", "FMUError", "CouplingError"]
