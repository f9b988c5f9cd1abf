"""The in-line slider-crank (Fig. 2.8a): crank A-B, connecting rod B-C, slider C guided along x (D)."""

from __future__ import annotations

import math

import numpy as np

from .friction import rotary_factor, sliding_factor
from .geometry import UnitKinematics, cross, pair, rotating_point
from .kind import MechanismKind


class SliderCrank(MechanismKind):
    name = "slider-crank"
    joint_descriptions = {
        "A": "crank-ground revolute: force of the ground on the crank",
        "B": "rod-crank pin: force of the crank on the rod",
        "C": "slider-rod pin: force of the rod on the slider",
        "D": "slider-ground translational: force of the ground on the slider",
    }
    friction_joints = ("A", "B", "C", "D")
    rotary_joints = ("A", "B", "C")
    guide_joint = "D"
    sliding_normal = {"D": 1}  # the guide's force is (friction along x, normal along y)

    def geometry_problems(self, crank_length, rod_length, rod_com, geometry):
        if rod_length <= crank_length:
            return [f"rod.length ({rod_length:g} m) must be longer than crank.length "
                    f"({crank_length:g} m) for a slider-crank to turn fully"]
        return []

    def slider_offset(self, p) -> float:
        """Distance of the slider axis from the crank axis along y [m] (0: in line)."""
        return 0.0

    def unit_kinematics(self, p, angle) -> UnitKinematics:
        a = np.atleast_1d(np.asarray(angle, dtype=float))
        c, s = np.cos(a), np.sin(a)
        l1, l2, r1, r2, e = p.crank.length, p.rod.length, p.crank.com, p.rod.com, self.slider_offset(p)
        pin = rotating_point(l1, c, s)
        g1 = rotating_point(r1, c, s)
        # Eq. 2.50: l1 sin a + l2 sin phi = e (phi = -beta of Eq. 2.25), slider at l1 cos a + l2 cos phi
        sin_phi = (e - l1 * s) / l2 if e else -(l1 / l2) * s
        cos_phi = np.sqrt(1.0 - sin_phi * sin_phi)
        phi = np.arctan2(sin_phi, cos_phi)
        phi_1 = -l1 * c / (l2 * cos_phi)  # Eq. 2.26 per unit speed
        phi_2 = (l2 * phi_1 * phi_1 * sin_phi + l1 * s) / (l2 * cos_phi)
        x = l1 * c + l2 * cos_phi  # Eq. 2.27 measured from the crank axis
        x_1 = -l1 * s - l2 * phi_1 * sin_phi  # Eq. 2.28 per unit speed
        x_2 = -l1 * c - l2 * (phi_2 * sin_phi + phi_1 * phi_1 * cos_phi)
        u, n = pair(cos_phi, sin_phi), pair(-sin_phi, cos_phi)  # along and across the rod B -> C
        g2 = (pin[0] + r2 * u, pin[1] + r2 * phi_1[:, None] * n,
              pin[2] + r2 * (phi_2[:, None] * n - (phi_1 * phi_1)[:, None] * u))  # Eqs. 2.29-2.31
        return UnitKinematics(a, pin, g1, g2, (phi, phi_1, phi_2), (x, x_1, x_2))

    def slider_state(self, p, angle: float, speed: float) -> tuple[float, float]:
        """Eqs. 2.27-2.28 in plain floats (numpy's per-call cost on one element would dominate)."""
        l1, l2, e = p.crank.length, p.rod.length, self.slider_offset(p)
        c, s = math.cos(angle), math.sin(angle)
        if e:
            return super().slider_state(p, angle, speed)
        root = math.sqrt(l2 * l2 - (l1 * s) ** 2)
        return l1 * c + root, (-l1 * s - l1 * l1 * s * c / root) * speed

    def slider_function(self, p):
        l1, l2, e = p.crank.length, p.rod.length, self.slider_offset(p)
        sin, cos, sqrt = math.sin, math.cos, math.sqrt
        if e:
            def offset_state(angle: float, speed: float) -> tuple[float, float]:
                """Eqs. 2.27-2.28 with the offset, in `unit_kinematics`' operations."""
                c, s = cos(angle), sin(angle)
                sin_phi = (e - l1 * s) / l2
                cos_phi = sqrt(1.0 - sin_phi * sin_phi)
                phi_1 = -l1 * c / (l2 * cos_phi)
                return l1 * c + l2 * cos_phi, speed * (-l1 * s - l2 * phi_1 * sin_phi)

            return offset_state

        def state(angle: float, speed: float) -> tuple[float, float]:
            """Eqs. 2.27-2.28, as `slider_state`."""
            c, s = cos(angle), sin(angle)
            root = sqrt(l2 * l2 - (l1 * s) ** 2)
            return l1 * c + root, (-l1 * s - l1 * l1 * s * c / root) * speed

        return state

    def forward_function(self, p, gravity):
        """Frictionless `solve` at zero crank acceleration, and J(a), at one configuration in floats: the
        same operations in the same order as `unit_kinematics`, `UnitKinematics.at` and `solve`, so the
        result is the vectorised one to the last bit (a test holds it)."""
        l1, l2, r1, r2, e = p.crank.length, p.rod.length, p.crank.com, p.rod.com, self.slider_offset(p)
        m1, m2, m3, gx, gy = p.crank.mass, p.rod.mass, p.slider_mass, gravity[0], gravity[1]
        i1, i2 = p.crank.inertia, p.rod.inertia

        def terms(angle: float, speed: float, slider_force) -> tuple[float, float]:
            c, s = math.cos(angle), math.sin(angle)
            sin_phi = (e - l1 * s) / l2 if e else -(l1 / l2) * s
            cos_phi = math.sqrt(1.0 - sin_phi * sin_phi)
            phi = float(np.arctan2(sin_phi, cos_phi))  # numpy's, which can differ from math.atan2 in the last bit
            phi_1 = -l1 * c / (l2 * cos_phi)
            phi_2 = (l2 * phi_1 * phi_1 * sin_phi + l1 * s) / (l2 * cos_phi)
            x = l1 * c + l2 * cos_phi
            x_1 = -l1 * s - l2 * phi_1 * sin_phi
            x_2 = -l1 * c - l2 * (phi_2 * sin_phi + phi_1 * phi_1 * cos_phi)
            w2 = speed * speed
            pin_x, pin_y, g1_x, g1_y = l1 * c, l1 * s, r1 * c, r1 * s
            g2_x, g2_y = pin_x + r2 * cos_phi, pin_y + r2 * sin_phi
            rp = r2 * phi_1
            g2_1x, g2_1y = l1 * -s + rp * -sin_phi, l1 * c + rp * cos_phi
            p2 = phi_1 * phi_1
            g2_2x = l1 * -c + r2 * (phi_2 * -sin_phi - p2 * cos_phi)
            g2_2y = l1 * -s + r2 * (phi_2 * cos_phi - p2 * sin_phi)
            # Newton-Euler of `solve` without friction, crank acceleration 0
            applied = slider_force(x, speed * x_1) + m3 * gx
            sin_r, cos_r = math.sin(phi), math.cos(phi)
            f_cx = m3 * (w2 * x_2) - applied
            ri_x, ri_y = m2 * (w2 * g2_2x - gx), m2 * (w2 * g2_2y - gy)
            f_cy = (((pin_x - g2_x) * ri_y - (pin_y - g2_y) * ri_x) + l2 * sin_r * f_cx
                    - i2 * (w2 * phi_2)) / (l2 * cos_r)
            f_bx, f_by = ri_x + f_cx, ri_y + f_cy
            f_ax, f_ay = m1 * (w2 * (r1 * -c) - gx) + f_bx, m1 * (w2 * (r1 * -s) - gy) + f_by
            torque = (g1_x * f_ay - g1_y * f_ax) + ((pin_x - g1_x) * f_by - (pin_y - g1_y) * f_bx)
            g1_1x, g1_1y = r1 * -s, r1 * c
            inertia = (i1 + m1 * (g1_1x * g1_1x + g1_1y * g1_1y) + m2 * (g2_1x * g2_1x + g2_1y * g2_1y)
                       + i2 * (phi_1 * phi_1) + m3 * (x_1 * x_1))
            return torque, inertia

        return terms

    friction_magnitudes = ("A", "B", "C", "D")

    def friction_function(self, p, gravity):
        """`solve` with friction at one configuration in floats (the protocol of `MechanismKind.
        friction_function`). Every joint force is affine in the crank acceleration and in the friction
        terms t_A, t_B, t_C (pin torques) and f_D (guide force), which are constants at one angle and speed
        times the joint-force magnitudes: the zero-acceleration part and the part per unit acceleration are
        computed once, in `solve`'s formulas, and a pass of the fixed point is a few products."""
        l1, l2, r1, r2, e = p.crank.length, p.rod.length, p.crank.com, p.rod.com, self.slider_offset(p)
        m1, m2, m3, gx, gy = p.crank.mass, p.rod.mass, p.slider_mass, gravity[0], gravity[1]
        i1, i2 = p.crank.inertia, p.rod.inertia
        f_a, f_b, f_c = (rotary_factor(p.friction.get(j)) for j in ("A", "B", "C"))
        f_d = sliding_factor(p.friction.get("D"))
        sin, cos, sqrt, atan2, hypot = math.sin, math.cos, math.sqrt, math.atan2, math.hypot

        def prepare(angle: float, speed: float, slider_force):
            c, s = cos(angle), sin(angle)
            sin_phi = (e - l1 * s) / l2 if e else -(l1 / l2) * s
            cos_phi = sqrt(1.0 - sin_phi * sin_phi)
            phi = atan2(sin_phi, cos_phi)
            phi_1 = -l1 * c / (l2 * cos_phi)
            phi_2 = (l2 * phi_1 * phi_1 * sin_phi + l1 * s) / (l2 * cos_phi)
            x = l1 * c + l2 * cos_phi
            x_1 = -l1 * s - l2 * phi_1 * sin_phi
            x_2 = -l1 * c - l2 * (phi_2 * sin_phi + phi_1 * phi_1 * cos_phi)
            w2 = speed * speed
            pin_x, pin_y, g1_x, g1_y = l1 * c, l1 * s, r1 * c, r1 * s
            b_x, b_y = pin_x - (pin_x + r2 * cos_phi), pin_y - (pin_y + r2 * sin_phi)  # B - G2
            rp, p2 = r2 * phi_1, phi_1 * phi_1
            g2_1x, g2_1y = l1 * -s + rp * -sin_phi, l1 * c + rp * cos_phi
            g2_2x = l1 * -c + r2 * (phi_2 * -sin_phi - p2 * cos_phi)
            g2_2y = l1 * -s + r2 * (phi_2 * cos_phi - p2 * sin_phi)
            sin_r, cos_r = sin(phi), cos(phi)
            arm, den = l2 * sin_r, l2 * cos_r
            # friction per unit joint-force magnitude, from the joints' relative motions (as in `solve`)
            rod_speed = speed * phi_1
            k_a = f_a(speed) if f_a else 0.0
            k_b = f_b(rod_speed - speed) if f_b else 0.0
            k_c = f_c(rod_speed) if f_c else 0.0
            k_d = f_d(speed * x_1) if f_d else 0.0
            applied = slider_force(x, speed * x_1) + m3 * gx
            # the forces at zero acceleration without friction (0) and per unit crank acceleration (1)
            f_cx0, f_cx1 = m3 * (w2 * x_2) - applied, m3 * x_1
            ri_x0, ri_y0, ri_x1, ri_y1 = m2 * (w2 * g2_2x - gx), m2 * (w2 * g2_2y - gy), m2 * g2_1x, m2 * g2_1y
            f_cy0 = ((b_x * ri_y0 - b_y * ri_x0) + arm * f_cx0 - i2 * (w2 * phi_2)) / den
            f_cy1 = ((b_x * ri_y1 - b_y * ri_x1) + arm * f_cx1 - i2 * phi_1) / den
            c_x0, c_y0 = m1 * (w2 * (r1 * -c) - gx), m1 * (w2 * (r1 * -s) - gy)
            c_x1, c_y1 = m1 * (r1 * -s), m1 * (r1 * c)
            # torque = i1 a + G1 x F_A + (B - G1) x F_B - t_A + t_B, with F_A = m1 (a_G1 - g) + F_B
            tau00 = (g1_x * c_y0 - g1_y * c_x0) + (pin_x * (ri_y0 + f_cy0) - pin_y * (ri_x0 + f_cx0))
            g1_1x, g1_1y = r1 * -s, r1 * c
            inertia = (i1 + m1 * (g1_1x * g1_1x + g1_1y * g1_1y) + m2 * (g2_1x * g2_1x + g2_1y * g2_1y)
                       + i2 * (phi_1 * phi_1) + m3 * (x_1 * x_1))
            # tau0 = tau00 + sum of coefficient * magnitude: F_B's friction part (-f_D, (arm (-f_D) + t_B + t_C) / den)
            # turns it by B x F_B, and -t_A + t_B act on the crank directly
            lever_x = pin_x / den
            coefficients = c_a, c_b, c_c, c_d = (-k_a, k_b * (lever_x + 1.0), k_c * lever_x,
                                                 k_d * (pin_y - lever_x * arm))
            f_bx1, f_by1 = ri_x1 + f_cx1, ri_y1 + f_cy1  # the joint forces per unit acceleration
            f_ax1, f_ay1 = c_x1 + f_bx1, c_y1 + f_by1

            def magnitudes(acc: float, m: tuple[float, ...]):
                """|F_A|, |F_B|, |F_C| and |N_D| [N] at crank acceleration acc under the friction of m, with
                the `MechanismKind.friction_function` figures of the pass."""
                m_a, m_b, m_c, m_d = m
                t_b, t_c, fr_d = k_b * m_b, k_c * m_c, k_d * m_d
                f_cx = f_cx0 + acc * f_cx1 - fr_d
                f_cy = f_cy0 + acc * f_cy1 + (arm * -fr_d + t_b + t_c) / den
                f_bx, f_by = ri_x0 + acc * ri_x1 + f_cx, ri_y0 + acc * ri_y1 + f_cy
                f_ax, f_ay = c_x0 + acc * c_x1 + f_bx, c_y0 + acc * c_y1 + f_by
                a, b, c, n_d = hypot(f_ax, f_ay), hypot(f_bx, f_by), hypot(f_cx, f_cy), -f_cy - m3 * gy
                slope = ((c_a * (f_ax * f_ax1 + f_ay * f_ay1) / a if a else 0.0)
                         + (c_b * (f_bx * f_bx1 + f_by * f_by1) / b if b else 0.0)
                         + (c_c * (f_cx * f_cx1 + f_cy * f_cy1) / c if c else 0.0)
                         + c_d * (-f_cy1 if n_d >= 0.0 else f_cy1))
                d = abs(n_d)
                return ((a, b, c, d), c_a * a + c_b * b + c_c * c + c_d * d, slope,
                        max(abs(a - m_a), abs(b - m_b), abs(c - m_c), abs(d - m_d)), max(a, b, c, d))

            return inertia, tau00, coefficients, magnitudes

        return prepare

    def solve(self, mech, k, applied, mag):
        """Newton-Euler of slider, rod and crank; friction from the previous joint-force magnitudes."""
        p, g = mech.params, mech.gravity_xy
        l2 = p.rod.length
        sin_phi, cos_phi = np.sin(k.rod_angle), np.cos(k.rod_angle)
        # friction at each joint, from the relative motion of the two bodies it connects
        t_a = mech.rotary_friction("A", k.speed, mag["A"])  # on the crank, relative to ground
        t_b = mech.rotary_friction("B", k.rod_speed - k.speed, mag["B"])  # on the rod, relative to crank
        t_c = mech.rotary_friction("C", k.rod_speed, mag["C"])  # on the rod, relative to slider
        f_d = mech.sliding_friction("D", k.slider_velocity, np.abs(mag["D"]))  # on the slider along x
        # slider: m3 a = F_C + applied + friction (x); 0 = F_Cy + N_D + m3 g_y (y)
        f_cx = p.slider_mass * k.slider_acceleration - applied - f_d
        # rod: F_B = m2 (a_G2 - g) + F_C, moment about G2 gives F_Cy
        rod_inertial = p.rod.mass * (k.rod_com_acceleration - g)
        b_minus_g2 = k.pin - k.rod_com
        f_cy = (cross(b_minus_g2, rod_inertial) + l2 * sin_phi * f_cx + t_b + t_c
                - p.rod.inertia * k.rod_acceleration) / (l2 * cos_phi)
        f_c = np.stack([f_cx, f_cy], axis=-1)
        n_d = -f_cy - p.slider_mass * g[1]
        f_b = rod_inertial + f_c
        # crank: F_A = m1 (a_G1 - g) + F_B; moment about G1 gives the input torque
        f_a = p.crank.mass * (k.crank_com_acceleration - g) + f_b
        torque = (p.crank.inertia * k.acceleration + cross(k.crank_com, f_a)
                  + cross(k.pin - k.crank_com, f_b) - t_a + t_b)
        joints = {"A": f_a, "B": f_b, "C": f_c, "D": np.stack([f_d, n_d], axis=-1)}
        # each joint's friction power [W] (>= 0); their sum in this order is the former single expression's
        loss = {"A": -(t_a * k.speed), "B": -(t_b * (k.rod_speed - k.speed)), "C": -(t_c * k.rod_speed),
                "D": -(f_d * k.slider_velocity)}
        return torque, joints, loss

    def rod_force(self, joints, rod_angle):
        """The rod pushes the slider along B -> C: the force of the rod on the slider along the rod."""
        return joints["C"][:, 0] * np.cos(rod_angle) + joints["C"][:, 1] * np.sin(rod_angle)
