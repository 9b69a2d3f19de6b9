"""Small conversions between numpy values and ROS messages (no node logic)."""
import math

import numpy as np
import rospy
from geometry_msgs.msg import Point, Pose, Quaternion, Vector3


def quaternion_from_matrix(r):
    """Unit quaternion (x, y, z, w) of a 3x3 rotation matrix (Shepperd's method)."""
    r = np.asarray(r, dtype=float)
    tr = r[0, 0] + r[1, 1] + r[2, 2]
    if tr > 0.0:
        s = math.sqrt(tr + 1.0) * 2.0
        q = (( r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s, 0.25 * s)
    elif r[0, 0] > r[1, 1] and r[0, 0] > r[2, 2]:
        s = math.sqrt(1.0 + r[0, 0] - r[1, 1] - r[2, 2]) * 2.0
        q = (0.25 * s, (r[0, 1] + r[1, 0]) / s, (r[0, 2] + r[2, 0]) / s, (r[2, 1] - r[1, 2]) / s)
    elif r[1, 1] > r[2, 2]:
        s = math.sqrt(1.0 + r[1, 1] - r[0, 0] - r[2, 2]) * 2.0
        q = ((r[0, 1] + r[1, 0]) / s, 0.25 * s, (r[1, 2] + r[2, 1]) / s, (r[0, 2] - r[2, 0]) / s)
    else:
        s = math.sqrt(1.0 + r[2, 2] - r[0, 0] - r[1, 1]) * 2.0
        q = ((r[0, 2] + r[2, 0]) / s, (r[1, 2] + r[2, 1]) / s, 0.25 * s, (r[1, 0] - r[0, 1]) / s)
    n = math.sqrt(sum(c * c for c in q))
    return tuple(c / n for c in q)


def quaternion_from_rows(r):
    """Unit quaternion (x, y, z, w) of a rotation given as a row-major 9-sequence of floats:
    :func:`quaternion_from_matrix` without numpy (the simulator keeps rotations as 9-tuples;
    this runs at the physics rate)."""
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = r
    tr = r00 + r11 + r22
    if tr > 0.0:
        s = math.sqrt(tr + 1.0) * 2.0
        x, y, z, w = (r21 - r12) / s, (r02 - r20) / s, (r10 - r01) / s, 0.25 * s
    elif r00 > r11 and r00 > r22:
        s = math.sqrt(1.0 + r00 - r11 - r22) * 2.0
        x, y, z, w = 0.25 * s, (r01 + r10) / s, (r02 + r20) / s, (r21 - r12) / s
    elif r11 > r22:
        s = math.sqrt(1.0 + r11 - r00 - r22) * 2.0
        x, y, z, w = (r01 + r10) / s, 0.25 * s, (r12 + r21) / s, (r02 - r20) / s
    else:
        s = math.sqrt(1.0 + r22 - r00 - r11) * 2.0
        x, y, z, w = (r02 + r20) / s, (r12 + r21) / s, 0.25 * s, (r10 - r01) / s
    n = 1.0 / math.sqrt(x * x + y * y + z * z + w * w)
    return x * n, y * n, z * n, w * n


def yaw_of_rows(r):
    """Heading [rad] (yaw of the body x axis, ccw from world +x) of a row-major 9-sequence."""
    return math.atan2(r[3], r[0])


def rotate_about_z(q, angle):
    """Quaternion (x, y, z, w) of Rz(angle) * R(q): ``q`` turned by ``angle`` [rad] about world z."""
    x, y, z, w = q
    s, c = math.sin(0.5 * angle), math.cos(0.5 * angle)
    return c * x - s * y, c * y + s * x, c * z + s * w, c * w - s * z


def matrix_from_rpy(roll, pitch, yaw):
    """R = Rz(yaw) Ry(pitch) Rx(roll) (the tf / URDF convention)."""
    cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch),
                              math.cos(yaw), math.sin(yaw))
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def quaternion_from_yaw(yaw):
    return (0.0, 0.0, math.sin(0.5 * yaw), math.cos(0.5 * yaw))


def pose_msg(position, quat):
    return Pose(position=Point(*map(float, position)), orientation=Quaternion(*map(float, quat)))


def vector3(v):
    return Vector3(float(v[0]), float(v[1]), float(v[2]))


def stamp(t):
    """rospy.Time of a sim time [s]."""
    return rospy.Time.from_sec(max(0.0, float(t)))


def finite(*values):
    """True when every number (or every element of every sequence) is finite."""
    for v in values:
        if isinstance(v, (list, tuple, np.ndarray)):
            if not all(math.isfinite(float(x)) for x in v):
                return False
        elif not math.isfinite(float(v)):
            return False
    return True
