"""Scenario files: schema (pydantic) and parsing into a typed spec per variant (no runtime objects)."""

from .loader import (Scenario, ScenarioError, VariantSpec, deep_merge, leaf_keys, load_scenario, parse_variant,
                     read_yaml, removed_message, removed_section)

__all__ = ["Scenario", "ScenarioError", "VariantSpec", "deep_merge", "leaf_keys", "load_scenario", "parse_variant",
           "read_yaml", "removed_message", "removed_section"]
