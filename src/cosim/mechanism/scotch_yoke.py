"""The Scotch-yoke (Fig. 2.8b): crank A-B, pin B sliding in the yoke's slot, yoke guided at C, slider
joined to the yoke at D and guided along x (E)."""

from __future__ import annotations

import math

import numpy as np

from .friction import rotary_factor, sliding_factor
from .geometry import UnitKinematics, cross, pair, rotating_point
from .kind import MechanismKind


class ScotchYoke(MechanismKind):
    name = "scotch-yoke"
    joint_descriptions = {
        "A": "crank-ground revolute: force of the ground on the crank",
        "B": "crank pin in the yoke slot: force of the crank pin on the yoke",
        "C": "yoke-ground inline guide: force of the ground on the yoke",
        "D": "slider-yoke joint: force of the yoke on the slider",
        "E": "slider-ground translational: force of the ground on the slider",
    }
    # the slider and the yoke move together at D
    friction_joints = ("A", "B", "C", "E")
    rotary_joints = ("A",)
    guide_joint = "E"
    sliding_normal = {"C": 1, "E": 1}  # guides along x; the slot B's normal is f_bx, used directly in `solve`

    def geometry_problems(self, crank_length, rod_length, rod_com, geometry):
        if rod_com >= rod_length:
            return ["rod.com (the yoke's guide C) must lie between the slot and the slider joint D, "
                    "i.e. be shorter than rod.length"]
        return []

    def unit_kinematics(self, p, angle) -> UnitKinematics:
        # The slot centre line follows x_s = l1 cos a (Eq. 2.51); the slider joint D sits at x_s + l2,
        # the yoke's centre of mass and in-line guide C at x_s + r2. (Eq. 2.33 writes x3 = l1 sin a,
        # measuring the angle from the y axis; cosim uses TDC at 0 rad for both kinds.)
        a = np.atleast_1d(np.asarray(angle, dtype=float))
        c, s = np.cos(a), np.sin(a)
        l1, l2, r1, r2 = p.crank.length, p.rod.length, p.crank.com, p.rod.com
        pin = rotating_point(l1, c, s)
        g1 = rotating_point(r1, c, s)
        zeros = np.zeros_like(a)
        xs = (pin[0][:, 0], pin[1][:, 0], pin[2][:, 0])
        g2 = (pair(xs[0] + r2, zeros), pair(xs[1], zeros), pair(xs[2], zeros))
        return UnitKinematics(a, pin, g1, g2, (zeros, zeros, zeros), (xs[0] + l2, xs[1], xs[2]))

    def slider_state(self, p, angle: float, speed: float) -> tuple[float, float]:
        l1, l2 = p.crank.length, p.rod.length
        return l1 * math.cos(angle) + l2, -l1 * math.sin(angle) * speed

    def forward_function(self, p, gravity):
        """Frictionless `solve` at zero crank acceleration, and J(a), at one configuration in floats, in the
        vectorised model's order of operations (the same result to the last bit; a test holds it)."""
        l1, l2, r1, r2 = p.crank.length, p.rod.length, p.crank.com, p.rod.com
        m1, m2, m3, gx, gy = p.crank.mass, p.rod.mass, p.slider_mass, gravity[0], gravity[1]
        i1, i2 = p.crank.inertia, p.rod.inertia

        def terms(angle: float, speed: float, slider_force) -> tuple[float, float]:
            c, s = math.cos(angle), math.sin(angle)
            w2 = speed * speed
            x_1 = l1 * -s
            x_dd = w2 * (l1 * -c)
            applied = slider_force(l1 * c + l2, speed * x_1) + m3 * gx
            f_dx = m3 * x_dd - applied
            f_bx = m2 * (x_dd - gx) + f_dx
            pin_x, pin_y, g1_x, g1_y = l1 * c, l1 * s, r1 * c, r1 * s
            f_ax, f_ay = m1 * (w2 * (r1 * -c) - gx) + f_bx, m1 * (w2 * (r1 * -s) - gy) + 0.0
            torque = (g1_x * f_ay - g1_y * f_ax) + ((pin_x - g1_x) * 0.0 - (pin_y - g1_y) * f_bx)
            g1_1x, g1_1y = r1 * -s, r1 * c
            inertia = (i1 + m1 * (g1_1x * g1_1x + g1_1y * g1_1y) + m2 * (x_1 * x_1 + 0.0 * 0.0)
                       + i2 * 0.0 + m3 * (x_1 * x_1))
            return torque, inertia

        return terms

    #: the last, B, is the slot's normal force |F_Bx|, which its sliding friction F_By is proportional to
    friction_magnitudes = ("A", "B", "C", "D", "E", "B")

    def friction_function(self, p, gravity):
        """`solve` with friction at one configuration in floats (the protocol of `MechanismKind.
        friction_function`): the zero-acceleration forces and those per unit crank acceleration computed
        once in `solve`'s formulas, the friction terms (pin torques t_A, t_B, guide forces F_Cx, F_Ex and the
        slot's F_By) from the magnitudes of the previous pass. `solve` takes F_By from the F_Bx of the same
        evaluation; here it takes the previous pass's, so that the torque stays affine in the acceleration:
        the fixed point is the same."""
        l1, l2, r1, r2 = p.crank.length, p.rod.length, p.crank.com, p.rod.com
        m1, m2, m3, gx, gy = p.crank.mass, p.rod.mass, p.slider_mass, gravity[0], gravity[1]
        i1 = p.crank.inertia
        f_a, f_b = (rotary_factor(p.friction.get(j)) for j in ("A", "B"))
        s_b, s_c, s_e = (sliding_factor(p.friction.get(j)) for j in ("B", "C", "E"))
        lever = r2 - l2
        sin, cos, hypot = math.sin, math.cos, math.hypot

        def prepare(angle: float, speed: float, slider_force):
            c, s = cos(angle), sin(angle)
            w2 = speed * speed
            x_1 = l1 * -s
            x_d = speed * x_1
            k_a = f_a(speed) if f_a else 0.0
            k_b = f_b(speed) if f_b else 0.0
            k_slot = s_b(-(speed * (l1 * c))) if s_b else 0.0  # on the yoke, moving at -v_slot
            k_c = s_c(x_d) if s_c else 0.0
            k_e = s_e(x_d) if s_e else 0.0
            applied = slider_force(l1 * c + l2, x_d) + m3 * gx
            # the forces at zero acceleration without friction (0) and per unit crank acceleration (1)
            x_dd0 = w2 * (l1 * -c)
            f_dx0, f_dx1 = m3 * x_dd0 - applied, m3 * x_1
            f_bx0, f_bx1 = m2 * (x_dd0 - gx) + f_dx0, m2 * x_1 + f_dx1
            pin_x, pin_y, g1_x, g1_y = l1 * c, l1 * s, r1 * c, r1 * s
            c_x0, c_y0 = m1 * (w2 * (r1 * -c) - gx), m1 * (w2 * (r1 * -s) - gy)
            c_x1, c_y1 = m1 * (r1 * -s), m1 * (r1 * c)
            # torque = i1 a + G1 x F_A + (B - G1) x F_B - t_A - t_B, with F_A = m1 (a_G1 - g) + F_B
            tau00 = (g1_x * c_y0 - g1_y * c_x0) - pin_y * f_bx0
            g1_1x, g1_1y = r1 * -s, r1 * c
            inertia = i1 + m1 * (g1_1x * g1_1x + g1_1y * g1_1y) + m2 * (x_1 * x_1) + m3 * (x_1 * x_1)
            # tau0 = tau00 + sum of coefficient * magnitude: B x F_B with F_B's friction part
            # (-F_Cx - F_Ex, F_By), and -t_A - t_B on the crank directly
            coefficients = c_a, c_b, c_c, _, c_e, c_slot = (-k_a, -k_b, k_c * pin_y, 0.0, k_e * pin_y, k_slot * pin_x)

            def magnitudes(acc: float, m: tuple[float, ...]):
                """|F_A|, |F_B|, |F_Cy|, |F_D|, |N_E| and |F_Bx| [N] at crank acceleration acc under the
                friction of m (the slot's from this F_Bx, as in `solve`), with the `MechanismKind.
                friction_function` figures of the pass; the slope is the slot friction's only (the others'
                made the passes no fewer, measured)."""
                m_a, m_b, m_c, m_d, m_e, m_slot = m
                t_b, fr_e = k_b * m_b, k_e * m_e
                f_dx = f_dx0 + acc * f_dx1 - fr_e
                f_bx = f_bx0 + acc * f_bx1 - k_c * m_c - fr_e
                sign = 1.0 if f_bx >= 0.0 else -1.0
                f_by = k_slot * (sign * f_bx)
                f_cy = (l2 * f_by + l1 * s * f_bx + t_b) / lever - m2 * gy
                f_dy = f_by + f_cy + m2 * gy
                n_e = -f_dy - m3 * gy
                f_ax, f_ay = c_x0 + acc * c_x1 + f_bx, c_y0 + acc * c_y1 + f_by
                a, b, c, d, e, slot = hypot(f_ax, f_ay), hypot(f_bx, f_by), abs(f_cy), hypot(f_dx, f_dy), abs(n_e), sign * f_bx
                return ((a, b, c, d, e, slot), c_a * a + c_b * b + c_c * c + c_e * e + c_slot * slot,
                        c_slot * sign * f_bx1,
                        max(abs(a - m_a), abs(b - m_b), abs(c - m_c), abs(d - m_d), abs(e - m_e), abs(slot - m_slot)),
                        max(a, b, c, d, e))

            return inertia, tau00, coefficients, magnitudes

        return prepare

    def solve(self, mech, k, applied, mag):
        """Newton-Euler of slider, yoke and crank.

        The crank pin slides in the yoke's slot (normal force along x, sliding friction along y,
        pin friction torque if joint B has a radius); the yoke is guided by the in-line joint C
        at its centre of mass and carries the slider at D, so the yoke's moment balance gives
        the guide forces of C and E (Table 3.2).
        """
        p, g = mech.params, mech.gravity_xy
        l1, l2, r2 = p.crank.length, p.rod.length, p.rod.com
        x_d, x_dd = k.slider_velocity, k.slider_acceleration
        slot_velocity = k.pin_velocity[:, 1]  # pin velocity along the slot (y) relative to the yoke
        t_a = mech.rotary_friction("A", k.speed, mag["A"])
        t_b = mech.rotary_friction("B", k.speed, mag["B"])  # on the crank, relative to the yoke
        f_cx = mech.sliding_friction("C", x_d, np.abs(mag["C"]))  # on the yoke along x
        f_ex = mech.sliding_friction("E", x_d, np.abs(mag["E"]))  # on the slider along x
        # slider (x): m3 a = F_Dx + applied + friction
        f_dx = p.slider_mass * x_dd - applied - f_ex
        # yoke (x): m2 a = F_Bx + F_Cx - F_Dx + m2 g_x
        f_bx = p.rod.mass * (x_dd - g[0]) - f_cx + f_dx
        f_by = mech.sliding_friction("B", -slot_velocity, np.abs(f_bx))  # on the yoke, moving at -v_slot
        # yoke moment about D (it does not rotate): pin force at B, guide C and weight at x_s + r2
        f_cy = (l2 * f_by + l1 * np.sin(k.angle) * f_bx + t_b) / (r2 - l2) - p.rod.mass * g[1]
        f_dy = f_by + f_cy + p.rod.mass * g[1]
        n_e = -f_dy - p.slider_mass * g[1]
        f_b = np.stack([f_bx, f_by], axis=-1)
        f_a = p.crank.mass * (k.crank_com_acceleration - g) + f_b
        torque = (p.crank.inertia * k.acceleration + cross(k.crank_com, f_a)
                  + cross(k.pin - k.crank_com, f_b) - t_a - t_b)
        joints = {"A": f_a, "B": f_b, "C": np.stack([f_cx, f_cy], axis=-1),
                  "D": np.stack([f_dx, f_dy], axis=-1), "E": np.stack([f_ex, n_e], axis=-1)}
        # each joint's friction power [W] (>= 0): B's pin torque and its sliding in the slot
        loss = {"A": -(t_a * k.speed), "B": -(t_b * k.speed - f_by * slot_velocity), "C": -(f_cx * x_d),
                "E": -(f_ex * x_d)}
        return torque, joints, loss

    def rod_force(self, joints, rod_angle):
        """The crank pin pushes the yoke along +x."""
        return joints["B"][:, 0]
