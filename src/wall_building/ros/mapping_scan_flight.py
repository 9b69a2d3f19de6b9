"""The scanning flight of evaluate_mapping (issue 5): a thin ROS driver, run in lockstep with the
simulator so that a run repeats for a seed.

uav1 takes off, flies to the start of the planner's scan (planning.plan_scan, paper Sec. 5.1) and
flies it with control_manager/trajectory_reference; its detector is in SCAN mode only during the
scan (~detector_service); then the detection map settles, the topological mapper builds the map
(get_arena_map {rebuild: true}) and the driver writes a result file and exits.  It never raises
on a poor map: a refused map, a missing service or a flight that does not finish is written as
the failure reason.

Parameters (private): ~arena (str, required), ~result_file (str, required; JSON),
  ~detection_map_file (str, '' = not written; YAML of the final hypotheses), ~uav (uav1),
  ~planning_config (str, '' = config/planning.yaml), ~settle [s sim] (4: the detection map's
  merge period 2 s and publication 1 s, twice), ~timeout [s sim] (scan duration + 120),
  ~period [s sim] (0.1: decision period, lockstep).
Result JSON: {ok, failure, map (the GetArenaMap message), gps_offset [dx, dy] (mean estimate -
  truth of the UAV during the scan), gps_offset_max, track [[t, truth x, truth y, offset x,
  offset y]] (every ~1 s of the scan: where the GPS frame stood while each place was seen),
  scan: {planned_duration, flown_duration, lanes, length}, hypotheses: {type: count}, sim_time}.
"""
import json
import math
import os
import sys
import time

import numpy as np
import rospy
import yaml
from geometry_msgs.msg import Point
from std_srvs.srv import Trigger

from wall_building.arena import ArenaError, load_arena
from wall_building.mapping.detection_map import BRICK_TYPE_IDS
from wall_building.msg import DetectionArray, Reference, TrajectoryReference
from wall_building.planning import load_planning_config
from wall_building.planning.scan_planner import plan_scan
from wall_building.ros.lockstep_client import LockstepClient
from wall_building.srv import GetArenaMap, SetDetectorMode, SetDetectorModeRequest, SetTrajectory
from wall_building.trial.flight import UavClient


class FlightError(RuntimeError):
    """The flight could not be completed (the reason goes into the result file)."""


def _xy(odom):
    p = odom.pose.pose.position
    return np.array([p.x, p.y])


def _speed(odom):
    v = odom.twist.twist.linear
    return math.sqrt(v.x * v.x + v.y * v.y + v.z * v.z)


def map_msg_to_dict(m):
    """Plain dict of a wall_building/ArenaMap (the result file is read without ROS)."""
    return {'source_uav': m.source_uav, 'stamp': m.header.stamp.to_sec(),
            'channels': [{'index': int(c.index), 'center': [c.center.x, c.center.y, c.center.z],
                          'heading': c.heading, 'length': c.length} for c in m.channels],
            'lines': [{'colour': BRICK_TYPE_IDS.get(ln.type, str(ln.type)), 'center': [ln.center.x, ln.center.y],
                       'heading': ln.heading, 'length': ln.length, 'count': int(ln.count)} for ln in m.lines],
            'uav_stack': {'center': [m.uav_stack_center.x, m.uav_stack_center.y],
                          'heading': m.uav_stack_heading,
                          'polygon': [[p.x, p.y] for p in m.uav_stack.points]}}


class ScanFlight:
    def __init__(self):
        g = rospy.get_param
        self.arena = load_arena(g('~arena'))
        self.result_file = os.path.abspath(g('~result_file'))
        self.dmap_file = g('~detection_map_file', '')
        if self.dmap_file:
            self.dmap_file = os.path.abspath(self.dmap_file)
        self.uav = g('~uav', 'uav1')
        names = ['uav%d' % (i + 1) for i in range(len(self.arena.uav_start))]
        if self.uav not in names:
            raise ValueError('~uav: %r is not one of %s' % (self.uav, names))
        self.period = float(g('~period', 0.1))
        self.settle = float(g('~settle', 4.0))
        if not 0.005 <= self.period <= 1.0 or not 0.0 <= self.settle <= 60.0:
            raise ValueError('~period %r s must be in [0.005, 1], ~settle %r s in [0, 60]'
                             % (self.period, self.settle))
        scan_params, _, _ = load_planning_config(g('~planning_config', '') or None)
        self.plan = plan_scan(self.arena.border, scan_params,
                              start=self.arena.uav_start[names.index(self.uav)][:2])
        self.timeout = float(g('~timeout', self.plan.duration + 120.0))
        ns = self.uav + '/'
        self.client = UavClient(self.uav)
        self.traj = rospy.ServiceProxy(ns + 'control_manager/trajectory_reference', SetTrajectory)
        self.mode = rospy.ServiceProxy(ns + 'detector/set_mode', SetDetectorMode)
        self.clear = rospy.ServiceProxy(ns + 'detection_map/clear', Trigger)
        self.get_map = rospy.ServiceProxy(ns + 'get_arena_map', GetArenaMap)
        self.dmap = None
        self.sub = rospy.Subscriber(ns + 'detection_map', DetectionArray, self._on_dmap, queue_size=1)
        self.offsets = []
        self.track = []             # [t, truth x, truth y, offset x, offset y] every ~1 s of the scan
        self.track_every = max(1, int(round(1.0 / self.period)))
        self.result = {'ok': False, 'failure': '', 'arena': g('~arena'),
                       'scan': {'planned_duration': self.plan.duration, 'lanes': self.plan.lanes,
                                'length': self.plan.length}}

    def _on_dmap(self, msg):
        self.dmap = msg

    # --- lockstep stepping ----------------------------------------------------------------------
    def _steps(self, lock, k0):
        """Generator of decision times t_k (the world waits for each ack)."""
        k = 0
        while not rospy.is_shutdown():
            t = (k0 + k) * self.period
            deadline = time.monotonic() + 60.0
            while not self.client.has_data_at(t):
                if time.monotonic() > deadline or rospy.is_shutdown():
                    raise FlightError('no %s data stamped %.2f s after 60 s real time' % (self.uav, t))
                time.sleep(0.0005)
            self.client.now = t
            yield t
            lock.ack(t)
            k += 1

    def _set_mode(self, mode):
        try:
            r = self.mode(SetDetectorModeRequest(mode=mode))
            if not r.success:
                rospy.logwarn('evaluate_mapping: detector mode %d refused: %s', mode, r.message)
        except rospy.ServiceException as e:
            rospy.logwarn('evaluate_mapping: detector set_mode failed: %s', e)

    def fly(self):
        c = self.client
        c.wait_ready(timeout=120.0)
        for s in (self.traj, self.mode, self.clear, self.get_map):
            s.wait_for_service(timeout=120.0)
        lock = LockstepClient(self.period)
        steps = self._steps(lock, lock.register() / self.period)
        try:
            self._set_mode(SetDetectorModeRequest.OFF)
            t = next(steps)
            c.call('uav_manager/takeoff')
            while not (c.diag.state == 'FLYING' and not c.diag.has_goal):
                t = next(steps)
                if t > 120.0:
                    raise FlightError('take-off not finished at t = %.1f s (state %s)' % (t, c.diag.state))
            tt, xyz, hh = self.plan.sample()
            c.goto(xyz[0], hh[0])
            t0 = t
            while not (np.linalg.norm(_xy(c.odom) - xyz[0][:2]) < 0.3 and _speed(c.odom) < 0.3
                       and not c.diag.has_goal):
                t = next(steps)
                if t - t0 > 120.0:
                    raise FlightError('scan start not reached in 120 s')
            self.clear()
            self._set_mode(SetDetectorModeRequest.SCAN)
            tr = TrajectoryReference(dt=self.plan.params.dt,
                                     points=[Reference(position=Point(*map(float, p)), heading=float(h))
                                             for p, h in zip(xyz, hh)])
            tr.header.frame_id = 'world'
            r = self.traj(tr)
            if not r.success:
                raise FlightError('trajectory refused: %s' % r.message)
            t_start = t
            while True:
                t = next(steps)
                off = _xy(c.odom) - _xy(c.truth)
                self.offsets.append(off)
                if len(self.offsets) % self.track_every == 1:
                    self.track.append([round(float(v), 4) for v in (t - t_start, *_xy(c.truth), *off)])
                done = (t - t_start >= tt[-1] and not c.diag.has_goal and
                        np.linalg.norm(_xy(c.odom) - xyz[-1][:2]) < 0.5)
                if done:
                    break
                if t - t_start > self.timeout:
                    raise FlightError('scan not finished after %.0f s' % self.timeout)
            self.result['scan']['flown_duration'] = t - t_start
            self._set_mode(SetDetectorModeRequest.OFF)
            t_end = t
            while t - t_end < self.settle:
                t = next(steps)
            self.result['sim_time'] = t
        finally:
            lock.close()
            steps.close()

    def build_map(self):
        r = self.get_map(rebuild=True)
        if not r.success:
            raise FlightError('no map: %s' % r.message)
        self.result['map'] = map_msg_to_dict(r.map)
        self.result['map_message'] = r.message

    def record_detection_map(self):
        m = self.dmap
        if m is None:
            self.result['hypotheses'] = {}
            return
        counts = {}
        for d in m.detections:
            name = BRICK_TYPE_IDS.get(d.type, 'WALL')
            counts[name] = counts.get(name, 0) + 1
        self.result['hypotheses'] = counts
        if self.dmap_file:
            rows = [{'type': int(d.type), 'position': [d.position.x, d.position.y, d.position.z],
                     'heading': d.heading, 'length': d.length, 'corrections': int(d.corrections)}
                    for d in m.detections]
            with open(self.dmap_file, 'w') as f:
                yaml.safe_dump({'stamp': m.header.stamp.to_sec(), 'hypotheses': rows}, f,
                               default_flow_style=None)

    def run(self):
        try:
            self.fly()
            self.build_map()
            self.result['ok'] = True
        except (FlightError, RuntimeError, rospy.ServiceException, rospy.ROSException) as e:
            self.result['failure'] = str(e)
            rospy.logerr('evaluate_mapping: %s', e)
        if self.offsets:
            o = np.array(self.offsets)
            self.result['gps_offset'] = [float(v) for v in o.mean(axis=0)]
            self.result['gps_offset_max'] = float(np.max(np.hypot(*(o - o.mean(axis=0)).T)))
            self.result['track'] = self.track
        try:
            self.record_detection_map()
        except (OSError, yaml.YAMLError) as e:
            self.result['detection_map_file_error'] = str(e)
            rospy.logerr('evaluate_mapping: cannot write %s: %s', self.dmap_file, e)
        os.makedirs(os.path.dirname(os.path.abspath(self.result_file)), exist_ok=True)
        with open(self.result_file, 'w') as f:
            json.dump(self.result, f, indent=1)


def main():
    rospy.init_node('evaluate_mapping_flight')
    try:
        flight = ScanFlight()
    except (ValueError, OSError, ArenaError) as e:
        rospy.logfatal('evaluate_mapping: %s', e)
        sys.exit(2)
    flight.run()
