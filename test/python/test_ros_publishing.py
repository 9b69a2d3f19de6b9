"""The world node's in-place message filling and its numpy-free rotations (needs the built messages:
make test).  Checked against the matrix formulas they replace."""
import math

import numpy as np
import rospy

from wall_building.ros.conversions import (matrix_from_rpy, quaternion_from_matrix, quaternion_from_rows,
                                           rotate_about_z, yaw_of_rows)
from wall_building.ros.uav_interface import _fill_odom, _odometry, fcu_quaternion


def matrix(q):
    x, y, z, w = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def rotations(n=200, seed=3):
    rng = np.random.default_rng(seed)
    # random attitudes plus the four branches of Shepperd's method (trace > 0, x, y, z largest)
    out = [matrix_from_rpy(*rng.uniform(-math.pi, math.pi, 3)) for _ in range(n)]
    return out + [np.eye(3), matrix_from_rpy(math.pi, 0, 0), matrix_from_rpy(0, math.pi, 0),
                  matrix_from_rpy(0, 0, math.pi), matrix_from_rpy(math.pi, 0, math.pi / 2)]


def test_quaternion_from_rows_is_the_matrix_quaternion():
    for r in rotations():
        q = quaternion_from_rows(r.ravel().tolist())
        assert math.isclose(sum(c * c for c in q), 1.0, rel_tol=1e-12)
        assert np.allclose(q, quaternion_from_matrix(r), atol=1e-12)
        assert np.allclose(matrix(q), r, atol=1e-9)


def test_rotate_about_z_is_the_matrix_product():
    rng = np.random.default_rng(5)
    for r in rotations(50):
        a = rng.uniform(-4, 4)
        q = rotate_about_z(quaternion_from_matrix(r), a)
        assert np.allclose(matrix(q), matrix_from_rpy(0, 0, a) @ r, atol=1e-9)


def test_fcu_attitude_keeps_the_tilt_and_takes_the_given_heading():
    rng = np.random.default_rng(7)
    for _ in range(100):
        roll, pitch, yaw = rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6), rng.uniform(-3, 3)
        heading = rng.uniform(-3, 3)
        r = matrix_from_rpy(roll, pitch, yaw)
        m = matrix(fcu_quaternion(r.ravel().tolist(), heading))
        assert abs(math.remainder(yaw_of_rows(m.ravel()) - heading, 2 * math.pi)) < 1e-9
        assert np.allclose(m[2], r[2], atol=1e-9)   # the body z axis seen from the world: same tilt


def test_odometry_filled_in_place_has_the_body_frame_twist():
    m = _odometry('world', 'uav1/fcu')
    r = matrix_from_rpy(0.1, -0.2, 1.3)
    v, w = np.array((1.0, -2.0, 0.5)), (0.1, 0.2, 0.3)
    _fill_odom(m, rospy.Time(4, 5), (1.0, 2.0, 3.0), quaternion_from_matrix(r), r, v, w)
    _fill_odom(m, rospy.Time(6, 7), (7.0, 8.0, 9.0), quaternion_from_matrix(r), r.ravel().tolist(), v, w)
    assert m.header.stamp == rospy.Time(6, 7) and m.header.frame_id == 'world' and m.child_frame_id == 'uav1/fcu'
    assert (m.pose.pose.position.x, m.pose.pose.position.z) == (7.0, 9.0)
    lin = m.twist.twist.linear
    assert np.allclose((lin.x, lin.y, lin.z), r.T @ v)
    assert np.allclose(r @ (lin.x, lin.y, lin.z), v)
    assert (m.twist.twist.angular.x, m.twist.twist.angular.z) == (0.1, 0.3)
