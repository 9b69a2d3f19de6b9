"""The simulator's world node: steps ``sim.world.World`` and publishes /clock, the UAV topics,
/sim/world_state and /sim/events (see README, section "sim_world").

Parameters (private, defaults in config/sim.yaml, loaded by launch/simulation.launch):
  ~arena (str, required): arena YAML file;  ~seed (int, default 0);  ~physics_dt [s];
  ~max_real_time_factor [-] (0 = as fast as possible);  ~uav_names (list);  ~rates/* [Hz];
  ~lockstep_timeout [s real time];  ~wall_bricks (str, default ''): YAML file of the bricks already
  in the wall at t = 0, a list of {id, channel, layer, along [m]} (a restarted trial, run_trial
  --resume);  ~publish_stall_warning [s real time].

/clock, /tf, sim/world_state and the 100 Hz UAV topics are written directly from the stepping
thread (direct_publisher.py): in order, never dropped, without a thread hand-over per subscriber.
The node is its own clock: it sets its rospy time each step instead of receiving /clock.
"""
import threading
import time

import rospy
import yaml
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rosgraph_msgs.msg import Clock
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import MarkerArray

from wall_building.arena import ArenaError, load_arena
from wall_building.msg import LockstepAck, SimEvent, WorldState
from wall_building.sim.config import load_yaml, validate_sim_params
from wall_building.sim.lockstep import Lockstep
from wall_building.sim.world import World

from .conversions import quaternion_from_yaw, stamp as to_stamp
from .direct_publisher import direct_publisher
from .own_clock import drop_clock_subscription
from .markers import world_markers
from .uav_interface import UavRosInterface
from .world_state import WorldStateCache, blob_of


UAV_BOX = (0.65, 0.65, 0.45)   # [m] bounding box of the Tarot 650 with legs (paper Sec. 2)


class WorldNode:
    def __init__(self):
        defaults = load_yaml('sim.yaml')
        params = {k: rospy.get_param('~' + k, v) for k, v in defaults.items()}
        self.p = validate_sim_params(params)
        arena_file = rospy.get_param('~arena', '')
        if not arena_file:
            raise ValueError('~arena: required (path of an arena YAML file)')
        self.seed = int(rospy.get_param('~seed', 0))
        self.stall = rospy.get_param('~publish_stall_warning', defaults.get('publish_stall_warning', 2.0))
        if not isinstance(self.stall, (int, float)) or not 0.0 < self.stall < 3600.0:
            raise ValueError(f'~publish_stall_warning: {self.stall!r} is not a number of seconds in (0, 3600)')
        self.wait_for = rospy.get_param('~lockstep_wait_for', [])
        if isinstance(self.wait_for, str):
            self.wait_for = [n for n in self.wait_for.replace(',', ' ').split() if n]
        if not isinstance(self.wait_for, list) or not all(isinstance(n, str) for n in self.wait_for):
            raise ValueError(f'~lockstep_wait_for: {self.wait_for!r} is not a list of node names')
        arena = load_arena(arena_file)
        n = int(rospy.get_param('~num_uavs', len(self.p['uav_names'])))
        if not 1 <= n <= len(self.p['uav_names']):
            raise ValueError(f'~num_uavs: {n} not in [1, {len(self.p["uav_names"])}]')
        names = self.p['uav_names'][:n]
        dt = self.p['physics_dt']
        self.world = World(arena, names, self.seed, dt=dt,
                           wall_bricks=_wall_bricks(rospy.get_param('~wall_bricks', '')))
        rospy.loginfo('sim_world: arena %s, seed %d, %d UAVs %s, dt %.4f s, max RTF %.1f',
                      arena_file, self.seed, n, names, dt, self.p['max_real_time_factor'])
        self.lock = threading.RLock()
        self.lockstep = Lockstep(self.p['lockstep_timeout'])
        self.uavs = [UavRosInterface(name, self.world, self.lock) for name in names]
        self.every = {k: (max(1, int(round(1.0 / (r * dt)))) if r > 0 else 0)
                      for k, r in self.p['rates'].items()}
        self.pub_clock = direct_publisher('/clock', Clock)
        self.pub_state = direct_publisher('sim/world_state', WorldState)
        self.pub_events = rospy.Publisher('sim/events', SimEvent, queue_size=100)
        self.pub_tf = direct_publisher('/tf', TFMessage)
        self.msg_clock = Clock()
        self.msg_tf = TFMessage([t for u in self.uavs for t in u.transforms])
        self.set_own_time = drop_clock_subscription()   # the node is the clock
        self.pub_diag = rospy.Publisher('/diagnostics', DiagnosticArray, queue_size=2)
        self.pub_markers = rospy.Publisher('sim/markers', MarkerArray, queue_size=2)
        self.sub_ack = rospy.Subscriber('sim/lockstep/ack', LockstepAck, self._on_ack, queue_size=100,
                                       tcp_nodelay=True)   # acks release the world: no Nagle delay
        self.state_cache = WorldStateCache()
        self.env_version, self.env_blob = None, (b'', 0)
        self.warned = {}
        self.markings = [{'name': b.name, 'type': 'TAKEOFF_AREA', 'state': 'STATIC', 'center': b.center,
                          'rotation': quaternion_from_yaw(b.heading), 'size': b.size, 'attached_to': ''}
                         for b in arena.ground_markings()]
        self.step_count = 0
        self.wait_real = 0.0

    def _on_ack(self, msg):
        err = self.lockstep.ack(msg.consumer, msg.stamp.to_sec(), msg.max_lag, msg.active, time.monotonic())
        if err:
            rospy.logwarn_throttle(5.0, 'sim_world: %s', err)

    def run(self):
        dt, rtf = self.world.dt, self.p['max_real_time_factor']
        self._publish(force=True)
        self._wait_for_registration()
        start_real, start_sim = time.monotonic(), self.world.t
        while not rospy.is_shutdown():
            t_next = self.world.t + dt
            self._wait_for_consumers(t_next)
            if rtf > 0:
                ahead = (self.world.t - start_sim) / rtf - (time.monotonic() - start_real)
                if ahead > 0:
                    time.sleep(ahead)
            with self.lock:
                events = self.world.step()
            self.step_count += 1
            if self.set_own_time:
                self.set_own_time(to_stamp(self.world.t))
            for e in events:
                self._publish_event(e)
            t0 = time.monotonic()
            self._publish()
            took = time.monotonic() - t0
            if took > self.stall:
                rospy.logwarn_throttle(10.0, 'sim_world: publishing at t=%.3f took %.1f s (real): a subscriber '
                                       'is not reading (stopped process?); the simulation waits for it',
                                       self.world.t, took)

    def _wait_for_registration(self):
        """Hold sim time at its start until every consumer of ~lockstep_wait_for has registered,
        so that a run with lockstepped clients is repeatable from t = 0."""
        if not self.wait_for:
            return
        rospy.loginfo('sim_world: holding t=0 until lockstep consumers %s register', self.wait_for)
        deadline = time.monotonic() + self.lockstep.timeout
        while not rospy.is_shutdown():
            missing = [n for n in self.wait_for if n not in self.lockstep.consumers()]
            if not missing:
                return
            if time.monotonic() > deadline:
                rospy.logerr('sim_world: lockstep consumers %s did not register within %.0f s; starting '
                             'anyway: this run is not repeatable', missing, self.lockstep.timeout)
                return
            time.sleep(0.01)

    def _wait_for_consumers(self, t_next):
        t0 = time.monotonic()
        while not rospy.is_shutdown():
            blockers = self.lockstep.wait(t_next, 0.25)
            if not blockers:
                break
            # A message published while a subscriber's connection was still being set up is lost;
            # a consumer waiting for it would wait forever.  So, while blocked, re-publish the
            # current state (same stamps) every 0.25 s of real time -- except /tf (every tf2 listener
            # warns about each repeated stamp, TF_REPEATED_DATA) and the IMU (a repeat would draw
            # new sensor noise, so the IMU stream would depend on how long the world waited).
            self._publish(force=True, repeat=True)
            gone = self.lockstep.expire(t_next, time.monotonic())
            for name in gone:
                rospy.logerr('sim_world: lockstep consumer %r silent for %.1f s: dropped; this run is '
                             'no longer repeatable', name, self.lockstep.timeout)
                self._publish_event_raw('LOCKSTEP', '', name, self.lockstep.timeout,
                                        'consumer dropped after lockstep timeout')
            rospy.logwarn_throttle(5.0, 'sim_world: waiting at t=%.3f for %s', self.world.t, blockers)
        self.wait_real += time.monotonic() - t0

    def _due(self, key, force):
        k = self.every[key]
        return k and (force or self.step_count % k == 0)

    def _publish(self, force=False, repeat=False):
        """Everything due at this step.  Order matters: the tf of a stamp leaves before the world
        state a camera renders that stamp's frame from (direct publishers keep the order).
        repeat: the same stamp again while the world waits (no /tf, no IMU: see the caller)."""
        st = to_stamp(self.world.t)
        if self._due('clock', force):
            self.msg_clock.clock = st
            self.pub_clock.publish(self.msg_clock)
        with self.lock:
            if not repeat and self._due('tf', force) and self.pub_tf.get_num_connections() > 0:
                for u in self.uavs:
                    u.update_tf(st)
                self.pub_tf.publish(self.msg_tf)
            for u in self.uavs:
                for key, fn in (('odom', u.publish_odom), ('ground_truth', u.publish_truth),
                                ('imu', u.publish_imu), ('garmin', u.publish_garmin),
                                ('diagnostics', u.publish_status), ('gripper', u.publish_gripper),
                                ('battery', u.publish_battery)):
                    if self._due(key, force) and not (repeat and key == 'imu'):
                        fn(st)
            if self._due('world_state', force) and self.pub_state.get_num_connections() > 0:
                self.pub_state.publish(self._world_state(st))
        if self.step_count % max(1, int(round(0.1 / self.world.dt))) == 0:
            self._log_uav_warnings()
        if self.step_count % max(1, int(round(0.2 / self.world.dt))) == 0 and \
                self.pub_markers.get_num_connections() > 0:   # 5 Hz, for rviz
            with self.lock:
                self.pub_markers.publish(world_markers(self._bodies(), st))
        if self.step_count % max(1, int(round(1.0 / self.world.dt))) == 0:
            self._publish_diagnostics(st)

    def _uav_bodies(self):
        out = []
        for name, uav in self.world.uavs.items():
            af = uav.af   # the simulator's own state: no rotation matrix and back
            out.append({'name': name, 'type': 'UAV', 'state': 'CRASHED' if uav.state == 'CRASHED' else 'FLYING',
                        'center': (af.px, af.py, af.pz), 'rotation': (af.qx, af.qy, af.qz, af.qw),
                        'size': UAV_BOX, 'attached_to': ''})
        return out

    def _bodies(self):
        return list(self.world.env.bodies()) + self.markings + self._uav_bodies()

    def _world_state(self, st):
        """/sim/world_state: the environment's bodies are serialised again only when one of them
        moved (Environment.version); the UAVs every time."""
        env = self.world.env
        if env.version != self.env_version:
            self.env_blob = self.state_cache.blob(list(env.bodies()) + self.markings)
            self.env_version = env.version
        return self.state_cache.assemble(st, [self.env_blob, blob_of(self._uav_bodies())])

    def _log_uav_warnings(self):
        """Log each new warning of a UAV's control system once (e.g. a BRICK estimator fallback)."""
        for name, uav in self.world.uavs.items():
            warnings = uav.warnings
            seen = self.warned.get(name, 0)
            if warnings and warnings[-1][0] != seen:
                for t, text in warnings:
                    if t > seen:
                        rospy.logwarn('%s (t=%.2f)', text, t)
                self.warned[name] = warnings[-1][0]

    def _publish_event(self, e):
        self._publish_event_raw(e.kind, e.uav, e.other, e.value, e.text, e.stamp)

    def _publish_event_raw(self, kind, uav, other, value, text, t=None):
        m = SimEvent(kind=kind, uav=uav, other=other, value=float(value), text=text)
        m.header.stamp = to_stamp(self.world.t if t is None else t)
        self.pub_events.publish(m)
        log = rospy.logwarn if kind in ('CRASH', 'BORDER', 'UAV_PROXIMITY', 'LOCKSTEP') else rospy.loginfo
        log('sim event %s %s %s %.3f %s', kind, uav, other, value, text)

    def _publish_diagnostics(self, st):
        s = DiagnosticStatus(name='sim_world', hardware_id='simulator', level=DiagnosticStatus.OK,
                             message='running')
        s.values = [KeyValue('sim_time', f'{self.world.t:.3f}'), KeyValue('seed', str(self.seed)),
                    KeyValue('lockstep_consumers', ','.join(sorted(self.lockstep.consumers()))),
                    KeyValue('lockstep_wait_real_s', f'{self.wait_real:.3f}')]
        self.pub_diag.publish(DiagnosticArray(header=rospy.Header(stamp=st), status=[s]))


def _wall_bricks(path):
    """The ~wall_bricks file: [] for '', else its list of {id, channel, layer, along}."""
    if not path:
        return []
    try:
        with open(path) as f:
            rows = yaml.safe_load(f)
    except (OSError, yaml.YAMLError) as e:
        raise ValueError(f'~wall_bricks: cannot read {path}: {e}')
    if isinstance(rows, dict):
        rows = rows.get('wall_bricks')
    if not isinstance(rows, list) or not all(
            isinstance(r, dict) and {'id', 'channel', 'layer', 'along'} <= set(r) for r in rows):
        raise ValueError(f'~wall_bricks: {path} is not a list of {{id, channel, layer, along}}')
    rospy.loginfo('sim_world: %d bricks already in the wall (%s)', len(rows), path)
    return rows


def main():
    rospy.init_node('sim_world')
    try:
        node = WorldNode()
    except (ValueError, ArenaError) as err:
        rospy.logfatal('sim_world: cannot start: %s', err)
        raise SystemExit(2)
    node.run()
