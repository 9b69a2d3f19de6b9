"""The ROS face of one simulated UAV: the topics and services a real UAV's drivers and the MRS
UAV System would offer, under ``<uav_name>/`` (relative to the world node's namespace).

Services (all answer ``success=False`` with a message on bad input; the UAV keeps hovering):
  uav_manager/takeoff, uav_manager/land, uav_manager/land_home   std_srvs/Trigger
  control_manager/hover, control_manager/eland                     std_srvs/Trigger
  control_manager/reference                                        wall_building/SetReference
  control_manager/trajectory_reference                             wall_building/SetTrajectory
  estimation_manager/change_estimator                              wall_building/SetString
  constraint_manager/set_constraints                               wall_building/SetString
  gripper/set_magnet                                               std_srvs/SetBool
Topics published: estimation_manager/odom_main (nav_msgs/Odometry: the active estimator),
  estimation_manager/optflow/odom (nav_msgs/Odometry: the optic-flow estimator, always running, in
  its own frame 'world'; the mission measures the GPS frame's motion with it), imu (sensor_msgs/Imu),
  garmin/range (sensor_msgs/Range), battery/state (sensor_msgs/BatteryState),
  control_manager/diagnostics, control_manager/mass_estimate, control_manager/control_error,
  gripper/state; ground truth on sim/<uav_name>/ground_truth (nav_msgs/Odometry, tests/scoring only).
Topic subscribed: estimation_manager/brick/measurement (geometry_msgs/PoseStamped): the UAV pose in
  the frame of the brick being approached (input of the BRICK estimator).
"""
import math

import numpy as np
import rospy
from geometry_msgs.msg import PoseStamped, TransformStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import BatteryState, Imu, Range
from std_srvs.srv import SetBool, SetBoolResponse, Trigger, TriggerResponse

from wall_building.msg import ControlDiagnostics, ControlError, GripperState, MassEstimate, Reference
from wall_building.srv import (SetReference, SetReferenceResponse, SetString, SetStringResponse,
                               SetTrajectory, SetTrajectoryResponse)

from .conversions import finite, pose_msg, quaternion_from_rows, rotate_about_z, vector3, yaw_of_rows
from .direct_publisher import direct_publisher

GARMIN_FOV = 0.008   # [rad] LIDAR-Lite v3 beam divergence (datasheet: 8 mrad)


class UavRosInterface:
    """Publishers, services and the brick-measurement subscriber of one UAV.

    :param name: UAV name (namespace), e.g. ``uav1``
    :param world: the ``wall_building.sim.world.World``
    :param lock: the lock that serialises commands with the world's physics steps
    """

    def __init__(self, name, world, lock):
        self.name, self.world, self.lock = name, world, lock
        self.uav = world.uavs[name]
        ns = name + '/'
        pub = rospy.Publisher
        # the 100 Hz topics are written directly (direct_publisher.py), the others queued
        self.pub_odom = direct_publisher(ns + 'estimation_manager/odom_main', Odometry)
        self.pub_optflow = direct_publisher(ns + 'estimation_manager/optflow/odom', Odometry)
        self.pub_truth = direct_publisher('sim/' + ns + 'ground_truth', Odometry)
        self.pub_imu = direct_publisher(ns + 'imu', Imu)
        self.pub_garmin = direct_publisher(ns + 'garmin/range', Range)
        self._msg_odom = _odometry('world', name + '/fcu')
        self._msg_optflow = _odometry('world', name + '/fcu_optflow')
        self._msg_truth = _odometry('world', name + '/fcu_truth')
        self._msg_imu = Imu()
        self._msg_imu.header.frame_id = name + '/fcu'
        self._msg_garmin = Range(radiation_type=Range.INFRARED, field_of_view=GARMIN_FOV, min_range=0.1,
                                 max_range=36.0)
        self._msg_garmin.header.frame_id = name + '/garmin'
        #: world -> <uav>/fcu (estimate) and world -> <uav>/fcu_truth, kept current by update_tf()
        self.transforms = (_transform('world', name + '/fcu'), _transform('world', name + '/fcu_truth'))
        self.pub_battery = pub(ns + 'battery/state', BatteryState, queue_size=2)
        self.pub_diag = pub(ns + 'control_manager/diagnostics', ControlDiagnostics, queue_size=5)
        self.pub_mass = pub(ns + 'control_manager/mass_estimate', MassEstimate, queue_size=5)
        self.pub_error = pub(ns + 'control_manager/control_error', ControlError, queue_size=5)
        self.pub_gripper = pub(ns + 'gripper/state', GripperState, queue_size=5)
        u = self.uav
        self._services = [
            rospy.Service(ns + 'uav_manager/takeoff', Trigger, self._trigger(u.takeoff)),
            rospy.Service(ns + 'uav_manager/land', Trigger, self._trigger(u.land)),
            rospy.Service(ns + 'uav_manager/land_home', Trigger, self._trigger(u.land_home)),
            rospy.Service(ns + 'control_manager/hover', Trigger, self._trigger(u.hover)),
            rospy.Service(ns + 'control_manager/eland', Trigger, self._trigger(u.eland)),
            rospy.Service(ns + 'control_manager/reference', SetReference, self._on_reference),
            rospy.Service(ns + 'control_manager/trajectory_reference', SetTrajectory,
                          self._on_trajectory),
            rospy.Service(ns + 'estimation_manager/change_estimator', SetString,
                          self._string(u.change_estimator)),
            rospy.Service(ns + 'constraint_manager/set_constraints', SetString,
                          self._string(u.set_constraints)),
            rospy.Service(ns + 'gripper/set_magnet', SetBool, self._on_magnet),
        ]
        self.sub_brick = rospy.Subscriber(ns + 'estimation_manager/brick/measurement', PoseStamped,
                                          self._on_brick, queue_size=5)

    # --- services -------------------------------------------------------------------------
    def _call(self, fn, *args):
        try:
            with self.lock:
                ok, msg = fn(*args)
        except Exception as err:   # a bug must not kill the simulator: report it to the caller
            rospy.logerr('%s: command %s raised %r', self.name, getattr(fn, '__name__', fn), err)
            ok, msg = False, f'internal error: {err!r}'
        if not ok:
            rospy.logwarn_throttle(1.0, '%s: %s refused: %s', self.name,
                                   getattr(fn, '__name__', 'command'), msg)
        return bool(ok), str(msg)

    def _trigger(self, fn):
        return lambda _req: TriggerResponse(*self._call(fn))

    def _string(self, fn):
        return lambda req: SetStringResponse(*self._call(fn, req.value))

    def _on_reference(self, req):
        r = req.reference
        pos = (r.position.x, r.position.y, r.position.z)
        if not finite(pos, r.heading):
            return SetReferenceResponse(False, f'reference {pos}, heading {r.heading} is not finite')
        return SetReferenceResponse(*self._call(self.uav.goto, np.array(pos), r.heading))

    def _on_trajectory(self, req):
        tr = req.trajectory
        points = [(np.array((p.position.x, p.position.y, p.position.z)), p.heading) for p in tr.points]
        if not all(finite(p, h) for p, h in points) or not finite(tr.dt):
            return SetTrajectoryResponse(False, 'trajectory contains a non-finite value')
        return SetTrajectoryResponse(*self._call(self.uav.set_trajectory, tr.dt, points))

    def _on_magnet(self, req):
        return SetBoolResponse(*self._call(self.world.env.set_magnet, self.name, bool(req.data)))

    def _on_brick(self, msg):
        p, q = msg.pose.position, msg.pose.orientation
        heading = math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))
        if not finite((p.x, p.y, p.z), heading):
            rospy.logwarn_throttle(2.0, '%s: non-finite brick measurement ignored', self.name)
            return
        t = msg.header.stamp.to_sec() if msg.header.stamp else self.world.t
        self._call(self._feed_brick, t, np.array((p.x, p.y, p.z)), heading)

    def _feed_brick(self, t, position, heading):
        self.uav.feed_brick_measurement(t, position, heading)
        return True, ''

    # --- publishing (called by the world node with the lock held) --------------------------
    # One message object per topic, updated in place: rospy serialises it inside publish(), so it
    # can be reused at once.  A topic without subscribers costs one connection count; sensors with
    # noise are still sampled at their rate, so that the noise streams do not depend on who listens.
    def publish_odom(self, stamp):
        if self.pub_optflow.get_num_connections():
            e = self.uav.estimate_of('OPTFLOW')
            r = e['rotation']
            _fill_odom(self._msg_optflow, stamp, e['position'],
                       quaternion_from_rows(r.ravel().tolist()), r, e['velocity'],
                       (self.uav.af.wx, self.uav.af.wy, self.uav.af.wz))
            self.pub_optflow.publish(self._msg_optflow)
        if not self.pub_odom.get_num_connections():
            return
        est = self.uav.estimate()
        # GPS and OPTFLOW estimate in the world frame (with their drift); BRICK in the frame of the
        # brick being approached (MRS: each estimator has its own origin frame)
        m = self._msg_odom
        m.header.frame_id = self.name + '/brick_origin' if est['frame'] == 'BRICK' else 'world'
        r = est['rotation']
        _fill_odom(m, stamp, est['position'], quaternion_from_rows(r.ravel().tolist()), r,
                   est['velocity'], est['omega'])
        self.pub_odom.publish(m)

    def publish_truth(self, stamp):
        if not self.pub_truth.get_num_connections():
            return
        af = self.uav.af
        _fill_odom(self._msg_truth, stamp, (af.px, af.py, af.pz), (af.qx, af.qy, af.qz, af.qw),
                   af.rotation(), (af.vx, af.vy, af.vz), (af.wx, af.wy, af.wz))
        self.pub_truth.publish(self._msg_truth)

    def publish_imu(self, stamp):
        quat, gyro, acc = self.uav.imu()   # sampled even when unheard: the noise stream advances
        if not self.pub_imu.get_num_connections():
            return
        m = self._msg_imu
        m.header.stamp = stamp
        o, w, a = m.orientation, m.angular_velocity, m.linear_acceleration
        o.x, o.y, o.z, o.w = quat.tolist()
        w.x, w.y, w.z = gyro.tolist()
        a.x, a.y, a.z = acc.tolist()
        self.pub_imu.publish(m)

    def publish_garmin(self, stamp):
        if not self.pub_garmin.get_num_connections():
            return
        r = self.uav.garmin()
        m = self._msg_garmin
        m.header.stamp = stamp
        # REP 117: +inf = nothing within range
        m.range = float('inf') if r is None else float(r)
        self.pub_garmin.publish(m)

    def publish_battery(self, stamp):
        m = BatteryState(voltage=float(self.uav.battery_voltage()), present=True,
                         power_supply_technology=BatteryState.POWER_SUPPLY_TECHNOLOGY_LIPO)
        m.header.stamp = stamp
        m.current = m.charge = m.capacity = m.design_capacity = m.percentage = float('nan')
        self.pub_battery.publish(m)

    def publish_status(self, stamp):
        d = self.uav.diagnostics()
        m = ControlDiagnostics(uav_name=self.name, state=d['state'],
                               flying_normally=bool(d['flying_normally']), has_goal=bool(d['has_goal']),
                               active_estimator=d['active_estimator'],
                               active_constraints=d['active_constraints'])
        m.header.stamp = stamp
        ref_pos, ref_heading = d['reference']
        m.reference = Reference(position=pose_msg(ref_pos, (0, 0, 0, 1)).position, heading=float(ref_heading))
        self.pub_diag.publish(m)
        mass = MassEstimate(mass=float(self.uav.mass_estimate()), nominal_mass=float(self.uav.nominal_mass))
        mass.header.stamp = stamp
        self.pub_mass.publish(mass)
        pos_err, tilt_err, heading_err = self.uav.control_error()
        err = ControlError(position_error=vector3(pos_err), tilt_error=float(tilt_err),
                           heading_error=float(heading_err))
        err.header.stamp = stamp
        self.pub_error.publish(err)

    def publish_gripper(self, stamp):
        g = self.world.env.gripper_state(self.name)
        m = GripperState(magnet_on=bool(g.magnet_on), hall=[bool(h) for h in g.hall],
                         gripping=bool(g.gripping))
        m.header.stamp = stamp
        self.pub_gripper.publish(m)

    def update_tf(self, stamp):
        """Update :attr:`transforms` to ``stamp``: world -> <uav>/fcu from the GPS estimate (it runs
        whichever estimator is flown, so the world frame stays defined during visual servoing) with
        the attitude of the active estimate, and world -> <uav>/fcu_truth."""
        pos, _, heading = self.uav.est.pose('GPS')
        q = fcu_quaternion(self.uav.estimate()['rotation'].ravel().tolist(), heading)
        af = self.uav.af
        for t, p, r in ((self.transforms[0], pos, q),
                        (self.transforms[1], (af.px, af.py, af.pz), (af.qx, af.qy, af.qz, af.qw))):
            t.header.stamp = stamp
            v, o = t.transform.translation, t.transform.rotation
            v.x, v.y, v.z = p
            o.x, o.y, o.z, o.w = r


def fcu_quaternion(rows, heading):
    """Quaternion (x, y, z, w) of the rotation ``rows`` (row-major 9) with its heading (yaw of the
    body x axis) replaced by ``heading`` [rad]: the attitude of world -> <uav>/fcu."""
    return rotate_about_z(quaternion_from_rows(rows), heading - yaw_of_rows(rows))


def _fill_odom(m, stamp, position, quat, rotation, velocity, omega):
    """Odometry ``m`` in place: pose, and the twist in the child (body) frame, as nav_msgs/Odometry
    specifies (``rotation`` body -> frame, 3x3 or row-major 9)."""
    m.header.stamp = stamp
    p, o = m.pose.pose.position, m.pose.pose.orientation
    p.x, p.y, p.z = map(float, position)
    o.x, o.y, o.z, o.w = quat
    r = np.asarray(rotation, dtype=float).reshape(3, 3)
    lin, ang = m.twist.twist.linear, m.twist.twist.angular
    lin.x, lin.y, lin.z = (r.T @ np.asarray(velocity, dtype=float)).tolist()
    ang.x, ang.y, ang.z = map(float, omega)


def _odometry(frame, child):
    m = Odometry()
    m.header.frame_id, m.child_frame_id = frame, child
    return m


def _transform(frame, child):
    t = TransformStamped()
    t.header.frame_id, t.child_frame_id = frame, child
    return t
