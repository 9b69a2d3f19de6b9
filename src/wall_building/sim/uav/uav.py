"""One simulated multirotor with an MRS-UAV-System-shaped interface (ROS-free).

:class:`UavSim` composes the airframe (:mod:`.dynamics`), the estimators (:mod:`.estimators`),
the reference tracker (:mod:`.tracker`), the SE(3) controller with its mass estimator
(:mod:`.controller`) and the on-board sensors (:mod:`.sensors`); its command API (take-off,
landing, goto, trajectories, estimator and constraint switching) is in :mod:`.commands`.

Timing: :meth:`UavSim.step` is called at the physics rate (``simulation.physics_dt``, 200 Hz) by
the world; estimators, tracker and controller run inside it at ``simulation.control_rate``
(100 Hz) on the ESTIMATED state; the PixHawk rate loop and the motors at every physics step.
Frames: world (x east, y north, z up); body FLU; references and estimates are in the active
estimator's frame (GPS ~ world + drift, OPTFLOW ~ world + drift, BRICK = a brick's frame).

What the caller (sim.world.World / the ROS node) must do:

* call :meth:`UavSim.step` once per physics step with the environment's Interaction and ray-cast
  (the Garmin ray is cast from inside step() at ``sensors.garmin.rate``);
* feed brick detections with :meth:`~.commands.UavCommands.feed_brick_measurement` (>= 2 Hz, or
  BRICK times out after ``estimation.brick.timeout`` and the UAV falls back to OPTFLOW);
* read outputs (``truth``, estimate(), diagnostics(), imu(), garmin(), ...) at any rate: they
  are cheap, computed from the state of the last step / control tick;
* call :meth:`UavSim.crash` when the environment decides the UAV is lost.
"""
import math

import numpy as np

from ..types import RigidState
from .attitude import rot_yaw_left, wrap
from .commands import UavCommands
from .controller import Se3Controller
from .dynamics import MOTORS_ACTIVE, MOTORS_IDLE, MOTORS_OFF, Airframe
from .estimators import BRICK, EstimatorBank
from .noise import NormalPool, child_generators
from .params import frame_mount, landing_feet, validate_uav_params
from .sensors import Battery, Garmin, Imu
from .tracker import MODE_TAKEOFF, Tracker

LANDED, TAKING_OFF, FLYING, LANDING, ELAND, CRASHED = (
    'LANDED', 'TAKING_OFF', 'FLYING', 'LANDING', 'ELAND', 'CRASHED')
STATES = (LANDED, TAKING_OFF, FLYING, LANDING, ELAND, CRASHED)


class UavSim(UavCommands):
    """One UAV: physics + MRS-like control stack + sensors.

    :param name: e.g. ``'uav1'`` (used in messages)
    :param params: merged dict of config/uav_dynamics.yaml + config/control.yaml
        (:func:`~.params.load_uav_params`); validated here, ValueError names a bad key
    :param frames: the dict of config/uav_frames.yaml (garmin mount, landing-gear feet)
    :param start: (x, y, heading) [m, m, rad] world; the UAV stands landed on its feet there
    :param safety_area: (N, 2) polygon [m] in the world frame (checked in the GPS frame, where the
        real arena borders were defined, paper Sec. 8.5); None = no area check
    :param rng: ``numpy.random.Generator``, the only source of randomness
    :param ground_z: [m] height of the ground the UAV starts on
    :param standalone_ground: override ``ground_fallback.standalone_ground`` (unit tests only)
    """

    def __init__(self, name, params, frames, start=(0.0, 0.0, 0.0), safety_area=None, rng=None,
                 ground_z=0.0, standalone_ground=None):
        validate_uav_params(params)
        if rng is None:
            raise ValueError('UavSim: rng (numpy.random.Generator) is required for determinism')
        st = [float(v) for v in start]
        if len(st) != 3 or not all(math.isfinite(v) for v in st):
            raise ValueError(f'UavSim: start {start!r} must be finite (x, y, heading)')
        self.name = str(name)
        self.params = params
        sim, dyn = params['simulation'], params['dynamics']
        self.g = float(dyn['gravity'])
        self.nominal_mass = float(dyn['mass'])
        self.safety = {k: float(v) for k, v in params['safety'].items()}
        self.landoff = {k: float(v) for k, v in params['landoff'].items()}
        self.armed = True                   # LANDED and armed = motors idle; disarmed = motors off
        self.max_traj_points = int(params['tracker']['max_trajectory_points'])
        self.max_traj_dt = float(params['tracker']['max_trajectory_dt'])
        self.safety_area = self._polygon(safety_area)
        gens = child_generators(rng, ('wind', 'gps', 'optflow', 'imu', 'garmin'))
        pools = {k: NormalPool(g) for k, g in gens.items()}
        feet = landing_feet(frames)
        self.gear_height = -min(f[2] for f in feet)        # 0.42 m: body origin above the feet
        gf = params['ground_fallback']
        use_ground = gf['standalone_ground'] if standalone_ground is None else bool(standalone_ground)
        ground = None
        if use_ground:
            reach = max(math.sqrt(f[0] ** 2 + f[1] ** 2 + f[2] ** 2) for f in feet) + 0.05
            ground = {'z': float(ground_z), 'reach': reach, 'feet': [tuple(f) for f in feet],
                      'k': float(gf['stiffness']), 'c': float(gf['damping']),
                      'mu': float(gf['friction']), 'ct': float(gf['friction_damping']),
                      'kt': float(gf['friction_stiffness'])}
        x, y, h = st
        z = float(ground_z) + self.gear_height
        self.af = Airframe(dyn, params['pixhawk'], params['wind'], pools['wind'], x, y, z, h, ground)
        self.est = EstimatorBank(params['estimation'], pools['gps'], pools['optflow'], (x, y, z, h))
        self.ctrl = Se3Controller(params['se3'], params['mass_estimator'], self.nominal_mass,
                                  self.g, self.af.max_total_thrust)
        self.trk = Tracker(params['tracker'], self.landoff, params['constraints']['sets'],
                           params['constraints']['default'])
        self.active_constraints = params['constraints']['default']
        self.imu_sensor = Imu(params['sensors']['imu'], pools['imu'])
        gxyz, grpy = frame_mount(frames, 'garmin')
        self.garmin_sensor = Garmin(params['sensors']['garmin'], pools['garmin'], gxyz, grpy)
        self.battery = Battery(params['sensors']['battery'])
        self.fallback = params['estimation']['fallback']
        self.active = params['estimation']['default']
        self.state = LANDED
        self.crash_reason = ''
        self.warnings = []                  # [(t, text)], most recent last (at most 50)
        self.home = None                    # take-off position in the GPS frame (x, y, z)
        self.landing_home = False
        self._ctrl_period = 1.0 / float(sim['control_rate'])
        self._t = 0.0
        self._t_next_ctrl = -math.inf
        self._t_last_ctrl = None
        self._t_takeoff = 0.0
        self._cut_t = 0.0
        self._still_t = 0.0
        self._bat_dt = 0.0
        self._cmd = (0.0, 0.0, 0.0, 0.0, MOTORS_IDLE, False)
        self._truth_cache = None
        self._garmin_range = None
        self._t_next_garmin = -math.inf
        self._control(0.0, first=True)      # initial estimate and landed reference
        self._t_next_ctrl = -math.inf
        self._t_last_ctrl = None

    # ================================================================== stepping
    def step(self, t, dt, interaction=None, range_fn=None):
        """Advance the UAV from sim time ``t`` [s] by ``dt`` [s] (the physics step).

        :param interaction: :class:`~wall_building.sim.types.Interaction` of this step (None = no
            external force: free flight, or the standalone ground in unit tests)
        :param range_fn: the world's ray-cast ``range_fn(origin(3), direction(3), max_range) ->
            distance [m]`` (``math.inf`` = no hit), called at ``sensors.garmin.rate`` for the
            Garmin; None = use :meth:`set_garmin_truth` instead
        """
        self._truth_cache = None
        if t >= self._t_next_ctrl - 1e-9:
            self._control(t)
        if interaction is None:
            fx = fy = fz = tx = ty = tz = me = 0.0
            contact = False
        else:
            f, q = interaction.force, interaction.torque
            fx, fy, fz = f.tolist() if hasattr(f, 'tolist') else f
            tx, ty, tz = q.tolist() if hasattr(q, 'tolist') else q
            me = interaction.extra_mass
            contact = interaction.contact
        c = self._cmd
        self.af.step(t, dt, c[0], c[1], c[2], c[3], c[4], c[5], fx, fy, fz, tx, ty, tz, me, contact)
        self._t = t + dt
        if range_fn is not None and t >= self._t_next_garmin - 1e-9:
            self._t_next_garmin = t + self.garmin_sensor.period
            o, d = self.garmin_ray()
            self.set_garmin_truth(range_fn(o, d, self.garmin_sensor.max_range))

    def _control(self, t, first=False):
        """One control-rate tick: estimators, state machine, tracker, SE(3) controller, battery."""
        dtc = self._ctrl_period if self._t_last_ctrl is None else t - self._t_last_ctrl
        if dtc <= 0.0:
            dtc = self._ctrl_period
        self._t_last_ctrl = t
        self._t_next_ctrl = t + self._ctrl_period
        af, est, trk = self.af, self.est, self.trk
        R = af.rotation()
        ht = math.atan2(R[3], R[0])
        est.update(t, dtc, af.px, af.py, af.pz, af.vx, af.vy, af.vz, ht)
        if self.active == BRICK and not est.brick_healthy(t):
            age = t - est.brick_t
            self._switch_estimator(self.fallback)
            self._warn(t, f'BRICK estimator unhealthy ({age:.2f} s without a measurement, timeout '
                          f'{est.brick_timeout:.2f} s): fell back to {self.fallback}')
        p, v, h = est.pose(self.active)
        Re = rot_yaw_left(h - ht, R)
        self._est = (p, v, h, Re, ht)
        state = self.state
        if not first:                       # battery energy integrated at ~10 Hz (cheap enough)
            self._bat_dt += dtc
            if self._bat_dt >= 0.1 - 1e-9:
                self.battery.update(self._bat_dt, af.f, state != CRASHED)
                self._bat_dt = 0.0
        if state == CRASHED:
            self._cmd = (0.0, 0.0, 0.0, 0.0, MOTORS_OFF, False)
            return
        if state == LANDED:
            trk.reset(p, h)
            self._cmd = (0.0, 0.0, 0.0, 0.0, MOTORS_IDLE if self.armed else MOTORS_OFF, False)
            return
        if R[8] < math.cos(self.safety['failsafe_tilt']):
            self.crash(f'tilt failsafe: tilt {math.acos(max(-1.0, min(1.0, R[8]))):.2f} rad > '
                       f'{self.safety["failsafe_tilt"]:.2f} rad')
            self._cmd = (0.0, 0.0, 0.0, 0.0, MOTORS_OFF, False)
            return
        integrate = True
        cap = math.inf
        if state == TAKING_OFF:
            el = t - self._t_takeoff
            ramp = self.landoff['rampup_time']
            if el < ramp:
                integrate = False
                cap = (el / ramp) * self.nominal_mass * self.g
            else:
                trk.update(t, dtc, p[2])
                if trk.mode == MODE_TAKEOFF and abs(trk.p[2] - trk.goal[2]) < 0.01 \
                        and abs(trk.v[2]) < 0.02:
                    trk.set_goal(trk.goal, trk.goal_heading)
                    self.state = FLYING
        else:
            trk.update(t, dtc, p[2])
            if state == FLYING and self.landing_home and not trk.has_goal(t) and \
                    self._near_home(p):
                self.landing_home = False
                self._begin_landing(LANDING)
            elif state in (LANDING, ELAND):
                self._touchdown_check(dtc, p, v)
                if self.state == LANDED:
                    return
        T, w = self.ctrl.update(dtc, p, v, Re, trk.p, trk.v, trk.a, trk.j, trk.heading, trk.heading_rate,
                                integrate, cap)
        self._cmd = (T, w[0], w[1], w[2], MOTORS_ACTIVE, integrate)

    def _touchdown_check(self, dtc, p, v):
        lo = self.landoff
        if self.ctrl.mass_estimate < lo['cutoff_mass_factor'] * self.nominal_mass:
            self._cut_t += dtc
        else:
            self._cut_t = 0.0
        if abs(v[2]) < lo['still_speed'] and p[2] - self.trk.p[2] > 0.3:
            self._still_t += dtc
        else:
            self._still_t = 0.0
        if self._cut_t >= lo['cutoff_timeout'] or self._still_t >= lo['still_timeout']:
            self.state = LANDED
            self.armed = not self.landoff['disarm_on_touchdown']
            self.ctrl.reset()
            self.af.reset_rate_integral()
            self.trk.reset(p, self._est[2])
            self._cmd = (0.0, 0.0, 0.0, 0.0, MOTORS_IDLE if self.armed else MOTORS_OFF, False)

    def _begin_landing(self, state):
        lo = self.landoff
        if state == ELAND:
            self.trk.start_landing(lo['elanding_speed'], lo['elanding_acceleration'])
        else:
            self.trk.start_landing(lo['landing_speed'], lo['landing_acceleration'])
        self.state = state
        self._cut_t = self._still_t = 0.0

    def _switch_estimator(self, name):
        """Make ``name`` active without a lurch: reference, tracker state, trajectory and the world
        integral are re-expressed in the new frame (the true setpoint is unchanged).  The home stays
        in the GPS frame: re-expressed through a BRICK frame (its heading error rotates everything
        about the brick) it moved metres, and land_home was refused (ROS trial seed 31, session 6)."""
        po, _, ho = self.est.pose(self.active)
        pn, _, hn = self.est.pose(name)
        dyaw = wrap(hn - ho)
        self.trk.transform(dyaw, po[0], po[1], po[2], pn[0], pn[1], pn[2])
        self.ctrl.rotate_integrals(dyaw)
        self.active = name
        # refresh the cached estimate so estimate() is in the new frame right away
        p, v, h = self.est.pose(name)
        R, ht = self.af.rotation(), self._est[4]
        self._est = (p, v, h, rot_yaw_left(h - ht, R), ht)

    @staticmethod
    def _map(x, dyaw, po, pn):
        c, s = math.cos(dyaw), math.sin(dyaw)
        dx, dy = x[0] - po[0], x[1] - po[1]
        return (c * dx - s * dy + pn[0], s * dx + c * dy + pn[1], x[2] - po[2] + pn[2])

    def _near_home(self, p):
        """Whether p (active frame) is within landoff.home_tolerance of the home horizontally."""
        g = self._to_gps(p)
        return math.hypot(g[0] - self.home[0], g[1] - self.home[1]) < self.landoff['home_tolerance']

    def _from_gps(self, x):
        """A point [m] of the GPS frame expressed in the active frame."""
        return self._between(x, 'GPS', self.active)

    def _to_gps(self, x):
        """A point [m] of the active frame expressed in the GPS frame (for the safety area)."""
        return self._between(x, self.active, 'GPS')

    def _between(self, x, src, dst):
        """A point [m] of estimator frame src expressed in estimator frame dst."""
        if src == dst:
            return tuple(x)
        ps, _, hs = self.est.pose(src)
        pd, _, hd = self.est.pose(dst)
        return self._map(x, wrap(hd - hs), ps, pd)

    def _warn(self, t, text):
        self.warnings.append((t, f'{self.name}: {text}'))
        del self.warnings[:-50]

    # ================================================================== outputs
    @property
    def truth(self):
        """Ground-truth :class:`~wall_building.sim.types.RigidState` (cached until the next step)."""
        c = self._truth_cache
        if c is None:
            af = self.af
            # one buffer, four views: ~2x cheaper than four arrays (the world reads this twice a step)
            buf = np.array((af.px, af.py, af.pz, af.vx, af.vy, af.vz, af.wx, af.wy, af.wz)
                           + af.rotation())
            c = RigidState(buf[0:3], buf[3:6], buf[9:18].reshape(3, 3), buf[6:9])
            self._truth_cache = c
        return c

    def truth_tuple(self):
        """Fast truth as Python floats: ((x, y, z), (vx, vy, vz), R row-major 9-tuple, (wx, wy, wz))."""
        af = self.af
        return ((af.px, af.py, af.pz), (af.vx, af.vy, af.vz), af.rotation(), (af.wx, af.wy, af.wz))

    def estimate(self):
        """Estimate in the active estimator frame, as of the last control tick.

        :return: dict(position (3,) [m], velocity (3,) [m/s], rotation (3, 3) body -> frame,
            omega (3,) body [rad/s], heading [rad], frame (estimator name), frame_offset =
            dict(translation (3,) [m], yaw [rad]) such that ``x_frame = Rz(yaw) x_world +
            translation`` (ground-truth knowledge of the estimation error, e.g. for a tf))
        """
        p, v, h, Re, ht = self._est
        af = self.af
        yaw = wrap(h - ht)
        c, s = math.cos(yaw), math.sin(yaw)
        tr = (p[0] - (c * af.px - s * af.py), p[1] - (s * af.px + c * af.py), p[2] - af.pz)
        return {'position': np.array(p), 'velocity': np.array(v),
                'rotation': np.array(Re).reshape(3, 3), 'omega': np.array((af.wx, af.wy, af.wz)),
                'heading': h, 'frame': self.active,
                'frame_offset': {'translation': np.array(tr), 'yaw': yaw}}

    def estimate_of(self, name):
        """Estimator ``name``'s (GPS or OPTFLOW: both run side by side, each in its own frame, as
        the MRS estimation manager publishes every estimator's odometry) position (3,) [m], velocity
        (3,) [m/s], rotation (3, 3) body -> its frame and heading [rad], as of its last update."""
        if name not in ('GPS', 'OPTFLOW'):
            raise ValueError('estimate_of: %r is not GPS or OPTFLOW' % (name,))
        p, v, h = self.est.pose(name)
        R = self.af.rotation()
        R = rot_yaw_left(h - math.atan2(R[3], R[0]), R)
        return {'position': np.array(p), 'velocity': np.array(v),
                'rotation': np.array(R).reshape(3, 3), 'heading': h}

    def diagnostics(self):
        """Control-manager-like diagnostics (dict); see the keys below."""
        trk, t = self.trk, self._t
        return {'state': self.state,
                'flying_normally': self.state == FLYING,
                'has_goal': self.state != LANDED and self.state != CRASHED and trk.has_goal(t),
                'active_estimator': self.active,
                'active_constraints': self.active_constraints,
                'reference': (np.array(trk.goal), trk.goal_heading),
                'setpoint': (np.array(trk.p), trk.heading),
                'landing_home': self.landing_home,
                'motors': 'OFF' if self._cmd[4] == MOTORS_OFF else (
                    'IDLE' if self._cmd[4] == MOTORS_IDLE else 'ON'),
                'brick_estimator_healthy': self.est.brick_healthy(t),
                'mass_estimate': self.mass_estimate(),
                'crash_reason': self.crash_reason,
                'warnings': [w for _, w in self.warnings],
                'last_warning': self.warnings[-1][1] if self.warnings else ''}

    def mass_estimate(self):
        """Mass the controller lifts [kg]: nominal + integral of the vertical error (paper Sec. 6.3)."""
        return self.ctrl.mass_estimate

    def control_error(self):
        """(position error (3,) [m] = setpoint - estimate, tilt error [rad] between desired and
        estimated body z, heading error [rad]); zeros when the controller is not running."""
        c = self.ctrl
        if self.state in (LANDED, CRASHED):
            return np.zeros(3), 0.0, 0.0
        return np.array(c.pos_error), c.tilt_error, c.heading_error

    def imu(self):
        """Noisy (quaternion x, y, z, w body -> world, angular velocity body [rad/s], linear
        acceleration body [m/s^2] incl. the gravity reaction (+9.81 up at rest))."""
        af = self.af
        return self.imu_sensor.sample((af.qw, af.qx, af.qy, af.qz), (af.wx, af.wy, af.wz),
                                      (af.ax, af.ay, af.az), af.rotation(), self.g)

    def garmin_ray(self):
        """World (origin (3,), unit direction (3,)) of the Garmin ray (mount +x axis), true pose."""
        af = self.af
        return self.garmin_sensor.ray(af.px, af.py, af.pz, af.rotation())

    def set_garmin_truth(self, true_range):
        """Give the true range [m] along :meth:`garmin_ray` (when step() gets no range_fn)."""
        r = None if true_range is None or not math.isfinite(true_range) else float(true_range)
        self._garmin_range = self.garmin_sensor.measure(r)

    def garmin(self, true_range=None):
        """Noisy range [m] or None (out of 0.1-36 m).  With ``true_range`` [m]: a fresh sample for
        it; without: the last measurement taken in step() / set_garmin_truth()."""
        if true_range is None:
            return self._garmin_range
        return self.garmin_sensor.measure(float(true_range) if math.isfinite(true_range) else None)

    def battery_voltage(self):
        """6S pack voltage [V] (25.2 V full; sags with current and drains with time and thrust)."""
        return self.battery.voltage

    def crash(self, reason):
        """The UAV is lost: motors off, it falls and stays CRASHED; every command then fails."""
        if self.state != CRASHED:
            self.state = CRASHED
            self.crash_reason = str(reason)
            self.landing_home = False
            self._warn(self._t, f'crashed: {reason}')
        self._cmd = (0.0, 0.0, 0.0, 0.0, MOTORS_OFF, False)
        return True, f'{self.name} crashed: {self.crash_reason}'

    @staticmethod
    def _polygon(area):
        if area is None:
            return None
        a = np.asarray(area, dtype=float)
        if a.ndim != 2 or a.shape[1] != 2 or a.shape[0] < 3 or not np.all(np.isfinite(a)):
            raise ValueError(f'UavSim: safety_area must be a finite (N >= 3, 2) polygon, got {a.shape}')
        return [tuple(r) for r in a.tolist()]
