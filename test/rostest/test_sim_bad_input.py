#!/usr/bin/env python3
"""rostest: invalid commands and garbage messages are refused or ignored, never fatal.

One UAV takes off and hovers; NaN / out-of-border / too-low references, bad trajectories, unknown
estimator and constraint names, a NaN brick measurement and a garbage lockstep ack follow.  Every
service answers success=False with a message naming the problem, the simulator keeps running and
the UAV keeps hovering where it was (ground truth).
"""
import math
import sys
import time
import unittest

import numpy as np
import rospy
import rostest
from geometry_msgs.msg import Point, PoseStamped

from wall_building.msg import LockstepAck, Reference, TrajectoryReference
from wall_building.ros.lockstep_client import LockstepClient
from wall_building.srv import SetReference, SetString, SetTrajectory
from wall_building.trial.flight import UavClient, _xyz

NAN = float('nan')


class TestSimBadInput(unittest.TestCase):
    def setUp(self):
        self.uav = UavClient('uav1')
        self.uav.wait_ready(timeout=60.0)
        self.lock = LockstepClient(0.1)
        self.k = int(round(self.lock.register() / 0.1))

    def advance(self, seconds):
        """Let the simulation run ``seconds`` of sim time in lockstep."""
        for _ in range(int(round(seconds / 0.1))):
            t = self.k * 0.1
            deadline = time.monotonic() + 30.0
            while not self.uav.has_data_at(t):
                self.assertLess(time.monotonic(), deadline, f'no data at t={t:.1f}: simulator dead?')
                time.sleep(0.0005)
            self.lock.ack(t)
            self.k += 1

    def test_bad_commands_are_refused_and_the_uav_keeps_hovering(self):
        ns = 'uav1/'
        ref = rospy.ServiceProxy(ns + 'control_manager/reference', SetReference)
        traj = rospy.ServiceProxy(ns + 'control_manager/trajectory_reference', SetTrajectory)
        est = rospy.ServiceProxy(ns + 'estimation_manager/change_estimator', SetString)
        cons = rospy.ServiceProxy(ns + 'constraint_manager/set_constraints', SetString)
        self.advance(0.0)
        self.uav.call('uav_manager/takeoff')
        for _ in range(300):
            self.advance(0.1)
            if self.uav.diag.state == 'FLYING' and not self.uav.diag.has_goal:
                break
        self.assertEqual(self.uav.diag.state, 'FLYING')
        hover = _xyz(self.uav.truth)

        def refused(response, *words):
            self.assertFalse(response.success, response.message)
            self.assertTrue(response.message, 'a refusal must say why')
            for w in words:
                self.assertIn(w, response.message.lower())

        p = _xyz(self.uav.odom)
        refused(ref(Reference(position=Point(NAN, p[1], 3.0), heading=0.0)), 'finite')
        refused(ref(Reference(position=Point(p[0], p[1], 3.0), heading=math.inf)), 'finite')
        refused(ref(Reference(position=Point(-500.0, p[1], 3.0), heading=0.0)))
        refused(ref(Reference(position=Point(p[0], p[1], 0.1), heading=0.0)))
        refused(ref(Reference(position=Point(p[0], p[1], 40.0), heading=0.0)))
        point = Reference(position=Point(p[0] + 1.0, p[1], 3.0), heading=0.0)
        refused(traj(TrajectoryReference(dt=0.0, points=[point])))
        refused(traj(TrajectoryReference(dt=-0.2, points=[point])))
        refused(traj(TrajectoryReference(dt=0.2, points=[])))
        refused(est('FOO'))
        refused(cons('warp_speed'))
        brick = rospy.Publisher(ns + 'estimation_manager/brick/measurement', PoseStamped, queue_size=5)
        ack = rospy.Publisher('/sim/lockstep/ack', LockstepAck, queue_size=5)
        time.sleep(0.5)
        garbage = PoseStamped()
        garbage.pose.position.x = NAN
        garbage.pose.orientation.w = NAN
        brick.publish(garbage)
        ack.publish(LockstepAck(consumer='garbage', stamp=rospy.Time(0), max_lag=NAN, active=True))
        self.advance(3.0)
        self.assertEqual(self.uav.diag.state, 'FLYING')
        self.assertEqual(self.uav.diag.active_estimator, 'GPS')
        drift = np.linalg.norm(_xyz(self.uav.truth) - hover)
        self.assertLess(drift, 0.3, f'the UAV moved {drift:.2f} m after refused commands')
        # and it still obeys a valid command
        ok = ref(Reference(position=Point(p[0] + 2.0, p[1], 3.0), heading=0.0))
        self.assertTrue(ok.success, ok.message)
        self.advance(8.0)
        self.assertLess(np.linalg.norm(_xyz(self.uav.odom) - (p[0] + 2.0, p[1], 3.0)), 0.3)
        self.lock.close()


if __name__ == '__main__':
    rospy.init_node('test_sim_bad_input')
    rostest.rosrun('wall_building', 'sim_bad_input', TestSimBadInput, sys.argv)
