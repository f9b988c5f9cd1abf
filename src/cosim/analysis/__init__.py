"""Analyses over many runs: parameter sweeps, tuning, and the force-spline export."""
