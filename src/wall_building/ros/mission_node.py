"""The mission node of one UAV: the ROS face of ``wall_building.mission`` (issue 7), run in the
UAV's namespace (launch/mission.launch).  ``RosPort`` implements the mission's port with the topics
and services of the MRS-like UAV interface (README "sim_world"), the detector (README
"detector") and the relay (config/relay.yaml); all names are relative.

Subscribed: estimation_manager/odom_main and estimation_manager/optflow/odom (nav_msgs/Odometry),
  control_manager/diagnostics
  (ControlDiagnostics), control_manager/mass_estimate (MassEstimate), control_manager/control_error
  (ControlError), gripper/state (GripperState), detections (DetectionArray: bricks of the GRASP
  colour), detector/place (DetectionArray), bluefox/camera_info and rgbd/depth/camera_info
  (sensor_msgs/CameraInfo: stream liveness, far cheaper than the images), garmin/range
  (sensor_msgs/Range), battery/state (sensor_msgs/BatteryState), arena_map (ArenaMap, from the
  UAV's own topological_mapper) and, per peer <p> of ~uav_names: relay/<p>/arena_map,
  relay/<p>/mission/heartbeat (Heartbeat), relay/<p>/mission/plan_progress (PlanProgress).
Published: mission/state (std_msgs/String: the active state path, read by the relay's heartbeat),
  mission/status (MissionStatus), mission/target (geometry_msgs/PointStamped, NaN = none),
  mission/plan_progress (PlanProgress, latched), mission/predicted_trajectory (TrajectoryReference),
  mission/plan_markers (MarkerArray: the plan, its grasp candidates, the target) and /diagnostics
  (status <uav>/mission) at ~viz_rate [Hz] (1.0; 0 = off; ros/mission_viz.py).
Service clients: uav_manager/takeoff, uav_manager/land_home, control_manager/hover,
  control_manager/eland, control_manager/reference, control_manager/trajectory_reference,
  estimation_manager/change_estimator, constraint_manager/set_constraints, gripper/set_magnet,
  detector/set_mode, get_arena_map (after the scan).  Service: mission/start (std_srvs/Trigger).
Parameters (private): ~uav_name (default: the namespace), ~uav_names ([uav1, uav2, uav3]),
  ~config (config/mission.yaml), ~mission (dict of overrides, e.g. {strategy: {uav2_waits: true}}),
  ~planning_config (config/planning.yaml: split and plan_state), ~plan_file ('' = no resume file),
  ~arena (arena file: border for the scan and the pattern), ~map_from_arena (false; true: the
  ground-truth map of ~arena, simulation tests only), ~lockstep (false), ~peer_timeout [s] (1.5);
  shortcuts over ~mission: ~uav2_waits, ~autostart (= not strategy.wait_start), ~scan, ~max_items.
"""
import math
import os
import threading
import time

import numpy as np
import rospy
from geometry_msgs.msg import PointStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import BatteryState, CameraInfo, Range
from std_msgs.msg import String
from std_srvs.srv import SetBool, Trigger, TriggerResponse

from wall_building.mission import port as P
from wall_building.mission.params import load_mission_params
from wall_building.mission.smach_compat import use_ros_logging
from wall_building.mission.top import build_mission
from wall_building.msg import (ArenaMap, ControlDiagnostics, ControlError, DetectionArray,
                               GripperState, Heartbeat, MassEstimate, MissionStatus, PlanProgress,
                               Reference, TrajectoryReference)
from wall_building.srv import (GetArenaMap, SetDetectorMode, SetReference, SetString,
                               SetTrajectory)

from .mission_map import mission_map_from_msg
from .mission_viz import MissionViz


def _yaw(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def _finite(*v):
    return all(math.isfinite(float(x)) for x in v)


class RosPort(P.MissionPort):
    """The mission port over ROS (module docstring).  Callbacks only store the latest message;
    the state machine reads them from its own thread."""

    def __init__(self, name, peers, pattern, border, given_map, lockstep_period, peer_timeout):
        self.name, self.peer_names = name, [p for p in peers if p != name]
        self.pattern, self.border = pattern, border
        self.peer_timeout = float(peer_timeout)
        self._lock = threading.Lock()
        self._m = {}                  # latest messages by key
        self._rx = {}                 # wall time of their arrival
        self._map = given_map
        self._map_error = ''
        self._peers = {p: {} for p in self.peer_names}
        self._start = False
        self._wanted = None           # Detection type of the GRASP colour
        self._mode_t = 0.0
        self._last_progress = None
        self._last_pred = None
        S = rospy.Subscriber
        S('estimation_manager/odom_main', Odometry, self._store, 'odom', queue_size=5)
        S('estimation_manager/optflow/odom', Odometry, self._store, 'optflow', queue_size=5)
        S('control_manager/diagnostics', ControlDiagnostics, self._store, 'diag', queue_size=5)
        S('control_manager/mass_estimate', MassEstimate, self._store, 'mass', queue_size=5)
        S('control_manager/control_error', ControlError, self._store, 'error', queue_size=5)
        S('gripper/state', GripperState, self._store, 'gripper', queue_size=5)
        S('detections', DetectionArray, self._on_detections, queue_size=5)
        S('detector/place', DetectionArray, self._on_place, queue_size=5)
        S('bluefox/camera_info', CameraInfo, self._store, 'colour_info', queue_size=1)
        S('rgbd/depth/camera_info', CameraInfo, self._store, 'depth_info', queue_size=1)
        S('garmin/range', Range, self._store, 'garmin', queue_size=1)
        S('battery/state', BatteryState, self._store, 'battery', queue_size=1)
        S('arena_map', ArenaMap, self._on_map, 'own', queue_size=1)
        for p in self.peer_names:
            S('relay/%s/arena_map' % p, ArenaMap, self._on_map, p, queue_size=1)
            S('relay/%s/mission/heartbeat' % p, Heartbeat, self._on_peer, (p, 'hb'), queue_size=5)
            S('relay/%s/mission/plan_progress' % p, PlanProgress, self._on_peer, (p, 'progress'),
              queue_size=2)
        pub = rospy.Publisher
        self.pub_state = pub('mission/state', String, queue_size=20)
        self.pub_status = pub('mission/status', MissionStatus, queue_size=20)
        self.pub_target = pub('mission/target', PointStamped, queue_size=5)
        self.pub_progress = pub('mission/plan_progress', PlanProgress, queue_size=2, latch=True)
        self.pub_pred = pub('mission/predicted_trajectory', TrajectoryReference, queue_size=2)
        sp = rospy.ServiceProxy
        self.srv = {'takeoff': sp('uav_manager/takeoff', Trigger),
                    'land_home': sp('uav_manager/land_home', Trigger),
                    'hover': sp('control_manager/hover', Trigger),
                    'eland': sp('control_manager/eland', Trigger),
                    'reference': sp('control_manager/reference', SetReference),
                    'trajectory': sp('control_manager/trajectory_reference', SetTrajectory),
                    'estimator': sp('estimation_manager/change_estimator', SetString),
                    'constraints': sp('constraint_manager/set_constraints', SetString),
                    'magnet': sp('gripper/set_magnet', SetBool),
                    'detector': sp('detector/set_mode', SetDetectorMode),
                    'map': sp('get_arena_map', GetArenaMap)}
        self._start_srv = rospy.Service('mission/start', Trigger, self._on_start)
        self.lockstep = None
        if lockstep_period:
            from .lockstep_client import LockstepClient
            self.lockstep = LockstepClient(lockstep_period, first=lockstep_period)
        self._t = None

    # --- callbacks ----------------------------------------------------------------------------
    def _store(self, msg, key):
        with self._lock:
            self._m[key], self._rx[key] = msg, rospy.get_time()

    def _on_start(self, _req):
        self._start = True
        return TriggerResponse(True, '%s: mission started' % self.name)

    def _on_detections(self, msg):
        want = self._wanted
        od = self._m.get('odom')
        if want is None or od is None:
            return
        u = od.pose.pose.position
        best = None
        for d in msg.detections:
            p = d.position
            if d.type != want or not _finite(p.x, p.y, p.z, d.heading):
                continue
            dist = math.hypot(p.x - u.x, p.y - u.y)
            if best is None or dist < best[0]:
                best = (dist, d)
        if best is not None:
            d = best[1]
            seen = P.BrickSeen((d.position.x, d.position.y, d.position.z), d.heading,
                               msg.header.stamp.to_sec())
            self._store(seen, 'brick')

    def _on_place(self, msg):
        if not msg.detections:
            return
        d = msg.detections[0]
        p = d.position
        if not _finite(p.x, p.y, p.z, d.heading):
            rospy.logwarn_throttle(5.0, '%s: non-finite place detection ignored' % self.name)
            return
        # weight: 1 complete, 0.25 a free stretch whose left border is unseen, 0 no free stretch
        # in view (detector_nodelet publishPlace)
        self._store(P.PlaceSpot((p.x, p.y, p.z), d.heading, d.weight >= 0.5,
                                msg.header.stamp.to_sec(), free=d.weight > 0.1), 'place')

    def _on_map(self, msg, source):
        try:
            m = mission_map_from_msg(msg, self.pattern)
        except ValueError as err:
            self._map_error = str(err)
            rospy.logwarn_throttle(5.0, '%s: arena map from %s refused: %s' % (self.name, source, err))
            return
        with self._lock:
            if self._map is None or source == 'own':
                self._map = m

    def _on_peer(self, msg, key):
        peer, what = key
        with self._lock:
            self._peers[peer][what] = msg
            if what == 'hb':
                self._peers[peer]['t'] = time.monotonic()

    # --- time ---------------------------------------------------------------------------------
    def now(self):
        return rospy.get_time()

    def start_lockstep(self):
        if self.lockstep is not None:
            self._t = self.lockstep.register()
            self._wait_clock(self._t)

    def _wait_clock(self, t):
        while rospy.get_time() < t - 1e-6 and not rospy.is_shutdown():
            time.sleep(0.0005)

    def sleep(self, dt):
        if self.lockstep is None:
            rospy.sleep(dt)
            return
        if self._t is None:
            self._t = rospy.get_time()
        target = self._t + dt
        self.lockstep.ack(max(0.0, target - self.lockstep.period))
        self._wait_clock(target)
        self._t = target

    def shutdown_requested(self):
        return rospy.is_shutdown()

    def start_requested(self):
        return self._start

    # --- reads --------------------------------------------------------------------------------
    def _get(self, key):
        with self._lock:
            return self._m.get(key)

    def optflow_position(self):
        m = self._get('optflow')
        if m is None:
            return None
        p = m.pose.pose.position
        return (p.x, p.y, p.z), m.header.stamp.to_sec()

    def odometry(self):
        m = self._get('odom')
        if m is None:
            return None
        p, q = m.pose.pose.position, m.pose.pose.orientation
        h = _yaw(q)
        diag = self._get('diag')
        if m.header.frame_id.endswith('brick_origin'):
            frame = P.BRICK
        else:                         # GPS or OPTFLOW (both in 'world'); diagnostics may lag
            frame = diag.active_estimator if diag is not None and \
                diag.active_estimator != P.BRICK else P.GPS
        v = m.twist.twist.linear
        c, s = math.cos(h), math.sin(h)            # body -> frame, heading only (level flight)
        return P.Odom((p.x, p.y, p.z), (c * v.x - s * v.y, s * v.x + c * v.y, v.z), h, frame,
                      m.header.stamp.to_sec())

    def uav_status(self):
        m = self._get('diag')
        return None if m is None else P.UavStatus(m.state, m.flying_normally, m.has_goal,
                                                  m.active_estimator)

    def gripper(self):
        m = self._get('gripper')
        return None if m is None else P.Gripper(m.magnet_on, (bool(m.hall[0]), bool(m.hall[1])),
                                                m.gripping)

    def mass(self):
        m = self._get('mass')
        return None if m is None else (m.mass, m.nominal_mass)

    def tilt_error(self):
        m = self._get('error')
        return None if m is None or not _finite(m.tilt_error) else m.tilt_error

    def brick(self):
        b = self._get('brick')
        return b if b is not None and b.stamp >= self._mode_t else None

    def place_spot(self):
        s = self._get('place')
        return s if s is not None and s.stamp >= self._mode_t else None

    def health(self):
        now = rospy.get_time()
        with self._lock:
            age = {k: now - self._rx[k] if k in self._rx else math.inf
                   for k in ('colour_info', 'depth_info', 'garmin', 'gripper')}
            bat = self._m.get('battery')
        return P.Health(age['colour_info'], age['depth_info'], age['garmin'], age['gripper'] < 1.0,
                        bat.voltage if bat is not None else math.nan)

    def arena_map(self):
        with self._lock:
            return self._map

    def arena_border(self):
        return self.border

    def team(self):
        out, now = {}, time.monotonic()
        with self._lock:
            for name, d in self._peers.items():
                hb, prog = d.get('hb'), d.get('progress')
                alive = hb is not None and now - d.get('t', -math.inf) < self.peer_timeout
                pos = (hb.position.x, hb.position.y, hb.position.z) if hb is not None and \
                    hb.has_position else None
                tgt = (hb.target.x, hb.target.y, hb.target.z) if hb is not None and \
                    hb.has_target else None
                fin = (prog.channel,) if prog is not None and prog.remaining == 0 else ()
                out[name] = P.Peer(name, alive, pos, tgt, hb.mission_state if hb else '',
                                   bool(hb is not None and hb.state == 'LANDED'
                                        and hb.mission_state in ('landed', 'elanded', 'S8_LAND')),
                                   fin)
        return out

    # --- commands -----------------------------------------------------------------------------
    def _call(self, key, *args):
        try:
            r = self.srv[key](*args)
        except (rospy.ServiceException, rospy.ROSException) as err:
            rospy.logwarn_throttle(2.0, '%s: %s failed: %s' % (self.name, self.srv[key].resolved_name, err))
            return False, str(err)
        if not r.success:
            rospy.logwarn_throttle(2.0, '%s: %s refused: %s' % (self.name, self.srv[key].resolved_name,
                                                               r.message))
        return bool(r.success), r.message

    def takeoff(self):
        return self._call('takeoff')

    def goto(self, position, heading):
        x, y, z = position
        r = Reference()
        r.position.x, r.position.y, r.position.z, r.heading = x, y, z, heading
        return self._call('reference', r)

    def trajectory(self, dt, points):
        return self._call('trajectory', self._trajectory_msg(dt, points))

    @staticmethod
    def _trajectory_msg(dt, points):
        m = TrajectoryReference(dt=float(dt))
        m.header.stamp = rospy.Time.now()
        for pos, h in points:
            r = Reference(heading=float(h))
            r.position.x, r.position.y, r.position.z = (float(v) for v in pos)
            m.points.append(r)
        return m

    def hover(self):
        return self._call('hover')

    def land_home(self):
        return self._call('land_home')

    def eland(self):
        return self._call('eland')

    def set_magnet(self, on):
        return self._call('magnet', bool(on))

    def set_estimator(self, name):
        return self._call('estimator', name)

    def set_constraints(self, name):
        return self._call('constraints', name)

    def set_detector(self, mode, colour=0, channel=0, layer=1, carried=0, heading=None):
        self._wanted = colour if mode == P.DET_GRASP else None
        self._mode_t = rospy.get_time()
        has = heading is not None and math.isfinite(heading)
        return self._call('detector', mode, colour, channel, layer, carried, has,
                          float(heading) if has else 0.0)

    def build_map(self):
        try:
            r = self.srv['map'](True)
        except (rospy.ServiceException, rospy.ROSException) as err:
            return None, str(err)
        if not r.success:
            return None, r.message
        self._on_map(r.map, 'own')
        return self.arena_map(), r.message or self._map_error

    # --- outputs ------------------------------------------------------------------------------
    def publish(self, status, target, plan_progress, predicted):
        stamp = rospy.Time.now()
        self.pub_state.publish(String(status.path))
        m = MissionStatus(uav_name=self.name, state=status.path, state_since=status.since,
                          item=status.item, message=status.message)
        m.header.stamp = stamp
        for k, v in status.counters.items():
            setattr(m, k, int(v))
        self.pub_status.publish(m)
        t = PointStamped()
        t.header.stamp, t.header.frame_id = stamp, 'world'
        t.point.x, t.point.y, t.point.z = target if target is not None else (math.nan,) * 3
        self.pub_target.publish(t)
        if plan_progress is not None and plan_progress != self._last_progress:
            self._last_progress = dict(plan_progress)
            pm = PlanProgress(uav_name=self.name, channel=int(plan_progress['channel']),
                              placed=list(plan_progress['placed']),
                              abandoned=list(plan_progress['abandoned']),
                              current=plan_progress['current'],
                              remaining=int(plan_progress['remaining']))
            pm.header.stamp = stamp
            self.pub_progress.publish(pm)
        if predicted is not None and predicted is not self._last_pred:
            self._last_pred = predicted
            self.pub_pred.publish(self._trajectory_msg(*predicted))


def _overrides():
    """~mission (nested overrides of config/mission.yaml) with the launch file's shortcuts
    ~uav2_waits, ~autostart, ~scan, ~max_items and ~gps_only (grasp.brick_estimator false) on
    top."""
    o = rospy.get_param('~mission', {}) or {}
    if not isinstance(o, dict):
        raise ValueError('~mission: expected a mapping of overrides, got %r' % (o,))
    st = dict(o.get('strategy') or {})
    for key, name in (('uav2_waits', 'uav2_waits'), ('scan', 'scan'), ('max_items', 'max_items')):
        if rospy.has_param('~' + key):
            st[name] = rospy.get_param('~' + key)
    if rospy.has_param('~autostart'):
        st['wait_start'] = not rospy.get_param('~autostart')
    out = dict(o, strategy=st)
    if rospy.has_param('~gps_only') and rospy.get_param('~gps_only') is True:
        out['grasp'] = dict(o.get('grasp') or {}, brick_estimator=False)
    return out


def main():
    rospy.init_node('mission')
    use_ros_logging()                 # before building: smach logs every state it adds
    try:
        ns_name = rospy.get_namespace().strip('/').split('/')[-1]
        name = rospy.get_param('~uav_name', ns_name) or ns_name
        names = list(rospy.get_param('~uav_names', ['uav1', 'uav2', 'uav3']))
        params = load_mission_params(rospy.get_param('~config', '') or None, _overrides())
        from wall_building.planning import load_planning_config
        scan, split, ps_kw = load_planning_config(rospy.get_param('~planning_config', '') or None)
        arena_file = rospy.get_param('~arena', '')
        pattern = border = given = None
        if arena_file:
            from wall_building.arena import load_arena
            arena = load_arena(arena_file)
            pattern, border = arena.pattern, np.asarray(arena.border, float)
            if rospy.get_param('~map_from_arena', False):
                from wall_building.planning import map_from_arena
                given = map_from_arena(arena)
        elif rospy.get_param('~map_from_arena', False):
            raise ValueError('~map_from_arena needs ~arena')
        period = params.timing.decision_period if rospy.get_param('~lockstep', False) else 0.0
        port = RosPort(name, names, pattern, border, given, period,
                       float(rospy.get_param('~peer_timeout', 1.5)))
        plan_file = rospy.get_param('~plan_file', '') or None
        if plan_file:
            plan_file = os.path.expanduser(plan_file)
        log = {'info': rospy.loginfo, 'warn': rospy.logwarn}
        sm, ctx = build_mission(port, params, uav_names=names, split_params=split,
                                plan_state_kw=ps_kw, plan_path=plan_file, scan_params=scan,
                                log=lambda level, text: log.get(level, rospy.loginfo)(text))
        viz_rate = float(rospy.get_param('~viz_rate', 1.0))
        if not viz_rate >= 0.0:
            raise ValueError('~viz_rate: expected a rate >= 0 Hz, got %r' % viz_rate)
    except (ValueError, OSError, KeyError) as err:
        rospy.logfatal('mission: %s' % err)
        raise SystemExit(2)
    viz = MissionViz(name, ctx, port, viz_rate)
    rospy.loginfo('%s: mission starting (uav2_waits=%s, lockstep=%s)' % (
        name, params.strategy.uav2_waits, bool(period)))
    port.start_lockstep()
    outcome = sm.execute()
    ctx.status.enter(outcome, port.now())
    port.publish(ctx.status, None, None, None)
    viz.publish(rospy.Time.now())
    rospy.loginfo('%s: mission ended: %s, counters %s' % (name, outcome, ctx.status.counters))
    if port.lockstep is not None:
        port.lockstep.close()
    # the node stays up after the mission: its diagnostics and markers keep telling the operator
    # how it ended (e.g. landed with bricks left) until the launch is stopped
    rospy.spin()
