"""Scenario files: schema (pydantic) and parsing into a typed spec per variant (no runtime objects)."""

from .loader import Scenario, ScenarioError, VariantSpec, deep_merge, load_scenario, parse_variant, read_yaml

__all__ = ["Scenario", "ScenarioError", "VariantSpec", "deep_merge", "load_scenario", "parse_variant", "read_yaml"]
