#!/usr/bin/env python3
"""rostest: the mission node over ROS (mission_check.test): without cameras the UAV check (S9)
fails and the UAV lands at its take-off position; the status, state, target and plan progress
topics carry what the mission did; the plan markers show every planned brick and /diagnostics
carries the mission's status (WARN at the end: landed with the plan unfinished)."""
import math
import sys
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import PointStamped
from nav_msgs.msg import Odometry
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from std_msgs.msg import String
from visualization_msgs.msg import MarkerArray

from wall_building.msg import MissionStatus, PlanProgress


class TestMissionCheck(unittest.TestCase):
    def test_check_failure_lands_at_home(self):
        states, status, truth, progress, target = [], [], [], [], []
        rospy.Subscriber('/uav1/mission/state', String,
                         lambda m: states.append(m.data) if not states or states[-1] != m.data else None)
        rospy.Subscriber('/uav1/mission/status', MissionStatus, status.append)
        rospy.Subscriber('/sim/uav1/ground_truth', Odometry, truth.append)
        rospy.Subscriber('/uav1/mission/plan_progress', PlanProgress, progress.append)
        rospy.Subscriber('/uav1/mission/target', PointStamped, target.append)
        markers, diags = [], []
        rospy.Subscriber('/uav1/mission/plan_markers', MarkerArray, markers.append)
        rospy.Subscriber('/diagnostics', DiagnosticArray,
                         lambda m: diags.extend(s for s in m.status if s.name == 'uav1/mission'))
        deadline = rospy.Time.now() + rospy.Duration(200.0)
        while 'landed' not in states and not rospy.is_shutdown():
            self.assertLess(rospy.Time.now(), deadline, states)
            rospy.sleep(0.5)
        # S1 may be over before this node has subscribed
        path = [s for s in states if s != 'S1_PREPARE']
        self.assertEqual(path, ['S2_TAKEOFF', 'S5_SCANNING', 'S6_ASSIGN_PLAN', 'S7_ASSIGN_NEXT',
                                'S9_CHECK_UAV', 'S8_LAND', 'landed'])
        self.assertIn('camera silent', status[-1].message + ' '.join(m.message for m in status))
        self.assertEqual(status[-1].grasps_tried, 0)
        self.assertTrue(progress and progress[-1].channel == 0 and progress[-1].remaining > 10)
        self.assertTrue(math.isnan(target[-1].point.x))
        zs = [m.pose.pose.position.z for m in truth]
        self.assertGreater(max(zs), 2.0)                       # it took off
        start, end = truth[0].pose.pose.position, truth[-1].pose.pose.position
        self.assertLess(math.hypot(end.x - start.x, end.y - start.y), 3.3)   # home, GPS bound
        self.assertLess(end.z, 0.6)
        # rviz markers of the plan: one box per planned brick, the label with the state
        self.assertTrue(markers, 'no mission/plan_markers received')
        boxes = [m for m in markers[-1].markers if m.ns == 'plan_bricks']
        self.assertEqual(len(boxes), progress[-1].remaining + len(progress[-1].placed)
                         + len(progress[-1].abandoned))
        self.assertTrue(any(m.ns == 'plan_label' for m in markers[-1].markers))
        # diagnostics: WARN once landed with bricks left, repeated by the node's timer after the
        # mission ended (the mission itself is over in about a second of wall time here, often
        # before this test is connected; the OK level is checked in test_mission_plan_view.py)
        deadline = time.monotonic() + 10.0
        while len([d for d in diags if 'landed' in d.message]) < 2 and time.monotonic() < deadline:
            time.sleep(0.2)
        last = [d for d in diags if 'landed' in d.message]
        self.assertGreaterEqual(len(last), 2, [d.message for d in diags[-5:]])
        self.assertEqual(last[-1].level, DiagnosticStatus.WARN)
        self.assertIn(('grasps_tried', '0'), [(v.key, v.value) for v in last[-1].values])


if __name__ == '__main__':
    rospy.init_node('test_mission_check')
    rostest.rosrun('wall_building', 'mission_check', TestMissionCheck, sys.argv)
