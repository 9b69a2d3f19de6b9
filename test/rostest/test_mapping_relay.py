#!/usr/bin/env python3
"""rostest (mapping_relay.test): launch/mapping.launch and launch/relay.launch of three UAVs in the
default single-master simulation, without cameras.

Fed: synthetic scanning detections of the arena (test/python/mapping_synth.py: the true
channels, stacks and UGV walls seen along a zig-zag, with noise) on uav1/detections.
Checked:
* uav1's detection map fuses them and its topological mapper builds the arena map on request;
  the map matches the truth (mapping.evaluation: W order, UAV stack, channel centres);
* the latched map reaches uav2 and uav3 through the relays as relay/uav1/arena_map, byte for
  byte;
* uav2's target (mission/target) reaches uav1 and uav3 as relay/uav2/mission/target, and uav1's
  detection map, wired to that relay name, drops objects within 5 m of it and keeps others;
* no node of one UAV subscribes to a topic in another UAV's namespace (the UAVs talk only through
  the relays).
"""
import io
import math
import sys
import threading
import time
import unittest

import rosgraph
import rospy
import rostest
from geometry_msgs.msg import Point, PointStamped

from wall_building.arena import load_arena
from wall_building.mapping import ArenaMap, BrickLine, MapChannel, StackMap, TYPE_OF_COLOUR
from wall_building.mapping.detection_map import BRICK_TYPE_IDS
from wall_building.mapping.evaluation import evaluate_map
from wall_building.msg import ArenaMap as ArenaMapMsg
from wall_building.msg import Detection, DetectionArray
from wall_building.srv import GetArenaMap

UAVS = ('uav1', 'uav2', 'uav3')
FEED_RATE = 100.0        # [Hz real] synthetic frames (the detection map's queue holds 50)


def wait_for(pred, timeout, step=0.05):
    end = time.monotonic() + timeout
    while time.monotonic() < end and not rospy.is_shutdown():
        if pred():
            return True
        time.sleep(step)
    return pred()


def amap_from_msg(m):
    """mapping.ArenaMap of a wall_building/ArenaMap message (for mapping.evaluation)."""
    import numpy as np
    chans = [MapChannel(c.index, np.array([c.center.x, c.center.y]), c.heading, c.length, c.center.z)
             for c in m.channels]
    lines = [BrickLine(BRICK_TYPE_IDS[ln.type], np.array([ln.center.x, ln.center.y]), ln.heading,
                       ln.length, ln.count) for ln in m.lines]
    st = StackMap(np.array([m.uav_stack_center.x, m.uav_stack_center.y]), m.uav_stack_heading,
                  np.array([8.0, 4.0]))
    return ArenaMap(chans, lines, st, m.source_uav)


def serialized(msg):
    buf = io.BytesIO()
    msg.serialize(buf)
    return buf.getvalue()


def to_msg(dets, stamp):
    out = DetectionArray()
    out.header.frame_id, out.header.stamp = 'world', stamp
    for d in dets:
        out.detections.append(Detection(type=d.type, position=Point(*map(float, d.position)),
                                        heading=float(d.heading), length=float(d.length),
                                        weight=float(d.weight), source=int(d.source)))
    return out


def empty_spots(arena):
    """(target, near, far) [m]: a spot for uav2's target and two probe spots 2 m and 9 m east of
    it, all well inside the border and >= 2 m from every brick, channel and UGV wall."""
    import numpy as np
    things = [b.center[:2] for b in arena.bricks()]
    for c in list(arena.channels) + list(arena.ugv_walls):
        u = np.array([math.cos(c.heading), math.sin(c.heading)])
        length = float(c.length)
        things += [c.center[:2] + s * u for s in np.linspace(-0.5 * length, 0.5 * length, 9)]
    things = np.array(things)
    lo, hi = arena.border.min(axis=0), arena.border.max(axis=0)
    for x in np.arange(lo[0] + 3.0, hi[0] - 12.0, 1.0):
        for y in np.arange(lo[1] + 3.0, hi[1] - 3.0, 1.0):
            spots = [np.array([x, y]), np.array([x + 2.0, y]), np.array([x + 9.0, y])]
            if all(arena.contains(q, 3.0) and np.min(np.hypot(*(things - q).T)) >= 2.0 for q in spots):
                return [tuple(map(float, q)) for q in spots]
    raise AssertionError('no empty spots in the arena for the target test')


class Latest:
    def __init__(self):
        self.lock, self.msgs = threading.Lock(), {}

    def cb(self, key):
        def f(msg):
            with self.lock:
                self.msgs.setdefault(key, []).append(msg)
        return f

    def last(self, key):
        with self.lock:
            v = self.msgs.get(key)
            return v[-1] if v else None


class TestMappingRelay(unittest.TestCase):
    def test_map_and_targets_through_the_relay(self):
        sys.path.insert(0, rospy.get_param('~synth_dir'))
        from mapping_synth import ScanConfig, frames
        arena = load_arena(rospy.get_param('~arena'))
        got = Latest()
        for u in ('uav2', 'uav3'):
            rospy.Subscriber('/%s/relay/uav1/arena_map' % u, ArenaMapMsg, got.cb((u, 'map')), queue_size=5)
        for u in ('uav1', 'uav3'):
            rospy.Subscriber('/%s/relay/uav2/mission/target' % u, PointStamped, got.cb((u, 'target')),
                             queue_size=20)
        rospy.Subscriber('/uav1/arena_map', ArenaMapMsg, got.cb(('uav1', 'map')), queue_size=5)
        rospy.Subscriber('/uav1/detection_map', DetectionArray, got.cb(('uav1', 'dmap')), queue_size=5)
        pub_det = rospy.Publisher('/uav1/detections', DetectionArray, queue_size=100)
        pub_target = rospy.Publisher('/uav2/mission/target', PointStamped, queue_size=5)
        build = rospy.ServiceProxy('/uav1/get_arena_map', GetArenaMap)
        build.wait_for_service(timeout=60.0)
        self.assertTrue(wait_for(lambda: pub_det.get_num_connections() > 0 and
                                 pub_target.get_num_connections() > 0, 60.0), 'detection map / relay not up')
        self.assertTrue(wait_for(lambda: got.last(('uav1', 'dmap')) is not None, 30.0), 'no detection map output')

        # --- the scan: every non-empty synthetic frame, paced ---
        n = 0
        for _, dets in frames(arena, ScanConfig(), seed=5):
            if dets:
                pub_det.publish(to_msg(dets, rospy.Time.now()))
                n += 1
                time.sleep(1.0 / FEED_RATE)
        t_fed = rospy.Time.now().to_sec()
        self.assertGreater(n, 100)
        # the detection map publishes (1 Hz) and merges (every 2 s) after the last frame
        self.assertTrue(wait_for(lambda: got.last(('uav1', 'dmap')).header.stamp.to_sec() > t_fed + 2.5, 30.0))
        dmap = got.last(('uav1', 'dmap'))
        walls = [d for d in dmap.detections if d.type == Detection.WALL and d.corrections > 0]
        self.assertGreaterEqual(len(walls), 4, 'wall hypotheses: %d' % len(walls))

        # --- the arena map on uav1, checked against the truth ---
        r = build(rebuild=True)
        self.assertTrue(r.success, r.message)
        ev = evaluate_map(amap_from_msg(r.map), arena)
        self.assertTrue(ev.w_order_correct, ev)
        self.assertTrue(ev.uav_stack_correct, ev)
        self.assertLess(max(ev.channel_center_error_m), 0.3, ev.channel_center_error_m)
        self.assertEqual(sorted(ev.brick_line_error_m), ['BLUE', 'GREEN', 'ORANGE', 'RED'])
        self.assertEqual(ev.missing_lines, [])

        # --- ... is published on uav1 and reaches uav2 and uav3 through the relays, unchanged ---
        self.assertTrue(wait_for(lambda: got.last(('uav1', 'map')) is not None, 10.0))
        published = got.last(('uav1', 'map'))
        r.map.header.seq = published.header.seq          # the publisher numbers its messages
        self.assertEqual(serialized(published), serialized(r.map))
        for u in ('uav2', 'uav3'):
            self.assertTrue(wait_for(lambda: got.last((u, 'map')) is not None, 20.0), '%s got no map' % u)
            self.assertEqual(serialized(got.last((u, 'map'))), serialized(published), u)

        # --- uav2's target reaches uav1 and uav3, and uav1's detection map honours it ---
        target, near, far = empty_spots(arena)
        stop = threading.Event()

        def keep_publishing():
            while not stop.is_set() and not rospy.is_shutdown():
                m = PointStamped()
                m.header.frame_id, m.header.stamp = 'world', rospy.Time.now()
                m.point = Point(target[0], target[1], 4.0)
                pub_target.publish(m)
                time.sleep(0.1)
        th = threading.Thread(target=keep_publishing, daemon=True)
        th.start()
        try:
            for u in ('uav1', 'uav3'):
                self.assertTrue(wait_for(lambda: got.last((u, 'target')) is not None, 20.0),
                                '%s got no target of uav2' % u)
                p = got.last((u, 'target')).point
                self.assertAlmostEqual(p.x, target[0], places=6)
                self.assertAlmostEqual(p.y, target[1], places=6)
            time.sleep(1.0)          # uav1's detection map has the target too (same relay output)
            # an ORANGE brick seen 2 m from uav2's target and one 9 m from it, ten times each
            probe = {'near': near, 'far': far}
            for _ in range(10):
                dets = []
                for xy in probe.values():
                    dets.append(Detection(type=TYPE_OF_COLOUR['ORANGE'], position=Point(xy[0], xy[1], 0.1),
                                          heading=0.3, length=0.0, weight=1.0, source=Detection.COLOUR))
                m = DetectionArray(detections=dets)
                m.header.frame_id, m.header.stamp = 'world', rospy.Time.now()
                pub_det.publish(m)
                time.sleep(0.05)
            t_probe = rospy.Time.now().to_sec()
            self.assertTrue(wait_for(lambda: got.last(('uav1', 'dmap')).header.stamp.to_sec() > t_probe + 1.2, 20.0))
            dmap = got.last(('uav1', 'dmap'))

            def orange_near(xy):
                return [d for d in dmap.detections if d.type == Detection.BRICK_ORANGE and
                        math.hypot(d.position.x - xy[0], d.position.y - xy[1]) < 0.3]
            self.assertEqual(orange_near(probe['near']), [], 'fused within 5 m of uav2\'s target')
            kept = orange_near(probe['far'])
            self.assertEqual(len(kept), 1, kept)
            self.assertGreaterEqual(kept[0].corrections, 9)
        finally:
            stop.set()
            th.join(2.0)

        # --- the UAVs share nothing but through the relays ---
        _, subs, _ = rosgraph.Master(rospy.get_name()).getSystemState()
        crossing = []
        for topic, nodes in subs:
            owner = topic.strip('/').split('/')[0]
            for node in nodes:
                ns = node.strip('/').split('/')[0]
                if owner in UAVS and ns in UAVS and ns != owner:
                    crossing.append((node, topic))
        self.assertEqual(crossing, [])


if __name__ == '__main__':
    rospy.init_node('test_mapping_relay')
    rostest.rosrun('wall_building', 'mapping_relay', TestMappingRelay, sys.argv)
