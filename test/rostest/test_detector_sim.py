#!/usr/bin/env python3
"""rostest: the detector nodelet on the simulated cameras, checked against ground truth.

uav1 takes off and flies to 4.5 m above the UAV brick stack (paper Sec. 5.1 scanning altitude);
then its `detections` (SCAN) are collected.  The detector works in the estimate's world frame, so
each detection is shifted by the UAV's estimate-minus-truth offset (GPS drift) at its stamp before
it is matched with /sim/world_state.  Checked: >= 90 % of the brick detections lie within 0.3 m of
a brick of their type, and at least 10 different bricks were detected.
"""
import bisect
import math
import sys
import threading
import time
import unittest

import rospy
import rostest
from nav_msgs.msg import Odometry

from wall_building.arena import load_arena
from wall_building.msg import DetectionArray, WorldState
from wall_building.trial.flight import UavClient

MATCH = 0.3          # [m] as scripts/bench/bench_detect.py
ALTITUDE = 4.5       # [m] scanning altitude (Sec. 5.1)
N_ARRAYS = 20


class Recorder:
    def __init__(self):
        self.lock = threading.Lock()
        self.arrays, self.world = [], None
        self.odom, self.truth = [], []   # (t, x, y)

    def on_odom(self, lst):
        def f(m):
            with self.lock:
                lst.append((m.header.stamp.to_sec(), m.pose.pose.position.x, m.pose.pose.position.y))
        return f

    def offset(self, t):
        """Estimate minus truth of uav1 [m] at sim time t (nearest samples)."""
        def at(lst):
            ts = [s[0] for s in lst]
            i = min(max(bisect.bisect_left(ts, t), 0), len(lst) - 1)
            return lst[i]
        with self.lock:
            o, g = at(self.odom), at(self.truth)
        return o[1] - g[1], o[2] - g[2]


class TestDetectorSim(unittest.TestCase):
    def test_scan_detections_match_ground_truth(self):
        arena = load_arena(rospy.get_param('~arena'))
        rec = Recorder()
        rospy.Subscriber('uav1/estimation_manager/odom_main', Odometry, rec.on_odom(rec.odom), queue_size=50)
        rospy.Subscriber('sim/uav1/ground_truth', Odometry, rec.on_odom(rec.truth), queue_size=50)
        uav = UavClient('uav1')
        uav.wait_ready(timeout=120.0)
        uav.call('uav_manager/takeoff')
        deadline = time.monotonic() + 60.0
        while not (uav.diag and uav.diag.state == 'FLYING' and not uav.diag.has_goal):
            self.assertLess(time.monotonic(), deadline, 'take-off did not finish')
            time.sleep(0.05)
        target = (arena.uav_stack.center[0] + 0.5, arena.uav_stack.center[1] - 0.5, ALTITUDE)
        uav.goto(target, 0.3)
        deadline = time.monotonic() + 150.0
        while True:
            self.assertLess(time.monotonic(), deadline, 'did not reach the stack')
            o = uav.odom.pose.pose.position if uav.odom else None
            if o and math.dist((o.x, o.y, o.z), target) < 0.3 and not uav.diag.has_goal:
                break
            time.sleep(0.05)

        def on_world(m):
            rec.world = m
        ws = rospy.Subscriber('sim/world_state', WorldState, on_world, queue_size=1)
        det = rospy.Subscriber('uav1/detections', DetectionArray, lambda m: rec.arrays.append(m), queue_size=50)
        deadline = time.monotonic() + 90.0
        while len(rec.arrays) < N_ARRAYS or rec.world is None:
            self.assertLess(time.monotonic(), deadline, 'only %d detection arrays' % len(rec.arrays))
            time.sleep(0.05)
        det.unregister()
        ws.unregister()
        bricks = [(b.type, b.pose.position.x, b.pose.position.y, b.name) for b in rec.world.bodies if 1 <= b.type <= 4]
        good = bad = 0
        seen = set()
        for a in rec.arrays:
            dx, dy = rec.offset(a.header.stamp.to_sec())
            self.assertEqual(a.header.frame_id, 'world')
            for d in a.detections:
                if not 1 <= d.type <= 4:
                    continue
                x, y = d.position.x - dx, d.position.y - dy
                best = min(((math.hypot(x - bx, y - by), n) for t, bx, by, n in bricks if t == d.type), default=(1e9, ''))
                if best[0] < MATCH:
                    good += 1
                    seen.add(best[1])
                else:
                    bad += 1
        rospy.loginfo('detector_sim: %d matched, %d unmatched brick detections, %d bricks seen', good, bad, len(seen))
        self.assertGreaterEqual(len(seen), 10, (good, bad, len(seen)))
        self.assertGreaterEqual(good, 0.9 * (good + bad), (good, bad))


if __name__ == '__main__':
    rospy.init_node('test_detector_sim')
    rostest.rosrun('wall_building', 'detector_sim', TestDetectorSim, sys.argv)
