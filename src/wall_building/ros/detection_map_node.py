"""The detection_map node: a thin ROS skin over ``mapping.DetectionMap`` (paper Sec. 5.4), one per
UAV, run in the UAV's namespace.

Subscribed topics
  detections (wall_building/DetectionArray): detections in the world frame (header.frame_id must
      be ~frame_id); NaN / unknown / out-of-frame input is dropped with a throttled warning.
  banned_locations (geometry_msgs/PointStamped): a failed grasp; bricks within ban_radius of it
      are removed and no longer fused.
  each of ~other_target_topics (geometry_msgs/PointStamped): another UAV's current target (via the
      relay); objects within other_target_radius of it are not fused; a NaN point clears it.
Published topics
  detection_map (wall_building/DetectionArray, at ~publish_rate): the hypotheses, with
      ``corrections`` (the topological mapper's input).
  detection_markers (visualization_msgs/MarkerArray, at ~marker_rate): one box per hypothesis.
Services
  closest_brick (wall_building/GetClosestBrick): the nearest brick hypothesis of a colour.
  ~clear (std_srvs/Trigger): forget all hypotheses.
Parameters (private)
  ~arena (str): arena file whose ``border`` bounds the objects, or ~border (list of [x, y] [m]);
      one of them is required.  ~frame_id (str, 'world').  ~publish_rate [Hz] (1.0).
  ~marker_rate [Hz] (1.0, 0 = off).  ~other_target_topics (list of str, []).
  ~config (str): mapping YAML (default: the package's config/mapping.yaml);
  ~detection_map (dict): overrides of its detection_map section (units in config/mapping.yaml).
"""
import math
import os
import sys
import threading
from collections import Counter

import numpy as np
import rospy
from geometry_msgs.msg import Point, PointStamped
from std_srvs.srv import Trigger, TriggerResponse
from visualization_msgs.msg import Marker, MarkerArray

from wall_building.arena import ArenaError, load_arena
from wall_building.mapping import (BRICK_TYPE_IDS, WALL, Detection, DetectionMap, load_mapping_params)
from wall_building.mapping.params import CONFIG_FILE
from wall_building.msg import Detection as DetectionMsg
from wall_building.msg import DetectionArray
from wall_building.srv import GetClosestBrick, GetClosestBrickResponse

from .conversions import quaternion_from_yaw

INVALID = ('not finite', 'unknown type', 'bad wall length')     # DetectionMap.check reasons
COLOURS_RGB = {'RED': (0.9, 0.1, 0.1), 'GREEN': (0.1, 0.8, 0.1), 'BLUE': (0.1, 0.3, 0.95),
               'ORANGE': (1.0, 0.55, 0.0), 'WALL': (0.55, 0.55, 0.6)}


def _package_config():
    try:
        import rospkg
        path = os.path.join(rospkg.RosPack().get_path('wall_building'), 'config', 'mapping.yaml')
        if os.path.exists(path):
            return path
    except Exception:                         # rospkg missing or package not on the path
        pass
    return CONFIG_FILE


def load_node_params(sections):
    """MappingParams from ~config (default: the package's config/mapping.yaml) with the node's
    private overrides ~<section> (dicts) for the given section names; ValueError names the key."""
    path = rospy.get_param('~config', '') or _package_config()
    overrides = {}
    for s in sections:
        v = rospy.get_param('~' + s, None)
        if v is not None:
            if not isinstance(v, dict):
                raise ValueError('~%s: expected a mapping of parameter overrides, got %r' % (s, v))
            overrides[s] = v
    return load_mapping_params(path, overrides)


def rate_param(name, default, lo, hi):
    v = rospy.get_param('~' + name, default)
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or not lo <= v <= hi:
        raise ValueError('~%s: %r [Hz] not in [%g, %g]' % (name, v, lo, hi))
    return float(v)


def detection_from_msg(m, stamp):
    """Core Detection of a wall_building/Detection (no validation: DetectionMap.check does it)."""
    return Detection(int(m.type), np.array([m.position.x, m.position.y, m.position.z], dtype=float),
                     float(m.heading), float(m.length), float(m.weight), int(m.source), stamp)


def object_to_msg(o):
    """wall_building/Detection of a mapping.MapObject (a hypothesis)."""
    return DetectionMsg(type=o.type, position=Point(*map(float, o.position)), heading=float(o.heading),
                        length=float(o.length), weight=1.0, source=DetectionMsg.FUSED,
                        corrections=int(o.corrections))


def box_marker(frame, stamp, ns, mid, xyz, heading, size, rgb, alpha):
    m = Marker(type=Marker.CUBE, action=Marker.ADD, ns=ns, id=int(mid))
    m.header.frame_id, m.header.stamp = frame, stamp
    m.pose.position = Point(*map(float, xyz))
    q = quaternion_from_yaw(heading)
    m.pose.orientation.x, m.pose.orientation.y, m.pose.orientation.z, m.pose.orientation.w = q
    m.scale.x, m.scale.y, m.scale.z = map(float, size)
    m.color.r, m.color.g, m.color.b = rgb
    m.color.a = float(alpha)
    return m


class DetectionMapNode:
    def __init__(self):
        self.params = load_node_params(['detection_map']).detection_map
        self.frame = rospy.get_param('~frame_id', 'world')
        if not isinstance(self.frame, str) or not self.frame:
            raise ValueError('~frame_id: expected a non-empty frame name, got %r' % (self.frame,))
        border = self._border()
        self.publish_rate = rate_param('publish_rate', 1.0, 0.01, 100.0)
        self.marker_rate = rate_param('marker_rate', 1.0, 0.0, 10.0)
        topics = rospy.get_param('~other_target_topics', [])
        if not isinstance(topics, list) or not all(isinstance(t, str) and t for t in topics):
            raise ValueError('~other_target_topics: expected a list of topic names, got %r' % (topics,))
        self.map = DetectionMap(self.params, border)
        self.lock = threading.Lock()
        self.rejected = Counter()
        self.marker_ids = set()
        self.pub_map = rospy.Publisher('detection_map', DetectionArray, queue_size=2)
        self.pub_markers = rospy.Publisher('detection_markers', MarkerArray, queue_size=2)
        self.subs = [rospy.Subscriber('detections', DetectionArray, self._on_detections, queue_size=50),
                     rospy.Subscriber('banned_locations', PointStamped, self._on_ban, queue_size=20)]
        self.subs += [rospy.Subscriber(t, PointStamped, self._on_target, callback_args=t, queue_size=5)
                      for t in topics]
        self.srvs = [rospy.Service('closest_brick', GetClosestBrick, self._closest),
                     rospy.Service('~clear', Trigger, self._clear)]
        self.timers = [rospy.Timer(rospy.Duration(1.0 / self.publish_rate), self._publish)]
        if self.params.merge_period > 0:
            self.timers.append(rospy.Timer(rospy.Duration(self.params.merge_period), self._merge))
        if self.marker_rate > 0:
            self.timers.append(rospy.Timer(rospy.Duration(1.0 / self.marker_rate), self._markers))
        rospy.loginfo('detection_map: frame %s, border with %d vertices, other UAV targets from %s',
                      self.frame, len(border), topics or 'nowhere')

    def _border(self):
        arena_file = rospy.get_param('~arena', '')
        if arena_file:
            return load_arena(arena_file).border
        border = rospy.get_param('~border', None)
        try:
            b = np.asarray(border, dtype=float)
        except (TypeError, ValueError):
            b = None
        if b is None or b.ndim != 2 or b.shape[1] != 2 or len(b) < 3 or not np.all(np.isfinite(b)):
            raise ValueError('~arena (arena file) or ~border (list of >= 3 [x, y] [m]) required, '
                             'got ~border=%r' % (border,))
        return b

    # --- callbacks -----------------------------------------------------------------------------
    def _on_detections(self, msg):
        if msg.header.frame_id != self.frame:
            rospy.logwarn_throttle(10.0, 'detection_map: dropped detections in frame %r (expected %r)',
                                   msg.header.frame_id, self.frame)
            return
        t = msg.header.stamp.to_sec()
        dets = [detection_from_msg(m, t) for m in msg.detections]
        with self.lock:
            res = self.map.add(dets, now=rospy.Time.now().to_sec())
            self.rejected.update(res.rejected)
        bad = {k: v for k, v in res.rejected.items() if k in INVALID}
        if bad:
            rospy.logwarn_throttle(10.0, 'detection_map: invalid detections dropped: %s', bad)

    def _on_ban(self, msg):
        p = msg.point
        if not all(math.isfinite(v) for v in (p.x, p.y)):
            rospy.logwarn_throttle(10.0, 'detection_map: ignored a non-finite banned location')
            return
        with self.lock:
            n = self.map.ban([p.x, p.y])
        rospy.loginfo('detection_map: banned (%.2f, %.2f), %d brick hypotheses removed', p.x, p.y, n)

    def _on_target(self, msg, topic):
        p = msg.point
        xy = [p.x, p.y] if math.isfinite(p.x) and math.isfinite(p.y) else None
        with self.lock:
            self.map.set_other_target(topic, xy, msg.header.stamp.to_sec())

    def _closest(self, req):
        if req.type not in BRICK_TYPE_IDS:
            return GetClosestBrickResponse(found=False, message='type %d is not a brick type' % req.type)
        if not (math.isfinite(req.position.x) and math.isfinite(req.position.y)):
            return GetClosestBrickResponse(found=False, message='non-finite position')
        with self.lock:
            r = self.map.closest_brick(req.type, [req.position.x, req.position.y], req.min_corrections)
        if r is None:
            return GetClosestBrickResponse(found=False, message='no %s brick with >= %d corrections'
                                           % (BRICK_TYPE_IDS[req.type], req.min_corrections))
        b = object_to_msg(r[0])
        b.header.frame_id, b.header.stamp = self.frame, rospy.Time.from_sec(max(0.0, r[0].stamp))
        return GetClosestBrickResponse(found=True, brick=b, distance=r[1])

    def _clear(self, _req):
        with self.lock:
            n = len(self.map)
            self.map.clear()
        return TriggerResponse(success=True, message='removed %d hypotheses' % n)

    # --- timers --------------------------------------------------------------------------------
    def _merge(self, _evt):
        with self.lock:
            self.map.merge()

    def _publish(self, _evt):
        with self.lock:
            objs = self.map.objects()
            counts = self.map.counts()
            rejected, self.rejected = self.rejected, Counter()
        out = DetectionArray(detections=[object_to_msg(o) for o in objs])
        out.header.frame_id, out.header.stamp = self.frame, rospy.Time.now()
        self.pub_map.publish(out)
        if rejected:
            rospy.loginfo_throttle(30.0, 'detection_map: %d hypotheses %s; rejected since last: %s',
                                   len(objs), counts, dict(rejected))

    def _markers(self, _evt):
        if self.pub_markers.get_num_connections() == 0:
            return
        with self.lock:
            objs = self.map.objects()
        now, arr, ids = rospy.Time.now(), MarkerArray(), set()
        for o in objs:
            name = BRICK_TYPE_IDS.get(o.type, 'WALL')
            alpha = 0.25 + 0.75 * min(1.0, o.corrections / 6.0)
            if o.type == WALL:
                m = box_marker(self.frame, now, 'walls', o.id, o.position, o.heading,
                               (max(o.length, 0.05), 0.3, 0.1), COLOURS_RGB[name], alpha)
            else:
                m = box_marker(self.frame, now, 'bricks', o.id, o.position, o.heading,
                               (o.length, 0.2, 0.2), COLOURS_RGB[name], alpha)
            ids.add((m.ns, m.id))
            arr.markers.append(m)
        for ns, mid in self.marker_ids - ids:
            gone = Marker(ns=ns, id=mid, action=Marker.DELETE)
            gone.header.frame_id, gone.header.stamp = self.frame, now
            arr.markers.append(gone)
        self.marker_ids = ids
        self.pub_markers.publish(arr)


def main():
    rospy.init_node('detection_map')
    try:
        DetectionMapNode()
    except (ValueError, ArenaError) as e:
        rospy.logfatal('detection_map: %s', e)
        sys.exit(1)
    rospy.spin()
