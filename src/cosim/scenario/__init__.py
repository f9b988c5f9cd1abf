"""Scenario files: schema (pydantic) and loading into typed variant configurations."""

from .loader import Scenario, ScenarioError, VariantConfig, load_scenario

__all__ = ["Scenario", "ScenarioError", "VariantConfig", "load_scenario"]
