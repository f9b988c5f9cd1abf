"""Crank drives: a prescribed motion (constant speed, linear speed ramp) or a torque line.

A prescribed drive gives the crank motion as a function of time, `motion(t)` -> angle [rad],
speed [rad/s], acceleration [rad/s^2], and its own sample grid. A torque drive makes angle and speed
states of the engine's ODE; its torque-speed line `torque(speed)` [N m] adds to any torque an FMU
puts on `mechanism.crank_torque` (Section 3.9).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class ConstantSpeed:
    """Crank turning at `speed` [rad/s] from `initial_angle` [rad]."""

    speed: float
    initial_angle: float = 0.0
    torque_driven = False

    def motion(self, t):
        t = np.asarray(t, dtype=float)
        return self.initial_angle + self.speed * t, np.full_like(t, self.speed), np.zeros_like(t)

    def motion_at(self, t: float) -> tuple[float, float, float]:
        """Angle, speed and acceleration at one time, in plain floats (the engine's right-hand side)."""
        return self.initial_angle + self.speed * t, self.speed, 0.0

    @property
    def top_speed(self) -> float:
        return abs(self.speed)

    def sample_count(self, sim) -> int:
        if sim.duration is not None:
            step = sim.output_step or 2 * np.pi / (self.speed * sim.samples_per_cycle)
            return max(2, int(min(round(sim.duration / step), 2 ** 62))) + 1
        return sim.cycles * sim.samples_per_cycle + 1

    def time_grid(self, sim) -> np.ndarray:
        """Sample times [s]: `sim.cycles` revolutions at `sim.samples_per_cycle`, or `sim.duration`."""
        if sim.duration is not None:
            return np.linspace(0.0, sim.duration, self.sample_count(sim))
        return np.linspace(0.0, sim.cycles * 2 * np.pi / self.speed, self.sample_count(sim))


@dataclass(frozen=True)
class Ramp:
    """Linear speed ramp at constant angular acceleration [rad/s^2] from `initial_speed` to `final_speed`."""

    acceleration: float
    final_speed: float
    initial_speed: float = 0.0
    initial_angle: float = 0.0
    torque_driven = False

    def motion(self, t):
        t = np.asarray(t, dtype=float)
        speed = self.initial_speed + self.acceleration * t
        angle = self.initial_angle + self.initial_speed * t + 0.5 * self.acceleration * t * t
        return angle, speed, np.full_like(t, self.acceleration)

    def motion_at(self, t: float) -> tuple[float, float, float]:
        return (self.initial_angle + self.initial_speed * t + 0.5 * self.acceleration * t * t,
                self.initial_speed + self.acceleration * t, self.acceleration)

    @property
    def top_speed(self) -> float:
        return max(abs(self.initial_speed), abs(self.final_speed))

    def sample_count(self, sim) -> int:
        duration = sim.duration or (self.final_speed - self.initial_speed) / self.acceleration
        step = sim.output_step or min(1e-3, 2 * np.pi / (self.final_speed * 64))
        return int(min(np.ceil(duration / step), 2 ** 62)) + 1

    def time_grid(self, sim) -> np.ndarray:
        duration = sim.duration or (self.final_speed - self.initial_speed) / self.acceleration
        return np.linspace(0.0, duration, self.sample_count(sim))


@dataclass(frozen=True)
class TorqueLine:
    """Torque drive: stall_torque * (1 - speed / no_load_speed) [N m], or a constant stall_torque
    without no_load_speed; the crank starts at `initial_angle` [rad] and `initial_speed` [rad/s]."""

    stall_torque: float = 0.0
    no_load_speed: float | None = None
    initial_speed: float = 0.0
    initial_angle: float = 0.0
    torque_driven = True

    def sample_count(self, sim) -> int:
        return integrated_sample_count(sim, self)

    @property
    def top_speed(self) -> float | None:
        """The speed the drive is expected to reach at most [rad/s]: its no-load speed (or its start), None
        for a constant torque (no bound is known before the run)."""
        return max(abs(self.no_load_speed), abs(self.initial_speed)) if self.no_load_speed else None

    def torque(self, speed):
        """Drive torque [N m] at crank speed(s) [rad/s], same shape as `speed`."""
        if self.no_load_speed is None:
            return np.full_like(np.asarray(speed, float), self.stall_torque)
        return self.stall_torque * (1.0 - np.asarray(speed, float) / self.no_load_speed)

    def torque_at(self, speed: float) -> float:
        if self.no_load_speed is None:
            return self.stall_torque
        return self.stall_torque * (1.0 - speed / self.no_load_speed)


Drive = ConstantSpeed | Ramp | TorqueLine


#: the fewest output samples a crank revolution needs for cycle metrics (peak, RMS, work over it): the
#: window runs between the samples nearest the revolution's ends, so it is one revolution to within a
#: sample (1.6 % at 64), and a peak between samples is missed (a 2nd-order torque's by at most 0.5 %)
MIN_CYCLE_SAMPLES = 64


def integrated_output_step(sim, drive=None) -> float:
    """The output step [s] of a run through the stepped integrator: `output_step`, else 1 ms, or finer
    where the drive's top speed would leave fewer than MIN_CYCLE_SAMPLES samples a revolution."""
    if sim.output_step:
        return sim.output_step
    top = getattr(drive, "top_speed", None)
    return min(1e-3, 2 * np.pi / (MIN_CYCLE_SAMPLES * top)) if top else 1e-3


def integrated_sample_count(sim, drive=None) -> int:
    """Samples of a run through the stepped integrator (torque drive or FMUs): every output step
    (`integrated_output_step`) over `duration`, both ends included."""
    return int(min(round(sim.duration / integrated_output_step(sim, drive)), 2 ** 62)) + 1


def drive_from_spec(spec) -> Drive:
    """The runtime drive of a validated drive section (schema.DriveSpec)."""
    if spec.type == "constant-speed":
        return ConstantSpeed(spec.speed, spec.initial_angle)
    if spec.type == "ramp":
        return Ramp(spec.acceleration, spec.final_speed, spec.initial_speed, spec.initial_angle)
    return TorqueLine(spec.stall_torque, spec.no_load_speed, spec.initial_speed, spec.initial_angle)


@dataclass(frozen=True)
class MotorLosses:
    """The electrical input of a DC motor holding the prescribed motion (chapter 4's prototypes): it
    supplies the input torque tau plus a constant drag `loss_torque` [N m] (bearings, brushes), and its
    copper losses are `copper_loss` tau_m^2 [W] (R / K^2 of a motor with resistance R and torque constant
    K). P_el = tau_m w + copper_loss tau_m^2 [W]; a regulated supply that cannot take power back (the
    prototype's, Eq. 3.13's assumption) delivers max(P_el, 0), unless `regenerates`."""

    loss_torque: float = 0.0
    copper_loss: float = 0.0
    regenerates: bool = False

    def electrical_power(self, torque: np.ndarray, speed: np.ndarray) -> np.ndarray:
        motor_torque = np.asarray(torque, dtype=float) + self.loss_torque * np.sign(speed)
        power = motor_torque * speed + self.copper_loss * motor_torque ** 2
        return power if self.regenerates else np.maximum(power, 0.0)

    def power_split(self, torque: np.ndarray, speed: np.ndarray) -> dict[str, np.ndarray]:
        """Where the electrical power goes [W]: the shaft's tau w, the drag's loss_torque |w|, the copper's
        copper_loss tau_m^2, and the power the supply refuses to take back (max(-P_el, 0) unless it
        regenerates: dissipated outside the motor, a brake resistor's); electrical = their sum."""
        torque, speed = np.asarray(torque, dtype=float), np.asarray(speed, dtype=float)
        motor_torque = torque + self.loss_torque * np.sign(speed)
        power = motor_torque * speed + self.copper_loss * motor_torque ** 2
        refused = np.zeros_like(power) if self.regenerates else np.maximum(-power, 0.0)
        return {"electrical": self.electrical_power(torque, speed), "shaft": torque * speed,
                "drag": self.loss_torque * np.abs(speed), "copper": self.copper_loss * motor_torque ** 2,
                "refused": refused}
