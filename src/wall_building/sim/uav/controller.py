"""SE(3) geometric tracking controller with the MRS-style mass estimator (ROS-free).

Stand-in for the MRS UAV System's Se3Controller (paper Sec. 3.3, [6]): it flies on the ESTIMATED
state (in the active estimator's frame) and outputs what the MRS UAV System sends to the PixHawk:
a total thrust [N] and a body-rate command [rad/s] (paper Sec. 3.1).

Mass estimator (paper Sec. 6.3): the integral of the vertical position error IS the estimate of
the mass the controller lifts, ``m_est = nominal + dm``, ``d(dm)/dt = km * (z_ref - z)``, bounded by
``km_limit``; it rises when a brick is attached and drops when the UAV's weight goes to the ground
or a brick through the gripper.  ``m_est`` scales the feed-forward and the feedback gains (the
position gains are accelerations per error), as in the MRS UAV System.
"""
import math

from .attitude import attitude_rate_command, desired_rotation, heading_of, wrap


class Se3Controller:
    """Position/velocity/acceleration reference + heading -> thrust + body rates.

    :param se3: the ``se3`` section of control.yaml
    :param mass_est: the ``mass_estimator`` section
    :param nominal_mass: [kg]; :param g: [m/s^2]; :param max_thrust: all motors at full [N]
    """

    def __init__(self, se3, mass_est, nominal_mass, g, max_thrust):
        self.kp = float(se3['kp_horizontal'])
        self.kv = float(se3['kv_horizontal'])
        self.ka = float(se3['ka_horizontal'])
        self.lead = float(se3['jerk_feedforward_lead'])
        self.kpz = float(se3['kp_vertical'])
        self.kvz = float(se3['kv_vertical'])
        self.kaz = float(se3['ka_vertical'])
        self.kq = float(se3['kq_roll_pitch'])
        self.kqz = float(se3['kq_yaw'])
        self.kiw = float(se3['kiw'])
        self.kiw_lim = float(se3['kiw_limit'])
        self.tan_tilt = math.tan(float(se3['max_tilt']))
        self.t_max = float(se3['thrust_saturation']) * float(max_thrust)
        self.km = float(mass_est['km'])
        self.km_lim = float(mass_est['km_limit'])
        self.nominal_mass = float(nominal_mass)
        self.g = float(g)
        self.reset()

    def reset(self):
        """Zero the integrators (mass difference and world integral) and the outputs."""
        self.dm = 0.0                  # [kg] mass estimate - nominal mass
        self.iwx = self.iwy = 0.0      # [m/s^2] world-frame horizontal integral
        self.thrust = 0.0              # [N] last thrust command
        self.rate_cmd = (0.0, 0.0, 0.0)
        self.pos_error = (0.0, 0.0, 0.0)   # reference - estimate [m], estimator frame
        self.tilt_error = 0.0          # [rad] angle between desired and estimated body z
        self.heading_error = 0.0       # [rad] reference - estimated heading
        self.saturated = False

    @property
    def mass_estimate(self):
        """Mass the controller currently lifts [kg] (nominal + vertical integral)."""
        return self.nominal_mass + self.dm

    def rotate_integrals(self, dyaw):
        """Re-express the world-frame integral after an estimator switch rotating the frame by dyaw."""
        c, s = math.cos(dyaw), math.sin(dyaw)
        self.iwx, self.iwy = c * self.iwx - s * self.iwy, s * self.iwx + c * self.iwy

    def update(self, dt, p, v, R, rp, rv, ra, rj, heading, heading_rate, integrate, thrust_cap):
        """One control step of length ``dt`` [s].

        :param p, v: estimated position [m] / velocity [m/s] (3-tuples, estimator frame)
        :param R: estimated rotation body -> estimator frame (row-major 9-tuple)
        :param rp, rv, ra, rj: reference position, velocity, acceleration, jerk (3-tuples); the
            acceleration feed-forward is led by ``jerk * jerk_feedforward_lead`` to compensate the
            attitude lag (the role of the MRS jerk feed-forward)
        :param heading: reference heading [rad]; :param heading_rate: its rate [rad/s]
        :param integrate: run the integrators (False during the take-off spool-up)
        :param thrust_cap: [N] upper bound on the thrust (spool-up ramp), ``inf`` otherwise
        :return: (thrust [N], (wx, wy, wz) body-rate command [rad/s])
        """
        ex, ey, ez = rp[0] - p[0], rp[1] - p[1], rp[2] - p[2]
        evx, evy, evz = rv[0] - v[0], rv[1] - v[1], rv[2] - v[2]
        if integrate:
            kiw, lim = self.kiw * dt, self.kiw_lim
            ix = self.iwx + kiw * ex
            iy = self.iwy + kiw * ey
            self.iwx = lim if ix > lim else (-lim if ix < -lim else ix)
            self.iwy = lim if iy > lim else (-lim if iy < -lim else iy)
            if not (self.saturated and ez > 0.0):          # anti-windup at full thrust
                dm = self.dm + self.km * ez * dt
                lim = self.km_lim
                self.dm = lim if dm > lim else (-lim if dm < -lim else dm)
        m = self.nominal_mass + self.dm
        ld = self.lead
        fx = m * (self.kp * ex + self.kv * evx + self.ka * (ra[0] + ld * rj[0]) + self.iwx)
        fy = m * (self.kp * ey + self.kv * evy + self.ka * (ra[1] + ld * rj[1]) + self.iwy)
        fz = m * (self.kpz * ez + self.kvz * evz + self.kaz * (ra[2] + ld * rj[2]) + self.g)
        fmin = 0.05 * m * self.g
        if fz < fmin:
            fz = fmin
        h = math.sqrt(fx * fx + fy * fy)
        hmax = fz * self.tan_tilt
        if h > hmax:
            k = hmax / h
            fx *= k
            fy *= k
        Rd, zd = desired_rotation(fx, fy, fz, heading)
        T = fx * R[2] + fy * R[5] + fz * R[8]          # projection on the current body z
        tmax = self.t_max if self.t_max < thrust_cap else thrust_cap
        self.saturated = T >= tmax
        T = 0.0 if T < 0.0 else (tmax if T > tmax else T)
        w = attitude_rate_command(Rd, R, self.kq, self.kqz, heading_rate)
        self.thrust = T
        self.rate_cmd = w
        self.pos_error = (ex, ey, ez)
        c = zd[0] * R[2] + zd[1] * R[5] + zd[2] * R[8]
        self.tilt_error = math.acos(1.0 if c > 1.0 else (-1.0 if c < -1.0 else c))
        self.heading_error = wrap(heading - heading_of(R))
        return T, w
