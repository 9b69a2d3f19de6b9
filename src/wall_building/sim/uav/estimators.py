"""State estimators the controller flies on: GPS, OPTFLOW and BRICK (paper Sec. 3.2) (ROS-free).

Every estimator gives the UAV pose in its own frame: position [m], velocity [m/s] and heading
[rad]; tilt and body rates come from the PixHawk and are shared.  Each is modelled as the MRS
IMU-driven filter it stands for: prediction with the true motion (the IMU), correction toward its
measurement by a critically damped second-order complementary filter (position correction
``2/tau``, velocity correction ``1/tau^2`` on the innovation, as a KF with an accelerometer input
behaves), so the estimate is smooth and a 10 Hz fix does not make the velocity estimate jump.
All three run in parallel at the control rate (GPS fixes at 5-10 Hz are fused at the control
rate); only the active one is flown on.

* GPS: frame = world + drift.  Measurement error per horizontal axis = an EXACTLY discretised
  first-order Gauss-Markov drift (``x_{k+1} = a x_k + sqrt(1 - a^2) sigma w``, ``a = exp(-dt/tau)``,
  sigma 0.7 m, tau 300 s: within the NEO-M8N 2.5 m CEP) + white noise per fix (10 Hz fixes).
  Vertical: barometer + Garmin fused height (the MRS altitude estimator) as a smaller Gauss-Markov
  drift + white noise, relative to the world ground plane (Garmin jumps over walls are assumed
  rejected).  Heading: compass drift (small Gauss-Markov).
* OPTFLOW: horizontal position = integral of the true velocity + a Gauss-Markov velocity bias + a
  per-run scale error (Garmin height error) + white velocity noise: a slow random-walk-like drift.
  Starts coincident with GPS; height and heading shared with GPS.
* BRICK: the UAV pose in a brick's frame, from ``feed(t, position, heading)`` (visual servoing,
  paper Sec. 6.2).  Between measurements it is predicted with the IMU (true displacement rotated
  into the brick frame); each measurement is fused through the same filter.  Unhealthy when
  no measurement came for ``timeout`` s (the caller then falls back).
"""
import math

from .noise import GaussMarkov

GPS, OPTFLOW, BRICK = 'GPS', 'OPTFLOW', 'BRICK'
NAMES = (GPS, OPTFLOW, BRICK)


def _lp_gain(dt, tau):
    return 1.0 if tau <= 0.0 else 1.0 - math.exp(-dt / tau)


class EstimatorBank:
    """All three estimators of one UAV.

    :param p: the ``estimation`` section of control.yaml
    :param normal_gps, normal_of: :class:`~.noise.NormalPool` streams (GPS, optic flow)
    :param truth: initial true (x, y, z, heading)
    """

    def __init__(self, p, normal_gps, normal_of, truth):
        g, o, b = p['gps'], p['optflow'], p['brick']
        self._ng, self._no = normal_gps, normal_of
        self.gps_period = 1.0 / float(g['rate'])
        self.gps_white = float(g['white_sigma'])
        self.gps_white_z = float(g['vertical_white_sigma'])
        self.gps_tau = float(g['fusion_time_constant'])
        self.drift = (GaussMarkov(g['drift_sigma'], g['drift_tau'], normal_gps),
                      GaussMarkov(g['drift_sigma'], g['drift_tau'], normal_gps),
                      GaussMarkov(g['vertical_drift_sigma'], g['vertical_drift_tau'], normal_gps))
        self.heading_drift = GaussMarkov(g['heading_sigma'], g['heading_tau'], normal_gps)
        self._t_gps = -math.inf
        self._meas = [0.0, 0.0, 0.0]       # latest GPS fix error [m]
        self._gps_fix(0.0)
        self.eps = list(self._meas)         # GPS estimate error (estimate - truth) [m]
        self.eps_v = [0.0, 0.0, 0.0]        # GPS velocity error [m/s] (filter state)
        # optic flow
        self.of_period = 1.0 / float(o['rate'])
        self.of_bias = (GaussMarkov(o['velocity_bias_sigma'], o['velocity_bias_tau'], normal_of),
                        GaussMarkov(o['velocity_bias_sigma'], o['velocity_bias_tau'], normal_of))
        self.of_scale = float(o['scale_error_sigma']) * normal_of()
        self.of_white = float(o['velocity_white_sigma'])
        self._of_w = [0.0, 0.0]
        self._t_of = -math.inf
        self.of_eps = [self.eps[0], self.eps[1]]   # OPTFLOW horizontal error [m]
        self.of_eps_v = [0.0, 0.0]
        # brick
        self.brick_timeout = float(b['timeout'])
        self.brick_tau = float(b['fusion_time_constant'])
        self.brick_tau_h = float(b['heading_time_constant'])
        self.brick_ok = False               # initialised by a measurement
        self.brick_t = -math.inf            # stamp of the last measurement [s]
        self.bp = [0.0, 0.0, 0.0]           # BRICK position estimate [m]
        self.bv = [0.0, 0.0, 0.0]
        self.bvc = [0.0, 0.0, 0.0]          # BRICK velocity correction (filter state) [m/s]
        self.bh = 0.0                       # BRICK heading estimate [rad]
        self._bm = None                     # (x, y, z, h, truth x, y, z, h) of the last measurement
        self._truth = self._bt = tuple(float(v) for v in truth)
        self._vel = (0.0, 0.0, 0.0)

    # ---------------------------------------------------------------- processes
    def _gps_fix(self, t):
        d = self.drift
        per = self.gps_period
        ng = self._ng
        self._meas[0] = d[0].step(per) + self.gps_white * ng()
        self._meas[1] = d[1].step(per) + self.gps_white * ng()
        self._meas[2] = d[2].step(per) + self.gps_white_z * ng()
        self.heading_drift.step(per)
        self._t_gps = t

    def update(self, t, dt, x, y, z, vx, vy, vz, heading):
        """Advance all estimators by ``dt`` [s] to sim time ``t`` given the truth (IMU stand-in)."""
        if t - self._t_gps >= self.gps_period - 1e-9:
            self._gps_fix(t)
        m, e, ev = self._meas, self.eps, self.eps_v
        w = 1.0 / self.gps_tau
        k1, k2 = 2.0 * w * dt, w * w * dt
        for i in (0, 1, 2):
            inn = m[i] - e[i]
            ev[i] += k2 * inn
            e[i] += ev[i] * dt + k1 * inn
        # optic flow
        if t - self._t_of >= self.of_period - 1e-9:
            per = self.of_period
            self._of_w[0] = self.of_white * self._no()
            self._of_w[1] = self.of_white * self._no()
            self.of_bias[0].step(per)
            self.of_bias[1].step(per)
            self._t_of = t
        s = self.of_scale
        ovx = self.of_bias[0].x + s * vx + self._of_w[0]
        ovy = self.of_bias[1].x + s * vy + self._of_w[1]
        self.of_eps[0] += ovx * dt
        self.of_eps[1] += ovy * dt
        self.of_eps_v[0], self.of_eps_v[1] = ovx, ovy
        # brick
        if self.brick_ok:
            tx, ty, tz, th = self._bt               # truth at the previous brick prediction
            yaw = self.bh - th              # brick frame yaw w.r.t. the world
            c, sn = math.cos(yaw), math.sin(yaw)
            dx, dy, dz = x - tx, y - ty, z - tz
            bp, bc = self.bp, self.bvc
            bp[0] += c * dx - sn * dy               # IMU prediction in the brick frame
            bp[1] += sn * dx + c * dy
            bp[2] += dz
            self.bh += heading - th
            mx, my, mz, mh, mtx, mty, mtz, mth = self._bm
            ddx, ddy = x - mtx, y - mty             # measurement propagated to now by the IMU
            inn = (mx + c * ddx - sn * ddy - bp[0], my + sn * ddx + c * ddy - bp[1],
                   mz + z - mtz - bp[2])
            if self.brick_tau > 0.0:
                w = 1.0 / self.brick_tau
                k1, k2 = min(1.0, 2.0 * w * dt), w * w * dt
                for i in (0, 1, 2):
                    bc[i] += k2 * inn[i]
                    bp[i] += bc[i] * dt + k1 * inn[i]
            else:
                for i in (0, 1, 2):
                    bp[i] += inn[i]
            self.bv[0] = c * vx - sn * vy + bc[0]
            self.bv[1] = sn * vx + c * vy + bc[1]
            self.bv[2] = vz + bc[2]
            mhp = mh + heading - mth
            self.bh = math.remainder(self.bh + math.remainder(mhp - self.bh, 2 * math.pi)
                                     * _lp_gain(dt, self.brick_tau_h), 2 * math.pi)
        self._truth = self._bt = (x, y, z, heading)
        self._vel = (vx, vy, vz)

    # ---------------------------------------------------------------- brick input
    def feed_brick(self, t, x, y, z, heading, truth=None):
        """A visual measurement of the UAV pose in the brick frame at sim time ``t`` [s];
        ``truth`` = the true (x, y, z, heading) at that moment (the IMU reference for propagating
        the measurement; default: the truth of the last update)."""
        tx, ty, tz, th = self._truth if truth is None else truth
        if not self.brick_ok or t - self.brick_t > self.brick_timeout:
            self.bp = [x, y, z]
            self.bv = [0.0, 0.0, 0.0]
            self.bvc = [0.0, 0.0, 0.0]
            self.bh = heading
            self.brick_ok = True
            self._bt = (tx, ty, tz, th)
        self._bm = (x, y, z, heading, tx, ty, tz, th)
        self.brick_t = t

    def brick_healthy(self, t):
        return self.brick_ok and t - self.brick_t <= self.brick_timeout

    # ---------------------------------------------------------------- outputs
    def pose(self, name):
        """Estimate in ``name``'s frame: ((x, y, z), (vx, vy, vz), heading) at the last update."""
        x, y, z, h = self._truth
        if name == BRICK:
            return tuple(self.bp), tuple(self.bv), self.bh
        e, ev = self.eps, self.eps_v
        hd = math.remainder(h + self.heading_drift.x, 2 * math.pi)
        vel = self._vel
        if name == GPS:
            return (x + e[0], y + e[1], z + e[2]), (vel[0] + ev[0], vel[1] + ev[1], vel[2] + ev[2]), hd
        oe, oev = self.of_eps, self.of_eps_v
        return (x + oe[0], y + oe[1], z + e[2]), (vel[0] + oev[0], vel[1] + oev[1], vel[2] + ev[2]), hd
