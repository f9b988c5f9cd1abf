"""The engine: prescribed motion (vectorised inverse dynamics) and the one stepped loop of every
torque-driven or coupled run (`integrate`); `run.run_system` dispatches and returns a `Run`."""
