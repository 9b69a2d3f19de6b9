"""Airframe of one multirotor: rigid body, four rotors with first-order thrust lag, the PixHawk
attitude-rate loop and mixer, linear + quadratic drag, seeded wind gusts (ROS-free).

Everything on the hot path is plain Python floats (numpy on 3-vectors costs microseconds per call).
Frames: world (x east, y north, z up), body FLU (x forward, y left, z up), origin ``uavN/fcu``.
Rotors in the PX4 quad-X layout at (+-a, +-a) in the body frame:
1 front-right (a, -a), 2 rear-left (-a, a), 3 front-left (a, a), 4 rear-right (-a, -a);
yaw reaction torque sign s = (+1, +1, -1, -1).

Integration: semi-implicit Euler (velocity first, then position; angular rate first, then the
attitude quaternion by its exact exponential), quaternion renormalised every step so the rotation
stays orthonormal.
"""
import math

from .attitude import quat_to_rot
from .noise import GaussMarkov

MOTORS_OFF, MOTORS_IDLE, MOTORS_ACTIVE = 0, 1, 2


class Wind:
    """Mean wind + per-axis Ornstein-Uhlenbeck gusts [m/s], world frame.

    The gust processes are exactly discretised Gauss-Markov processes updated at ``update_rate``
    (so their statistics do not depend on the rate); between updates the wind is held.
    """

    def __init__(self, p, normal):
        d = float(p['mean_direction'])
        self.mean = (float(p['mean_speed']) * math.cos(d), float(p['mean_speed']) * math.sin(d), 0.0)
        tau = float(p['gust_time_constant'])
        sh, sv = float(p['gust_sigma_horizontal']), float(p['gust_sigma_vertical'])
        self._g = (GaussMarkov(sh, tau, normal), GaussMarkov(sh, tau, normal),
                   GaussMarkov(sv, tau, normal))
        self.period = 1.0 / float(p['update_rate'])
        self._t_next = 0.0
        self.value = (self.mean[0] + self._g[0].x, self.mean[1] + self._g[1].x,
                      self.mean[2] + self._g[2].x)

    def update(self, t):
        """Wind at sim time ``t`` [s] (advances the gusts when due); returns (wx, wy, wz)."""
        if t >= self._t_next:
            per = self.period
            self._t_next = t + per
            g = self._g
            self.value = (self.mean[0] + g[0].step(per), self.mean[1] + g[1].step(per),
                          self.mean[2] + g[2].step(per))
        return self.value


class Airframe:
    """Rigid-body multirotor with motors and the PixHawk rate loop.

    State (public floats): position ``px, py, pz`` [m] world, velocity ``vx, vy, vz`` [m/s] world,
    attitude quaternion ``qw, qx, qy, qz`` (body -> world), body rates ``wx, wy, wz`` [rad/s],
    rotor thrusts ``f`` (list of 4) [N], last world acceleration ``ax, ay, az`` [m/s^2].

    Inputs per step: total thrust command [N] and body-rate command [rad/s] (what the MRS UAV
    System sends to the PixHawk, paper Sec. 3.1), the motor mode, and the external wrench of the
    environment (force world [N], torque body [N m], extra rigidly attached mass [kg]).
    """

    def __init__(self, dyn, pixhawk, wind_params, normal, x, y, z, heading, ground=None):
        self.mass = float(dyn['mass'])
        self.g = float(dyn['gravity'])
        self.J = tuple(float(v) for v in dyn['inertia'])
        self.arm = float(dyn['motor_arm'])
        self.f_max = float(dyn['thrust_to_weight']) * self.mass * self.g / 4.0
        self.f_idle = float(dyn['idle_thrust_fraction']) * self.f_max
        self.tau_m = float(dyn['motor_time_constant'])
        self.km = float(dyn['yaw_moment_coefficient'])
        self.c1 = tuple(float(v) for v in dyn['drag_linear'])
        self.c2 = float(dyn['drag_quadratic'])
        self.extra_arm2 = float(dyn['extra_mass_arm']) ** 2
        self.kp_r = tuple(float(v) for v in pixhawk['rate_p'])
        self.ki_r = tuple(float(v) for v in pixhawk['rate_i'])
        self.il_r = tuple(float(v) for v in pixhawk['rate_i_limit'])
        self.max_rate = tuple(float(v) for v in pixhawk['max_rate'])
        self.wind = Wind(wind_params, normal)
        self.ground = ground          # None, or dict for the standalone penalty ground (tests only)
        self.px, self.py, self.pz = float(x), float(y), float(z)
        self.vx = self.vy = self.vz = 0.0
        self.qw, self.qx, self.qy, self.qz = math.cos(heading / 2.0), 0.0, 0.0, math.sin(heading / 2.0)
        self.wx = self.wy = self.wz = 0.0
        self.ax = self.ay = self.az = 0.0
        self.f = [0.0, 0.0, 0.0, 0.0]
        self.ix = self.iy = self.iz = 0.0   # rate-loop integrals [rad/s^2]
        self._dt = -1.0
        self._beta = 1.0

    @property
    def max_total_thrust(self):
        """Total thrust with all four motors at maximum [N]."""
        return 4.0 * self.f_max

    def thrust(self):
        """Current total rotor thrust [N]."""
        f = self.f
        return f[0] + f[1] + f[2] + f[3]

    def rotation(self):
        """Body -> world rotation, row-major 9-tuple."""
        return quat_to_rot(self.qw, self.qx, self.qy, self.qz)

    def reset_rate_integral(self):
        self.ix = self.iy = self.iz = 0.0

    def step(self, t, dt, thrust_cmd, wcx, wcy, wcz, mode, integrate, fx, fy, fz, tx, ty, tz, me,
             contact):
        """Advance the airframe by ``dt`` [s] from sim time ``t`` [s].

        :param thrust_cmd: total thrust command [N] (ignored unless ``mode == MOTORS_ACTIVE``)
        :param wcx, wcy, wcz: body-rate command [rad/s]
        :param mode: MOTORS_OFF (crashed/disarmed), MOTORS_IDLE (armed, landed) or MOTORS_ACTIVE
        :param integrate: run the rate-loop integrator (False on the ground)
        :param fx, fy, fz: external force, world [N]; :param tx, ty, tz: external torque, body [N m]
        :param me: extra rigidly attached mass [kg]; :param contact: the environment models contact
        """
        if dt != self._dt:
            self._dt = dt
            self._beta = 1.0 - math.exp(-dt / self.tau_m) if self.tau_m > 0.0 else 1.0
        Jx, Jy, Jz = self.J
        if me > 0.0:
            Jx += me * self.extra_arm2
            Jy += me * self.extra_arm2
        wx, wy, wz = self.wx, self.wy, self.wz
        f = self.f
        f_max = self.f_max
        if mode == MOTORS_ACTIVE:
            # --- PixHawk rate loop: angular-acceleration command -> torque command
            mr = self.max_rate
            wcx = mr[0] if wcx > mr[0] else (-mr[0] if wcx < -mr[0] else wcx)
            wcy = mr[1] if wcy > mr[1] else (-mr[1] if wcy < -mr[1] else wcy)
            wcz = mr[2] if wcz > mr[2] else (-mr[2] if wcz < -mr[2] else wcz)
            ex, ey, ez = wcx - wx, wcy - wy, wcz - wz
            kp, ki = self.kp_r, self.ki_r
            if integrate:
                il = self.il_r
                ix = self.ix + ki[0] * ex * dt
                iy = self.iy + ki[1] * ey * dt
                iz = self.iz + ki[2] * ez * dt
                self.ix = il[0] if ix > il[0] else (-il[0] if ix < -il[0] else ix)
                self.iy = il[1] if iy > il[1] else (-il[1] if iy < -il[1] else iy)
                self.iz = il[2] if iz > il[2] else (-il[2] if iz < -il[2] else iz)
            # torque = nominal inertia x angular-acceleration command (the PixHawk does not know
            # about a carried brick, so its rate bandwidth drops with one, as on the real UAV)
            Jn = self.J
            qa = 0.25 / self.arm
            r = Jn[0] * (kp[0] * ex + self.ix) * qa
            p = Jn[1] * (kp[1] * ey + self.iy) * qa
            y = Jn[2] * (kp[2] * ez + self.iz) * (0.25 / self.km)
            # --- mixer: roll/pitch first (scaled into the motor range), then yaw in the headroom
            f_min = self.f_idle
            tq = 0.25 * (thrust_cmd if thrust_cmd > 4.0 * f_min else 4.0 * f_min)
            g1, g2, g3, g4 = tq - r - p, tq + r + p, tq + r - p, tq - r + p
            hi = max(g1, g2, g3, g4)
            lo = min(g1, g2, g3, g4)
            span = f_max - f_min
            if hi - lo > span:
                k = span / (hi - lo)
                r *= k
                p *= k
                g1, g2, g3, g4 = tq - r - p, tq + r + p, tq + r - p, tq - r + p
                hi = max(g1, g2, g3, g4)
                lo = min(g1, g2, g3, g4)
            if hi > f_max:                   # keep attitude authority: lower the collective
                s = hi - f_max
                g1 -= s; g2 -= s; g3 -= s; g4 -= s
                hi -= s; lo -= s
            room = min(f_max - hi, lo - f_min)
            if room < 0.0:
                room = 0.0
            y = room if y > room else (-room if y < -room else y)
            c1, c2, c3, c4 = g1 + y, g2 + y, g3 - y, g4 - y
            c1 = f_min if c1 < f_min else c1
            c2 = f_min if c2 < f_min else c2
            c3 = f_min if c3 < f_min else c3
            c4 = f_min if c4 < f_min else c4
        elif mode == MOTORS_IDLE:
            c1 = c2 = c3 = c4 = self.f_idle
        else:
            c1 = c2 = c3 = c4 = 0.0
        # --- motors: first-order thrust lag (exact discretisation)
        b = self._beta
        f1 = f[0] + (c1 - f[0]) * b
        f2 = f[1] + (c2 - f[1]) * b
        f3 = f[2] + (c3 - f[2]) * b
        f4 = f[3] + (c4 - f[3]) * b
        f[0], f[1], f[2], f[3] = f1, f2, f3, f4
        T = f1 + f2 + f3 + f4
        a = self.arm
        tx += a * (-f1 + f2 + f3 - f4)
        ty += a * (-f1 + f2 - f3 + f4)
        tz += self.km * (f1 + f2 - f3 - f4)
        qw, qx, qy, qz = self.qw, self.qx, self.qy, self.qz
        # body z axis in the world
        zbx = 2.0 * (qx * qz + qw * qy)
        zby = 2.0 * (qy * qz - qw * qx)
        zbz = 1.0 - 2.0 * (qx * qx + qy * qy)
        # --- standalone ground (unit tests without the environment only)
        if self.ground is not None and not contact:
            gf = self._ground_wrench(qw, qx, qy, qz)
            if gf is not None:
                fx += gf[0]; fy += gf[1]; fz += gf[2]
                tx += gf[3]; ty += gf[4]; tz += gf[5]
        # --- drag on the air-relative velocity
        wnd = self.wind.update(t)
        rx, ry, rz = self.vx - wnd[0], self.vy - wnd[1], self.vz - wnd[2]
        sp = math.sqrt(rx * rx + ry * ry + rz * rz) * self.c2
        cx, cy, cz = self.c1
        fx -= (cx + sp) * rx
        fy -= (cy + sp) * ry
        fz -= (cz + sp) * rz
        # --- translation
        m = self.mass
        inv = 1.0 / (m + me)
        ax = (T * zbx + fx) * inv
        ay = (T * zby + fy) * inv
        az = (T * zbz + fz - m * self.g) * inv
        self.ax, self.ay, self.az = ax, ay, az
        vx = self.vx + ax * dt
        vy = self.vy + ay * dt
        vz = self.vz + az * dt
        self.vx, self.vy, self.vz = vx, vy, vz
        self.px += vx * dt
        self.py += vy * dt
        self.pz += vz * dt
        # --- rotation: J w' = tau - w x (J w), J diagonal (body frame)
        wx += (tx - (wy * Jz * wz - wz * Jy * wy)) / Jx * dt
        wy += (ty - (wz * Jx * wx - wx * Jz * wz)) / Jy * dt
        wz += (tz - (wx * Jy * wy - wy * Jx * wx)) / Jz * dt
        self.wx, self.wy, self.wz = wx, wy, wz
        n = math.sqrt(wx * wx + wy * wy + wz * wz)
        if n > 1e-12:
            h = 0.5 * n * dt
            s = math.sin(h) / n
            dw, dx, dy, dz = math.cos(h), wx * s, wy * s, wz * s
            qw, qx, qy, qz = (qw * dw - qx * dx - qy * dy - qz * dz,
                              qw * dx + qx * dw + qy * dz - qz * dy,
                              qw * dy - qx * dz + qy * dw + qz * dx,
                              qw * dz + qx * dy - qy * dx + qz * dw)
            k = 1.0 / math.sqrt(qw * qw + qx * qx + qy * qy + qz * qz)
            self.qw, self.qx, self.qy, self.qz = qw * k, qx * k, qy * k, qz * k

    def _ground_wrench(self, qw, qx, qy, qz):
        """Penalty contact of the feet with the plane z = ground_z (standalone fallback only).

        Normal: spring-damper on the penetration; tangential: stick-slip spring (stiffness = the
        ``friction_stiffness``) to an anchor point + viscous term, capped by Coulomb friction.
        Returns (fx, fy, fz [N] world, tx, ty, tz [N m] body) or None when no foot touches.
        """
        gd = self.ground
        gz = gd['z']
        if self.pz - gd['reach'] > gz:
            return None
        R = quat_to_rot(qw, qx, qy, qz)
        # world angular velocity
        wx, wy, wz = self.wx, self.wy, self.wz
        owx = R[0] * wx + R[1] * wy + R[2] * wz
        owy = R[3] * wx + R[4] * wy + R[5] * wz
        owz = R[6] * wx + R[7] * wy + R[8] * wz
        k, c, mu, ct, kt = gd['k'], gd['c'], gd['mu'], gd['ct'], gd['kt']
        Fx = Fy = Fz = Tx = Ty = Tz = 0.0
        hit = False
        anchors = gd.setdefault('anchors', [None] * len(gd['feet']))
        for i, (bx, by, bz) in enumerate(gd['feet']):
            rx = R[0] * bx + R[1] * by + R[2] * bz
            ry = R[3] * bx + R[4] * by + R[5] * bz
            rz = R[6] * bx + R[7] * by + R[8] * bz
            d = gz - (self.pz + rz)
            if d <= 0.0:
                anchors[i] = None
                continue
            hit = True
            vfx = self.vx + owy * rz - owz * ry
            vfy = self.vy + owz * rx - owx * rz
            vfz = self.vz + owx * ry - owy * rx
            N = k * d - c * vfz
            if N <= 0.0:
                anchors[i] = None
                continue
            fpx, fpy = self.px + rx, self.py + ry
            an = anchors[i]
            if an is None:
                an = anchors[i] = (fpx, fpy)
            tfx = -kt * (fpx - an[0]) - ct * vfx
            tfy = -kt * (fpy - an[1]) - ct * vfy
            tn = math.hypot(tfx, tfy)
            if tn > mu * N:                      # slip: cap and drag the anchor along
                tfx *= mu * N / tn
                tfy *= mu * N / tn
                anchors[i] = (fpx + tfx / kt, fpy + tfy / kt) if kt > 0.0 else None
            Fx += tfx; Fy += tfy; Fz += N
            # torque r x F in the world, rotated into the body below
            Tx += ry * N - rz * tfy
            Ty += rz * tfx - rx * N
            Tz += rx * tfy - ry * tfx
        if not hit:
            return None
        return (Fx, Fy, Fz,
                R[0] * Tx + R[3] * Ty + R[6] * Tz,
                R[1] * Tx + R[4] * Ty + R[7] * Tz,
                R[2] * Tx + R[5] * Ty + R[8] * Tz)
