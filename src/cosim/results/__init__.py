"""Results: a run's series (with units), its summary metrics, and the files written and read back."""

from .run import Run

__all__ = ["Run"]
