#!/usr/bin/env python3
"""rostest: three UAVs take off, fly a 4 m square at 3/4/5 m and land at home.

Checked against ground truth: every corner reached (estimate within the tracker tolerance, truth
within the GPS drift bound), altitude held, landed near home, flight times sane, no crash event.
The world waits for this lockstepped client and re-publishes its state meanwhile: /tf must still
carry every stamp once (tf2 listeners warn TF_REPEATED_DATA on a repeat).
"""
import sys
import unittest

import rospy
import rostest

from wall_building.arena import load_arena
from tf2_msgs.msg import TFMessage

from wall_building.msg import SimEvent
from wall_building.trial.flight import UavClient, fly_all, square

NAMES = ('uav1', 'uav2', 'uav3')
ALTITUDES = (3.0, 4.0, 5.0)
# GPS error: Gauss-Markov sigma 0.7 m per axis (config/uav_dynamics.yaml) + white noise; 4 sigma of
# the horizontal norm is ~3.3 m: a truth error above that means the controller, not GPS, is wrong.
GPS_BOUND_XY = 3.3


class TestSimSquare(unittest.TestCase):
    def test_three_uavs_fly_a_square(self):
        events = []
        rospy.Subscriber('sim/events', SimEvent, events.append, queue_size=100)
        tf_stamps = {}

        def on_tf(msg):
            for t in msg.transforms:
                tf_stamps.setdefault(t.child_frame_id, []).append(t.header.stamp.to_nsec())
        rospy.Subscriber('/tf', TFMessage, on_tf, queue_size=1000)
        arena = load_arena(rospy.get_param('~arena'))
        clients = [UavClient(n) for n in NAMES]
        for c in clients:
            c.wait_ready(timeout=120.0)
        plans = {c.name: (square(arena.uav_start[i][:2], arena.uav_start[i][2], ALTITUDES[i], 4.0),
                          arena.uav_start[i][2]) for i, c in enumerate(clients)}
        records = fly_all(clients, plans, timeout_sim=400.0)
        for name, r in records.items():
            self.assertEqual(len(r['waypoints']), 4, name)
            for w in r['waypoints']:
                self.assertLess(w['estimate_error'], 0.25, (name, w))
                self.assertLess(w['truth_error'], GPS_BOUND_XY, (name, w))
                self.assertLess(w['truth_vertical_error'], 0.5, (name, w))
                self.assertLess(w['time'], 30.0, (name, w))
            self.assertLess(r['landing_truth_error_xy'], GPS_BOUND_XY, name)
            self.assertGreater(r['flight_time'], 10.0, name)
            self.assertLess(r['flight_time'], 200.0, name)
        crashes = [e for e in events if e.kind == SimEvent.KIND_CRASH]
        self.assertEqual(crashes, [], crashes)
        self.assertIn('uav1/fcu', tf_stamps)
        for frame, stamps in tf_stamps.items():
            self.assertGreater(len(stamps), 1000, frame)
            repeated = len(stamps) - len(set(stamps))
            self.assertEqual(repeated, 0, '%s: %d stamps repeated on /tf' % (frame, repeated))


if __name__ == '__main__':
    rospy.init_node('test_sim_square')
    rostest.rosrun('wall_building', 'sim_square', TestSimSquare, sys.argv)
