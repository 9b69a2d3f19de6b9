"""Reference generation under dynamic constraints: the MPC-tracker stand-in (ROS-free).

Turns a goal (``goto``), a time-sampled trajectory, a take-off or a landing into a smooth
position / velocity / acceleration / heading reference for the SE(3) controller, at the control
rate, in the active estimator's frame.  It is a nonlinear tracking filter, not an MPC: the desired
speed toward the goal is ``min(v_max, k_p d, sqrt(2 b a_max d))`` (linear near the goal, time-
optimal braking with a margin ``b`` for the jerk limit farther away), the acceleration follows
``k_v (v_des - v)`` with feed-forward, and acceleration and jerk are limited.  The horizontal
limits bound the NORM of the horizontal vector; vertical limits are per direction (ascending /
descending); heading rate and acceleration are limited too.  Everything is plain Python floats.
"""
import math

from .attitude import wrap

MODE_GOAL, MODE_TRAJECTORY, MODE_TAKEOFF, MODE_LANDING = 'goal', 'trajectory', 'takeoff', 'landing'


class Constraints:
    """One named constraint set (see control.yaml ``constraints.sets``) as float attributes."""
    __slots__ = ('name', 'h_speed', 'h_acc', 'h_jerk', 'up_speed', 'up_acc', 'down_speed', 'down_acc',
                 'v_jerk', 'hd_speed', 'hd_acc')

    def __init__(self, name, d):
        self.name = name
        self.h_speed = float(d['horizontal_speed'])
        self.h_acc = float(d['horizontal_acceleration'])
        self.h_jerk = float(d['horizontal_jerk'])
        self.up_speed = float(d['ascending_speed'])
        self.up_acc = float(d['ascending_acceleration'])
        self.down_speed = float(d['descending_speed'])
        self.down_acc = float(d['descending_acceleration'])
        self.v_jerk = float(d['vertical_jerk'])
        self.hd_speed = float(d['heading_speed'])
        self.hd_acc = float(d['heading_acceleration'])


def _clip_norm2(x, y, lim):
    n = math.sqrt(x * x + y * y)
    if n > lim:
        k = lim / n
        return x * k, y * k
    return x, y


class Tracker:
    """Reference state ``p, v, a`` (lists of 3 floats, estimator frame [m, m/s, m/s^2]),
    ``heading`` [rad] and ``heading_rate`` [rad/s], advanced by :meth:`update`."""

    def __init__(self, tracker, landoff, sets, default):
        self.kp = float(tracker['position_gain'])
        self.kv = float(tracker['velocity_gain'])
        self.bf = float(tracker['braking_fraction'])
        self.kh = float(tracker['heading_gain'])
        self.tol = float(tracker['goal_tolerance'])
        self.sets = {name: Constraints(name, d) for name, d in sets.items()}
        self.c = self.sets[default]
        self.lo = landoff
        self.reset((0.0, 0.0, 0.0), 0.0)

    # ------------------------------------------------------------------ commands
    def reset(self, p, heading):
        """Reference at rest at ``p`` [m] with ``heading`` [rad]; goal = that point."""
        self.p = [float(p[0]), float(p[1]), float(p[2])]
        self.v = [0.0, 0.0, 0.0]
        self.a = [0.0, 0.0, 0.0]
        self.j = [0.0, 0.0, 0.0]        # jerk of the reference [m/s^3] (for jerk feed-forward)
        self.heading = wrap(float(heading))
        self.heading_rate = 0.0
        self.mode = MODE_GOAL
        self.goal = list(self.p)
        self.goal_heading = self.heading
        self.traj = None
        self._cap = math.inf

    def set_constraints(self, name):
        self.c = self.sets[name]

    def set_goal(self, p, heading):
        """Fly to ``p`` [m] and turn to ``heading`` [rad] under the active constraints."""
        self.mode = MODE_GOAL
        self.traj = None
        self.goal = [float(p[0]), float(p[1]), float(p[2])]
        self.goal_heading = wrap(float(heading))

    def set_heading(self, heading):
        self.goal_heading = wrap(float(heading))

    def set_trajectory(self, t0, dt, xs, ys, zs, hs):
        """Follow samples ``(xs[k], ys[k], zs[k], hs[k])`` taken at ``t0 + k dt`` [s]."""
        self.mode = MODE_TRAJECTORY
        self.traj = (float(t0), float(dt), list(xs), list(ys), list(zs), list(hs))
        self._cum_lengths()
        self.goal = [xs[-1], ys[-1], zs[-1]]
        self.goal_heading = wrap(hs[-1])

    def hover(self):
        """Stop as soon as the limits allow: the goal becomes the braking point."""
        c, b = self.c, self.bf
        vx, vy, vz = self.v
        s = math.sqrt(vx * vx + vy * vy) / (2.0 * b * c.h_acc)
        sz = abs(vz) / (2.0 * b * (c.down_acc if vz > 0.0 else c.up_acc))
        hd = abs(self.heading_rate) / (2.0 * c.hd_acc)
        self.set_goal((self.p[0] + vx * s, self.p[1] + vy * s, self.p[2] + vz * sz),
                      self.heading + self.heading_rate * hd)

    def start_takeoff(self, z_goal):
        """Climb to ``z_goal`` [m] with the take-off speed and acceleration, holding x, y."""
        self.set_goal((self.p[0], self.p[1], z_goal), self.heading)
        self.mode = MODE_TAKEOFF

    def start_landing(self, speed, acc):
        """Descend at ``speed`` [m/s] (reached with ``acc`` [m/s^2]) until told otherwise."""
        self.set_goal(self.p, self.heading)
        self.mode = MODE_LANDING
        self._land = (float(speed), float(acc))

    def transform(self, dyaw, ox, oy, oz, nx, ny, nz):
        """Re-express everything in a new frame: ``x' = Rz(dyaw) (x - o) + n`` for positions,
        ``Rz(dyaw)`` for velocities/accelerations, ``heading' = heading + dyaw``."""
        c, s = math.cos(dyaw), math.sin(dyaw)

        def tp(x, y, z):
            dx, dy = x - ox, y - oy
            return c * dx - s * dy + nx, s * dx + c * dy + ny, z - oz + nz

        self.p = list(tp(*self.p))
        self.goal = list(tp(*self.goal))
        for vec in (self.v, self.a, self.j):
            vec[0], vec[1] = c * vec[0] - s * vec[1], s * vec[0] + c * vec[1]
        self.heading = wrap(self.heading + dyaw)
        self.goal_heading = wrap(self.goal_heading + dyaw)
        if self.traj is not None:
            t0, dt, xs, ys, zs, hs = self.traj
            pts = [tp(x, y, z) for x, y, z in zip(xs, ys, zs)]
            self.traj = (t0, dt, [q[0] for q in pts], [q[1] for q in pts], [q[2] for q in pts],
                         [wrap(h + dyaw) for h in hs])

    def _cum_lengths(self):
        """Path length [m] from each sample to the end (for braking before the trajectory ends)."""
        _, _, xs, ys, zs, _ = self.traj
        n = len(xs)
        rem = [0.0] * n
        for k in range(n - 2, -1, -1):
            rem[k] = rem[k + 1] + math.sqrt((xs[k + 1] - xs[k]) ** 2 + (ys[k + 1] - ys[k]) ** 2
                                            + (zs[k + 1] - zs[k]) ** 2)
        self._rem = rem

    # ------------------------------------------------------------------ queries
    def has_goal(self, t):
        """True while the reference is still moving toward its goal / along its trajectory."""
        if self.mode in (MODE_TAKEOFF, MODE_LANDING):
            return True
        if self.traj is not None and t < self.traj[0] + self.traj[1] * (len(self.traj[2]) - 1):
            return True
        p, g, v, tol = self.p, self.goal, self.v, self.tol
        return (abs(p[0] - g[0]) > tol or abs(p[1] - g[1]) > tol or abs(p[2] - g[2]) > tol
                or abs(v[0]) + abs(v[1]) + abs(v[2]) > tol
                or abs(wrap(self.goal_heading - self.heading)) > 0.01)

    # ------------------------------------------------------------------ update
    def _sample(self, t):
        """Goal point, feed-forward velocity/acceleration, heading (rate) of the trajectory at t
        and the path length [m] left after the goal point."""
        t0, dt, xs, ys, zs, hs = self.traj
        n = len(xs)
        s = (t - t0) / dt
        if s <= 0.0:
            return (xs[0], ys[0], zs[0]), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), hs[0], 0.0, self._rem[0]
        k = int(s)
        if k >= n - 1:
            return (xs[-1], ys[-1], zs[-1]), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), hs[-1], 0.0, 0.0
        fr = s - k
        rem = self._rem[k + 1] + (1.0 - fr) * (self._rem[k] - self._rem[k + 1])
        g = (xs[k] + fr * (xs[k + 1] - xs[k]), ys[k] + fr * (ys[k + 1] - ys[k]),
             zs[k] + fr * (zs[k + 1] - zs[k]))
        vff = ((xs[k + 1] - xs[k]) / dt, (ys[k + 1] - ys[k]) / dt, (zs[k + 1] - zs[k]) / dt)

        def acc(j):
            if j <= 0 or j >= n - 1:
                return (0.0, 0.0, 0.0)
            q = 1.0 / (dt * dt)
            return ((xs[j + 1] - 2 * xs[j] + xs[j - 1]) * q, (ys[j + 1] - 2 * ys[j] + ys[j - 1]) * q,
                    (zs[j + 1] - 2 * zs[j] + zs[j - 1]) * q)
        a0, a1 = acc(k), acc(k + 1)
        aff = tuple(a0[i] + fr * (a1[i] - a0[i]) for i in range(3))
        dh = wrap(hs[k + 1] - hs[k])
        return g, vff, aff, wrap(hs[k] + fr * dh), dh / dt, rem

    def update(self, t, dt, z_est):
        """Advance the reference by ``dt`` [s] at sim time ``t`` [s].

        :param z_est: current estimated z [m] (take-off/landing references stay near it)
        """
        c, kp, kv, bf = self.c, self.kp, self.kv, self.bf
        p, v, a = self.p, self.v, self.a
        hff = 0.0
        if self.mode == MODE_TRAJECTORY:
            g, vff, aff, gh, hff, rem = self._sample(t)
            self.goal_heading = gh
            # brake before the end of the trajectory, as an MPC seeing the end in its horizon would
            if rem < 50.0:
                rem += math.sqrt((g[0] - p[0]) ** 2 + (g[1] - p[1]) ** 2 + (g[2] - p[2]) ** 2)
                vend = math.sqrt(2.0 * bf * min(c.h_acc, c.up_acc, c.down_acc) * rem)
                nff = math.sqrt(vff[0] ** 2 + vff[1] ** 2 + vff[2] ** 2)
                if nff > vend:
                    k = vend / nff
                    vff = (vff[0] * k, vff[1] * k, vff[2] * k)
                    aff = (0.0, 0.0, 0.0)
        else:
            g, vff, aff = self.goal, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
        # ---------------- horizontal
        ex, ey = g[0] - p[0], g[1] - p[1]
        d = math.sqrt(ex * ex + ey * ey)
        vdx, vdy = vff[0], vff[1]
        if d > 1e-9:
            sp = kp * d
            sb = math.sqrt(2.0 * bf * c.h_acc * d)
            if sb < sp:
                sp = sb
            if sp > c.h_speed:
                sp = c.h_speed
            vdx += ex / d * sp
            vdy += ey / d * sp
        vdx, vdy = _clip_norm2(vdx, vdy, c.h_speed)
        dvx, dvy = vdx - v[0], vdy - v[1]
        # feedback acceleration, also bounded so that the jerk limit can take it back to zero
        # by the time the velocity error is gone (no overshoot of the speed limit)
        fb_lim = math.sqrt(2.0 * c.h_jerk * math.sqrt(dvx * dvx + dvy * dvy))
        fbx, fby = _clip_norm2(kv * dvx, kv * dvy, fb_lim)
        adx, ady = _clip_norm2(aff[0] + fbx, aff[1] + fby, c.h_acc)
        jx, jy = _clip_norm2(adx - a[0], ady - a[1], c.h_jerk * dt)
        a[0] += jx
        a[1] += jy
        self.j[0], self.j[1] = jx / dt, jy / dt
        v0 = math.sqrt(v[0] * v[0] + v[1] * v[1])
        v[0] += a[0] * dt
        v[1] += a[1] * dt
        v1 = math.sqrt(v[0] * v[0] + v[1] * v[1])
        if v1 > c.h_speed and v1 > v0:         # never speed up beyond the limit
            k = max(c.h_speed, v0) / v1
            v[0] *= k
            v[1] *= k
        p[0] += v[0] * dt
        p[1] += v[1] * dt
        # ---------------- vertical
        mode = self.mode
        if mode == MODE_LANDING:
            spd, acc = self._land
            vdz, a_up, a_dn = -spd, acc, acc
            up_s, dn_s = spd, spd
            adz = kv * (vdz - v[2])
        else:
            if mode == MODE_TAKEOFF:
                up_s, dn_s = self.lo['takeoff_speed'], c.down_speed
                a_up = a_dn = self.lo['takeoff_acceleration']
            else:
                up_s, dn_s, a_up, a_dn = c.up_speed, c.down_speed, c.up_acc, c.down_acc
            e = g[2] - p[2]
            ae = abs(e)
            sp = kp * ae
            sb = math.sqrt(2.0 * bf * (a_dn if e > 0.0 else a_up) * ae)
            if sb < sp:
                sp = sb
            vm = up_s if e > 0.0 else dn_s
            if sp > vm:
                sp = vm
            vdz = vff[2] + (sp if e > 0.0 else -sp)
            vdz = up_s if vdz > up_s else (-dn_s if vdz < -dn_s else vdz)
            adz = aff[2] + kv * (vdz - v[2])
        dv = vdz - v[2]
        jc = math.sqrt(2.0 * c.v_jerk * abs(dv))
        if abs(adz - aff[2]) > jc and mode != MODE_LANDING:
            adz = aff[2] + (jc if adz > aff[2] else -jc)
        adz = a_up if adz > a_up else (-a_dn if adz < -a_dn else adz)
        jz = adz - a[2]
        jl = c.v_jerk * dt
        jz = jl if jz > jl else (-jl if jz < -jl else jz)
        a[2] += jz
        self.j[2] = jz / dt
        vz0 = v[2]
        v[2] += a[2] * dt
        if v[2] > up_s and v[2] > vz0:
            v[2] = max(up_s, vz0)
        elif v[2] < -dn_s and v[2] < vz0:
            v[2] = min(-dn_s, vz0)
        p[2] += v[2] * dt
        if mode == MODE_TAKEOFF:
            cap = z_est + self.lo['max_position_difference']
            if p[2] > cap:
                p[2] = cap
                if v[2] > 0.0:
                    v[2] = 0.0
                a[2] = self.j[2] = 0.0
        elif mode == MODE_LANDING:
            floor = z_est - self.lo['landing_reference_depth']
            if p[2] < floor:
                p[2] = floor
                v[2] = 0.0
                a[2] = self.j[2] = 0.0
        # snap onto a reached goal so the reference does not creep forever
        if self.traj is None and d < 1e-4 and abs(g[2] - p[2]) < 1e-4 and mode == MODE_GOAL \
                and abs(v[0]) + abs(v[1]) + abs(v[2]) < 1e-3:
            p[0], p[1], p[2] = g
            v[0] = v[1] = v[2] = 0.0
            a[0] = a[1] = a[2] = 0.0
            self.j[0] = self.j[1] = self.j[2] = 0.0
        # ---------------- heading
        eh = wrap(self.goal_heading - self.heading)
        rd = hff + self.kh * eh
        sb = math.sqrt(2.0 * c.hd_acc * abs(eh)) * 0.7     # braking profile, 30 % margin
        lim = c.hd_speed if c.hd_speed < sb + abs(hff) else sb + abs(hff)
        rd = lim if rd > lim else (-lim if rd < -lim else rd)
        dr = rd - self.heading_rate
        al = c.hd_acc * dt
        self.heading_rate += al if dr > al else (-al if dr < -al else dr)
        self.heading = wrap(self.heading + self.heading_rate * dt)
