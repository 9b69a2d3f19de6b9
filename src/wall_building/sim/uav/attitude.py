"""Rotation helpers on plain Python floats and the attitude part of the SE(3) controller.

Conventions: quaternions are (w, x, y, z) tuples internally (``imu()`` outputs x, y, z, w);
rotation matrices are row-major 9-tuples ``(r00, r01, r02, r10, ..., r22)`` mapping body -> world;
heading = ``atan2(r10, r00)`` (angle of the body x axis projected to the world xy plane, CCW
from +x, radians), as in the MRS UAV System.
"""
import math

PI = math.pi
TWO_PI = 2.0 * math.pi


def wrap(a):
    """Angle ``a`` [rad] wrapped to [-pi, pi)."""
    return (a + PI) % TWO_PI - PI


def quat_to_rot(qw, qx, qy, qz):
    """Row-major rotation matrix (9-tuple) of a unit quaternion."""
    xx, yy, zz = qx * qx, qy * qy, qz * qz
    xy, xz, yz = qx * qy, qx * qz, qy * qz
    wx, wy, wz = qw * qx, qw * qy, qw * qz
    return (1.0 - 2.0 * (yy + zz), 2.0 * (xy - wz), 2.0 * (xz + wy),
            2.0 * (xy + wz), 1.0 - 2.0 * (xx + zz), 2.0 * (yz - wx),
            2.0 * (xz - wy), 2.0 * (yz + wx), 1.0 - 2.0 * (xx + yy))


def rpy_to_rot(roll, pitch, yaw):
    """R = Rz(yaw) Ry(pitch) Rx(roll) as a row-major 9-tuple (tf / URDF convention)."""
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return (cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,
            sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,
            -sp, cp * sr, cp * cr)


def rot_yaw_left(yaw, r):
    """Rz(yaw) @ R for a row-major 9-tuple R (rotate a body->world matrix about world z)."""
    c, s = math.cos(yaw), math.sin(yaw)
    return (c * r[0] - s * r[3], c * r[1] - s * r[4], c * r[2] - s * r[5],
            s * r[0] + c * r[3], s * r[1] + c * r[4], s * r[2] + c * r[5],
            r[6], r[7], r[8])


def heading_of(r):
    """Heading [rad] of a row-major body->world rotation."""
    return math.atan2(r[3], r[0])


def desired_rotation(fx, fy, fz, heading):
    """Desired body->world rotation with body z along the force (fx, fy, fz) and the given heading.

    Heading-preserving ("oblique projection", the MRS ``rotation_matrix: 1`` option): the body
    x axis lies in the vertical plane of the heading, so ``heading_of(result) == heading`` exactly.
    Returns (row-major 9-tuple, unit z axis (3-tuple)).
    """
    n = math.sqrt(fx * fx + fy * fy + fz * fz)
    if n < 1e-9:
        zx, zy, zz = 0.0, 0.0, 1.0
    else:
        zx, zy, zz = fx / n, fy / n, fz / n
    if zz < 1e-3:          # cannot happen with the tilt limit; keep it finite anyway
        zz = 1e-3
    c, s = math.cos(heading), math.sin(heading)
    w = -(c * zx + s * zy) / zz
    m = math.sqrt(1.0 + w * w)
    xx, xy, xz = c / m, s / m, w / m
    # y = z x x
    yx = zy * xz - zz * xy
    yy = zz * xx - zx * xz
    yz = zx * xy - zy * xx
    return (xx, yx, zx, xy, yy, zy, xz, yz, zz), (zx, zy, zz)


def attitude_rate_command(rd, r, kq_xy, kq_z, heading_rate):
    """Body-rate command [rad/s] of the SE(3) attitude law (Lee et al. [6]).

    ``e_R = 1/2 vee(Rd^T R - R^T Rd)``, ``omega_cmd = -kq e_R + heading_rate * R^T e_z``.

    :param rd: desired rotation (row-major 9-tuple)
    :param r: current (estimated) rotation (row-major 9-tuple)
    :param kq_xy: roll/pitch gain [1/s]; :param kq_z: yaw gain [1/s]
    :param heading_rate: feed-forward heading rate [rad/s]
    :return: (wx, wy, wz) body frame
    """
    # M = Rd^T R ; M[i][j] = sum_k rd[3k+i] * r[3k+j]; only the off-diagonal terms are needed
    m01 = rd[0] * r[1] + rd[3] * r[4] + rd[6] * r[7]
    m02 = rd[0] * r[2] + rd[3] * r[5] + rd[6] * r[8]
    m10 = rd[1] * r[0] + rd[4] * r[3] + rd[7] * r[6]
    m12 = rd[1] * r[2] + rd[4] * r[5] + rd[7] * r[8]
    m20 = rd[2] * r[0] + rd[5] * r[3] + rd[8] * r[6]
    m21 = rd[2] * r[1] + rd[5] * r[4] + rd[8] * r[7]
    ex = 0.5 * (m21 - m12)
    ey = 0.5 * (m02 - m20)
    ez = 0.5 * (m10 - m01)
    return (-kq_xy * ex + heading_rate * r[6],
            -kq_xy * ey + heading_rate * r[7],
            -kq_z * ez + heading_rate * r[8])
