"""cosim: co-simulation of resonance-balanced slider-crank and Scotch-yoke mechanisms."""

__version__ = "0.1.0"
