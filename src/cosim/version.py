"""The package version (one place; cosim/__init__ and the results provenance read it)."""

__version__ = "0.1.0"
