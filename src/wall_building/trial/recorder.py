"""ROS adapter that fills an evaluation.TrialRecord from a running trial (no evaluation logic here).

Subscribed (per UAV ``<u>``; every name relative, resolved in the runner's namespace):

* ``sim/events`` (SimEvent), ``sim/<u>/ground_truth`` (Odometry), ``<u>/control_manager/diagnostics``,
  ``<u>/gripper/state``;
* ``sim/world_state`` as raw bytes: only the stamp (bytes 4-12 of the message: seq, secs, nsecs) is
  read per message; one message per ``world_period`` [s sim] is deserialised into a brick snapshot
  and republished on ``trial/world_state`` (so the bag holds the truth at that rate, not 200 Hz);
* ``<u>/mission/state`` (std_msgs/String), ``<u>/mission/status`` (any message type: its numeric,
  bool and string fields become the counters; the type is looked up on the master once the
  mission advertises it), ``<u>/mission/plan_progress`` (PlanProgress), ``<u>/arena_map``
  (ArenaMap), ``<u>/detection_map`` and, when ``detections`` is true, ``<u>/detections``
  (DetectionArray; subscribing makes the detectors and cameras work).

Callbacks run on rospy's threads; every access to the record holds ``self.lock``.
"""
import math
import struct
import threading

import roslib.message
import rospy
from nav_msgs.msg import Odometry
from std_msgs.msg import String

from wall_building.msg import (ArenaMap, ControlDiagnostics, DetectionArray, GripperState, PlanProgress,
                               SimEvent, WorldState)

BRICK_COLOUR = {1: 'RED', 2: 'GREEN', 3: 'BLUE', 4: 'ORANGE'}
BODY_STATE = {0: 'STATIC', 1: 'RESTING', 2: 'FALLING', 3: 'ATTACHED', 4: 'FLYING', 5: 'CRASHED'}


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def bricks_of(msg):
    """Brick dicts (evaluation record format) of a WorldState."""
    out = []
    for b in msg.bodies:
        colour = BRICK_COLOUR.get(b.type)
        if colour is None:
            continue
        p = b.pose.position
        out.append({'id': b.name, 'colour': colour, 'state': BODY_STATE.get(b.state, str(b.state)),
                    'center': (p.x, p.y, p.z), 'heading': yaw_of(b.pose.orientation),
                    'attached_to': b.attached_to})
    return out


def map_dict(msg):
    """ArenaMap message -> dict in arena_map_io.map_to_dict format."""
    chans = sorted(msg.channels, key=lambda c: c.index)
    pts = [(p.x, p.y) for p in msg.uav_stack.points]
    if len(pts) == 4:
        size = [math.dist(pts[0], pts[1]), math.dist(pts[1], pts[2])]
        if size[0] < size[1]:
            size.reverse()
    else:
        size = [0.0, 0.0]
    return {'frame': 'world', 'source_uav': msg.source_uav, 'stamp': msg.header.stamp.to_sec(),
            'uav_wall': [{'center': [c.center.x, c.center.y], 'heading': c.heading} for c in chans],
            'uav_stack': {'center': [msg.uav_stack_center.x, msg.uav_stack_center.y],
                          'heading': msg.uav_stack_heading},
            'uav_stack_size': size,
            'channel_lengths': [c.length for c in chans],
            'channel_heights': [c.center.z for c in chans],
            'brick_lines': {BRICK_COLOUR.get(ln.type, str(ln.type)):
                            {'center': [ln.center.x, ln.center.y], 'heading': ln.heading,
                             'length': ln.length, 'count': int(ln.count)} for ln in msg.lines},
            'warnings': []}


def counters_of(msg, prefix=''):
    """Flat {field: value} of a message's numeric, bool and string fields (headers skipped)."""
    out = {}
    for name, typ in zip(msg.__slots__, msg._slot_types):
        v = getattr(msg, name)
        if typ == 'std_msgs/Header':
            continue
        if isinstance(v, (bool, int, float, str)):
            out[prefix + name] = v
        elif hasattr(v, '__slots__') and not prefix:
            out.update(counters_of(v, name + '.'))
        elif isinstance(v, (list, tuple)) and all(isinstance(x, (int, float, str)) for x in v):
            out[prefix + name] = list(v)
    return out


class Recorder:
    def __init__(self, record, uavs, detections=True, world_period=0.5):
        self.rec, self.uavs = record, list(uavs)
        self.lock = threading.Lock()
        self.world_period = float(world_period)
        self.next_world = 0.0
        self.latest_world = None          # (t, raw bytes) of the newest world state
        self.plan = {}
        self.world_states = 0
        self.pub_world = rospy.Publisher('trial/world_state', WorldState, queue_size=2)
        self.subs = [rospy.Subscriber('sim/events', SimEvent, self._event, queue_size=1000),
                     rospy.Subscriber('sim/world_state', rospy.AnyMsg, self._world, queue_size=5,
                                      buff_size=1 << 22)]
        self.status_subs = {}
        for u in self.uavs:
            ns = u + '/'
            self.subs += [
                rospy.Subscriber('sim/' + ns + 'ground_truth', Odometry, self._pose, u, queue_size=20),
                rospy.Subscriber(ns + 'control_manager/diagnostics', ControlDiagnostics, self._diag, u,
                                 queue_size=20),
                rospy.Subscriber(ns + 'gripper/state', GripperState, self._gripper, u, queue_size=20),
                rospy.Subscriber(ns + 'mission/state', String, self._mission_state, u, queue_size=50),
                rospy.Subscriber(ns + 'mission/plan_progress', PlanProgress, self._plan, u, queue_size=5),
                rospy.Subscriber(ns + 'arena_map', ArenaMap, self._map, u, queue_size=2),
                rospy.Subscriber(ns + 'detection_map', DetectionArray, self._det_map, u, queue_size=2)]
            if detections:
                self.subs.append(rospy.Subscriber(ns + 'detections', DetectionArray, self._dets, u,
                                                  queue_size=50))

    # --- callbacks -------------------------------------------------------------------------
    def _event(self, m):
        with self.lock:
            self.rec.add_event(m.header.stamp.to_sec(), m.kind, m.uav, m.other, m.value, m.text)

    def _world(self, raw):
        buff = raw._buff
        if len(buff) < 12:
            return
        secs, nsecs = struct.unpack_from('<II', buff, 4)
        t = secs + 1e-9 * nsecs
        self.latest_world = (t, buff)
        if t + 1e-9 >= self.next_world:
            self.next_world = t + self.world_period
            self.sample_world()

    def sample_world(self):
        """Deserialise the newest world state into a brick snapshot (also called at the end)."""
        if self.latest_world is None:
            return False
        t, buff = self.latest_world
        msg = WorldState()
        try:
            msg.deserialize(buff)
        except Exception as e:       # a truncated message: skip it, keep the last good one
            rospy.logwarn_throttle(10.0, 'trial recorder: bad world state: %s', e)
            return False
        with self.lock:
            self.rec.set_bricks(t, bricks_of(msg))
            self.world_states += 1
        self.pub_world.publish(msg)
        return True

    def _pose(self, m, u):
        p = m.pose.pose.position
        with self.lock:
            self.rec.add_pose(u, m.header.stamp.to_sec(), p.x, p.y, p.z)

    def _diag(self, m, u):
        with self.lock:
            self.rec.add_control_state(u, m.header.stamp.to_sec(), m.state)

    def _gripper(self, m, u):
        with self.lock:
            self.rec.add_magnet(u, m.header.stamp.to_sec(), m.magnet_on)

    def _mission_state(self, m, u):
        with self.lock:
            self.rec.add_mission_state(u, rospy.get_time(), m.data)

    def _status(self, m, u):
        with self.lock:
            self.rec.set_mission_status(u, rospy.get_time(), counters_of(m))

    def _plan(self, m, u):
        with self.lock:
            self.plan[u] = {'channel': m.channel, 'placed': list(m.placed),
                            'abandoned': list(m.abandoned), 'current': m.current,
                            'remaining': m.remaining, 'stamp': m.header.stamp.to_sec()}

    def _map(self, m, u):
        with self.lock:
            self.rec.set_map(u, rospy.get_time(), map_dict(m))

    def _dets(self, m, u):
        with self.lock:
            self.rec.add_detections(u, m.header.stamp.to_sec(),
                                    [(d.type, d.position.x, d.position.y, d.position.z)
                                     for d in m.detections])

    def _det_map(self, m, u):
        with self.lock:
            self.rec.set_detection_map(u, m.header.stamp.to_sec(), [
                (d.type, d.position.x, d.position.y, d.position.z, d.heading, d.length, d.corrections)
                for d in m.detections])

    # --- mission status of an unknown type ---------------------------------------------------
    def find_status_topics(self, published):
        """Subscribe to <u>/mission/status with the type the mission advertises.
        published: [(topic, type)] from the master."""
        for topic, typ in published:
            for u in self.uavs:
                if u in self.status_subs or topic.rstrip('/') != rospy.resolve_name(u + '/mission/status'):
                    continue
                cls = roslib.message.get_message_class(typ)
                if cls is None:
                    rospy.logwarn('trial recorder: unknown message type %s of %s', typ, topic)
                    continue
                self.status_subs[u] = rospy.Subscriber(topic, cls, self._status, u, queue_size=5)

    def snapshot(self):
        """(sim time, {uav: control state}, {uav: mission state}, crashed uavs, bricks) now."""
        with self.lock:
            crashed = {e['uav'] for e in self.rec.events_of('CRASH')}
            return (self.rec.t_last, {u: self.rec.control_state(u) for u in self.uavs},
                    {u: self.rec.mission_state(u) for u in self.uavs}, crashed,
                    list(self.rec.bricks['bricks']) if self.rec.bricks else [])

    def close(self):
        for s in self.subs + list(self.status_subs.values()):
            s.unregister()
        self.pub_world.unregister()
