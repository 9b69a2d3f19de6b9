"""Waypoint flights of several UAVs through their control interface (take off, waypoints, land).

Used by the issue-2 trial (nodes/trial_flight) and the rostest test/rostest/sim_square.test.  It is
a ROS client of exactly the interface a real UAV offers (uav_manager/*, control_manager/*,
estimation_manager/odom_main); ground truth (sim/<uav>/ground_truth) is read only to report errors.
"""
import math
import time

import numpy as np
import rospy
from nav_msgs.msg import Odometry
from std_srvs.srv import Trigger

from wall_building.msg import ControlDiagnostics, Reference
from wall_building.ros.lockstep_client import LockstepClient
from wall_building.srv import SetReference


def _xyz(odom):
    p = odom.pose.pose.position
    return np.array((p.x, p.y, p.z))


def _speed(odom):
    v = odom.twist.twist.linear
    return math.sqrt(v.x * v.x + v.y * v.y + v.z * v.z)


class UavClient:
    """Service proxies and latest state of one UAV."""

    def __init__(self, name):
        self.name = name
        self.odom = self.truth = self.diag = None
        self.now = 0.0                     # sim time [s] of the current decision
        ns = name + '/'
        self.subs = [
            rospy.Subscriber(ns + 'estimation_manager/odom_main', Odometry, self._set('odom'), queue_size=1),
            rospy.Subscriber('sim/' + ns + 'ground_truth', Odometry, self._set('truth'), queue_size=1),
            rospy.Subscriber(ns + 'control_manager/diagnostics', ControlDiagnostics, self._set('diag'),
                             queue_size=1)]
        self.srv = {k: rospy.ServiceProxy(ns + k, Trigger) for k in
                    ('uav_manager/takeoff', 'uav_manager/land', 'uav_manager/land_home',
                     'control_manager/hover')}
        self.reference = rospy.ServiceProxy(ns + 'control_manager/reference', SetReference)

    def _set(self, attr):
        return lambda msg: setattr(self, attr, msg)

    def wait_ready(self, timeout):
        """Wait (real time) for the services and for the topic connections (not for messages:
        the world may be holding sim time until this node registers for lockstep)."""
        deadline = time.monotonic() + timeout
        for s in list(self.srv.values()) + [self.reference]:
            s.wait_for_service(timeout=max(0.1, deadline - time.monotonic()))
        while not all(s.get_num_connections() > 0 for s in self.subs):
            if time.monotonic() > deadline or rospy.is_shutdown():
                raise RuntimeError(f'{self.name}: odom/ground truth/diagnostics not connected after {timeout} s')
            time.sleep(0.01)

    def has_data_at(self, t):
        """True when odom, ground truth and diagnostics stamped at sim time >= ``t`` arrived."""
        return all(m is not None and m.header.stamp.to_sec() >= t - 1e-6
                   for m in (self.odom, self.truth, self.diag))

    def call(self, key):
        r = self.srv[key]()
        if not r.success:
            raise RuntimeError(f'{self.name}: {key} refused: {r.message}')

    def goto(self, position, heading):
        r = self.reference(Reference(position=_point(position), heading=float(heading)))
        if not r.success:
            raise RuntimeError(f'{self.name}: reference {list(position)} refused: {r.message}')


def _point(p):
    from geometry_msgs.msg import Point
    return Point(float(p[0]), float(p[1]), float(p[2]))


def mission(client, waypoints, heading, tolerance=0.25):
    """Generator stepping one UAV through take-off, the waypoints and landing at home.

    Yields once per control period; records per-waypoint errors in ``client.record``.
    """
    rec = client.record = {'waypoints': [], 'takeoff_time': None, 'landed_time': None}
    home_truth = _xyz(client.truth)
    client.call('uav_manager/takeoff')
    rec['takeoff_time'] = client.now
    while not (client.diag.state == 'FLYING' and not client.diag.has_goal):
        yield
    for wp in waypoints:
        client.goto(wp, heading)
        t0 = client.now
        while True:
            yield
            err = np.linalg.norm(_xyz(client.odom) - wp)
            if err < tolerance and _speed(client.odom) < 0.2 and not client.diag.has_goal:
                break
        rec['waypoints'].append({'target': [float(c) for c in wp], 'time': client.now - t0,
                                 'estimate_error': float(err),
                                 'truth_error': float(np.linalg.norm(_xyz(client.truth) - wp)),
                                 'truth_vertical_error': float(abs(client.truth.pose.pose.position.z - wp[2]))})
    client.call('uav_manager/land_home')
    while client.diag.state != 'LANDED':
        yield
    rec['landed_time'] = client.now
    rec['flight_time'] = rec['landed_time'] - rec['takeoff_time']
    rec['landing_truth_error_xy'] = float(np.linalg.norm((_xyz(client.truth) - home_truth)[:2]))
    rec['estimate_vs_truth_xy'] = float(np.linalg.norm((_xyz(client.odom) - _xyz(client.truth))[:2]))


def square(start_xy, heading, altitude, side, inside=None):
    """Four corners of a square of ``side`` [m] ahead-left of the start, at ``altitude`` [m].

    inside: optional predicate on (x, y) [m]; when a corner fails it, the square is mirrored
    (ahead-right, then behind-left, behind-right) and the first variant inside is returned (a
    random arena may put the take-off area with the UAVs facing the net)."""
    c, s = math.cos(heading), math.sin(heading)
    fwd, left = np.array((c, s, 0.0)), np.array((-s, c, 0.0))
    o = np.array((start_xy[0], start_xy[1], altitude))
    variants = [(f, lft) for f in (1.0, -1.0) for lft in (1.0, -1.0)]
    for f, lft in variants:
        corners = [o + side * f * fwd, o + side * (f * fwd + lft * left), o + side * lft * left, o.copy()]
        if inside is None or all(inside(p[:2]) for p in corners):
            return corners
    raise ValueError('no %.1f m square around (%.2f, %.2f) fits inside the arena'
                     % (side, start_xy[0], start_xy[1]))


def fly_all(clients, plans, timeout_sim, period=0.1, data_timeout=30.0):
    """Run every UAV's mission concurrently until all finish; returns the per-UAV records.

    The missions decide every ``period`` [s sim] in lockstep with the simulator
    (wall_building.ros.lockstep_client): the flights, and so the records, do not depend on the
    machine's speed and repeat exactly for a seed.
    """
    lock = LockstepClient(period)
    gens = {c.name: mission(c, *plans[c.name]) for c in clients}
    k0 = lock.register() / period
    k = 0
    try:
        while gens and not rospy.is_shutdown():
            t = (k0 + k) * period
            deadline = time.monotonic() + data_timeout
            while not all(c.has_data_at(t) for c in clients):
                if time.monotonic() > deadline or rospy.is_shutdown():
                    raise RuntimeError(f'no UAV data stamped {t:.2f} s after {data_timeout} s real time')
                time.sleep(0.0005)
            for c in clients:
                c.now = t
            for name in list(gens):
                try:
                    next(gens[name])
                except StopIteration:
                    del gens[name]
            if t > timeout_sim:
                raise RuntimeError(f'flights not finished after {timeout_sim} s sim time: {sorted(gens)}')
            lock.ack(t)
            k += 1
    finally:
        lock.close()
    return {c.name: c.record for c in clients}
