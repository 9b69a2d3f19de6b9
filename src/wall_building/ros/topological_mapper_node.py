"""The topological_mapper node: a thin ROS skin over ``mapping.build_arena_map`` (paper Sec. 5.5),
run on the scanning UAV next to its detection_map node.

Subscribed topics
  detection_map (wall_building/DetectionArray): the detection map's hypotheses (with corrections).
Published topics (latched)
  arena_map (wall_building/ArenaMap): the map, shared with the team (Sec. 4.2).
  map_markers (visualization_msgs/MarkerArray): channels 'wall 0'..'wall 3', brick lines, stack.
Services
  get_arena_map (wall_building/GetArenaMap): rebuild=true builds the map from the latest detection
      map (end of the scan), publishes it and writes ~map_file; false returns the last map.  A
      map that cannot be trusted is refused with the reason (success=false, empty map), never
      guessed.
Parameters (private)
  ~source_uav (str, default: this namespace's last name), ~frame_id (str, 'world'),
  ~map_file (str, '' = do not write), ~reload (bool, true): at start, publish the map in ~map_file
      when it exists (a restart does not scan again),
  ~arena (str, ''): arena file whose take-off area is excluded from the brick stacks,
  ~config (str): mapping YAML (default: the package's config/mapping.yaml); ~bricks, ~walls
      (dicts): overrides of those sections (units in config/mapping.yaml).
"""
import math
import os
import sys
import threading

import numpy as np
import rospy
from geometry_msgs.msg import Point, Point32, Polygon
from visualization_msgs.msg import Marker, MarkerArray

from wall_building.arena import ArenaError, load_arena
from wall_building.mapping import (TYPE_OF_COLOUR, ArenaMapError, MapObject, MappingError,
                                   build_arena_map, load_map, save_map)
from wall_building.msg import ArenaMap as ArenaMapMsg
from wall_building.msg import BrickLine as BrickLineMsg
from wall_building.msg import DetectionArray, MapChannel as MapChannelMsg
from wall_building.srv import GetArenaMap, GetArenaMapResponse

from .detection_map_node import COLOURS_RGB, box_marker, load_node_params


def objects_from_msg(msg):
    """MapObjects of a DetectionArray of hypotheses; non-finite entries are skipped."""
    out, stamp = [], msg.header.stamp.to_sec()
    for k, d in enumerate(msg.detections):
        v = (d.position.x, d.position.y, d.position.z, d.heading, d.length)
        if all(math.isfinite(x) for x in v):
            out.append(MapObject(k, int(d.type), np.array(v[:3]), float(d.heading), float(d.length),
                                 int(d.corrections), stamp))
    return out


def map_to_msg(amap, frame):
    """wall_building/ArenaMap of a mapping.ArenaMap."""
    m = ArenaMapMsg(source_uav=amap.source_uav)
    m.header.frame_id, m.header.stamp = frame, rospy.Time.from_sec(max(0.0, amap.stamp))
    m.channels = [MapChannelMsg(index=c.index, center=Point(c.center[0], c.center[1], c.z),
                                heading=c.heading, length=c.length) for c in amap.channels]
    m.lines = [BrickLineMsg(type=TYPE_OF_COLOUR[ln.colour], center=Point(ln.center[0], ln.center[1], 0.0),
                            heading=ln.heading, length=ln.length, count=ln.count) for ln in amap.lines]
    st = amap.uav_stack
    m.uav_stack = Polygon([Point32(float(x), float(y), 0.0) for x, y in st.polygon()])
    m.uav_stack_center = Point(float(st.center[0]), float(st.center[1]), 0.0)
    m.uav_stack_heading = float(st.heading)
    return m


def _line(frame, stamp, ns, mid, pts, rgb, width, kind=Marker.LINE_STRIP):
    m = Marker(type=kind, action=Marker.ADD, ns=ns, id=mid)
    m.header.frame_id, m.header.stamp = frame, stamp
    m.pose.orientation.w = 1.0
    m.scale.x = width
    if kind == Marker.ARROW:
        m.scale.y, m.scale.z = 3 * width, 6 * width          # head diameter, head length [m]
    m.color.r, m.color.g, m.color.b = rgb
    m.color.a = 1.0
    m.points = [Point(float(x), float(y), float(z)) for x, y, z in pts]
    return m


def map_markers(amap, frame):
    """MarkerArray of a mapping.ArenaMap (Fig. 22b): channels, their labels, brick lines, stack."""
    now, arr = rospy.Time.now(), MarkerArray()
    arr.markers.append(Marker(action=Marker.DELETEALL))
    for c in amap.channels:
        z = c.z if c.z > 0 else 1.7
        rgb = COLOURS_RGB['ORANGE'] if c.index == 3 else COLOURS_RGB['WALL']
        arr.markers.append(box_marker(frame, now, 'channels', c.index, (c.center[0], c.center[1], 0.5 * z),
                                      c.heading, (c.length, 0.3, z), rgb, 0.8))
        t = Marker(type=Marker.TEXT_VIEW_FACING, action=Marker.ADD, ns='labels', id=c.index,
                   text='wall %d' % c.index)
        t.header.frame_id, t.header.stamp = frame, now
        t.pose.position = Point(float(c.center[0]), float(c.center[1]), z + 0.8)
        t.pose.orientation.w, t.scale.z = 1.0, 0.6
        t.color.r = t.color.g = t.color.b = t.color.a = 1.0
        arr.markers.append(t)
        a, b = c.start, c.end
        arr.markers.append(_line(frame, now, 'directions', c.index,
                                 [(a[0], a[1], z + 0.05), (b[0], b[1], z + 0.05)], (1.0, 1.0, 1.0), 0.05,
                                 Marker.ARROW))
    for k, ln in enumerate(amap.lines):
        u = np.array([math.cos(ln.heading), math.sin(ln.heading)]) * 0.5 * ln.length
        a, b = ln.center - u, ln.center + u
        arr.markers.append(_line(frame, now, 'brick_lines', k, [(a[0], a[1], 0.3), (b[0], b[1], 0.3)],
                                 COLOURS_RGB[ln.colour], 0.1))
    poly = amap.uav_stack.polygon()
    ring = [(x, y, 0.05) for x, y in np.vstack([poly, poly[:1]])]
    arr.markers.append(_line(frame, now, 'uav_stack', 0, ring, (1.0, 1.0, 0.2), 0.08))
    return arr


class TopologicalMapperNode:
    def __init__(self):
        self.params = load_node_params(['bricks', 'walls'])
        self.frame = rospy.get_param('~frame_id', 'world')
        if not isinstance(self.frame, str) or not self.frame:
            raise ValueError('~frame_id: expected a non-empty frame name, got %r' % (self.frame,))
        self.source = rospy.get_param('~source_uav', rospy.get_namespace().strip('/').split('/')[-1])
        if not isinstance(self.source, str):
            raise ValueError('~source_uav: expected a string, got %r' % (self.source,))
        self.map_file = rospy.get_param('~map_file', '')
        if not isinstance(self.map_file, str):
            raise ValueError('~map_file: expected a path string, got %r' % (self.map_file,))
        reload_map = rospy.get_param('~reload', True)
        if not isinstance(reload_map, bool):
            raise ValueError('~reload: expected true or false, got %r' % (reload_map,))
        arena_file = rospy.get_param('~arena', '')
        self.exclusions = [load_arena(arena_file).takeoff_polygon()] if arena_file else []
        self.lock = threading.Lock()
        self.latest = None                        # last DetectionArray of hypotheses
        self.amap = None
        self.pub_map = rospy.Publisher('arena_map', ArenaMapMsg, queue_size=1, latch=True)
        self.pub_markers = rospy.Publisher('map_markers', MarkerArray, queue_size=1, latch=True)
        self.sub = rospy.Subscriber('detection_map', DetectionArray, self._on_map, queue_size=1)
        self.srv = rospy.Service('get_arena_map', GetArenaMap, self._get)
        if reload_map and self.map_file and os.path.exists(self.map_file):
            self.amap = load_map(self.map_file)       # ArenaMapError: refuse to start
            self._publish()
            rospy.loginfo('topological_mapper: reloaded the map of %s from %s', self.amap.source_uav,
                          self.map_file)

    def _on_map(self, msg):
        if msg.header.frame_id != self.frame:
            rospy.logwarn_throttle(10.0, 'topological_mapper: dropped a detection map in frame %r '
                                   '(expected %r)', msg.header.frame_id, self.frame)
            return
        with self.lock:
            self.latest = msg

    def _publish(self):
        self.pub_map.publish(map_to_msg(self.amap, self.frame))
        self.pub_markers.publish(map_markers(self.amap, self.frame))

    def build(self):
        """Build, publish and save the map from the latest detection map; returns (ok, message)."""
        with self.lock:
            msg = self.latest
        if msg is None:
            return False, 'no detection map received yet on %s' % self.sub.resolved_name
        try:
            amap = build_arena_map(objects_from_msg(msg), self.params, self.source, self.exclusions)
        except MappingError as e:
            rospy.logerr('topological_mapper: no map: %s', e)
            return False, str(e)
        self.amap = amap
        for w in amap.warnings:
            rospy.logwarn('topological_mapper: %s', w)
        self._publish()
        if self.map_file:
            try:
                save_map(amap, self.map_file)
            except OSError as e:
                rospy.logerr('topological_mapper: cannot write %s: %s', self.map_file, e)
                return True, 'map built; not written to %s: %s' % (self.map_file, e)
        return True, '; '.join(['map built from %d hypotheses' % len(msg.detections)] + amap.warnings)

    def _get(self, req):
        if req.rebuild:
            ok, text = self.build()
        else:
            ok, text = self.amap is not None, 'last map' if self.amap is not None else 'no map built yet'
        if not ok:
            return GetArenaMapResponse(success=False, message=text)
        return GetArenaMapResponse(success=True, message=text, map=map_to_msg(self.amap, self.frame))


def main():
    rospy.init_node('topological_mapper')
    try:
        TopologicalMapperNode()
    except (ValueError, ArenaError, ArenaMapError) as e:
        rospy.logfatal('topological_mapper: %s', e)
        sys.exit(1)
    rospy.spin()
