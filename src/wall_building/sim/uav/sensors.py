"""On-board sensors of the simulated UAV: IMU, Garmin LIDAR-Lite v3 altimeter, 6S battery.

ROS-free; noise from seeded :class:`~.noise.NormalPool` streams.  Units SI; body frame FLU.
"""
import math

import numpy as np

from .attitude import rpy_to_rot

# open-circuit voltage of one LiPo cell vs state of charge (typical discharge curve; chosen)
_OCV = ((0.0, 3.27), (0.05, 3.61), (0.1, 3.69), (0.2, 3.73), (0.3, 3.77), (0.4, 3.79), (0.5, 3.82),
        (0.6, 3.87), (0.7, 3.92), (0.8, 3.98), (0.9, 4.06), (1.0, 4.20))


def cell_ocv(soc):
    """Open-circuit voltage [V] of one LiPo cell at state of charge ``soc`` [0..1]."""
    if soc <= 0.0:
        return _OCV[0][1]
    if soc >= 1.0:
        return _OCV[-1][1]
    for (s0, v0), (s1, v1) in zip(_OCV, _OCV[1:]):
        if soc <= s1:
            return v0 + (v1 - v0) * (soc - s0) / (s1 - s0)
    return _OCV[-1][1]


class Imu:
    """PixHawk IMU/attitude as streamed to the on-board computer.

    :meth:`sample` returns (quaternion x, y, z, w of body -> world, angular velocity [rad/s] body,
    linear acceleration [m/s^2] body = specific force R^T (a + g e_z), i.e. +g up when at rest),
    each with white noise (``sensors.imu``)."""

    def __init__(self, p, normal):
        self.sg = float(p['gyro_sigma'])
        self.sa = float(p['accel_sigma'])
        self.so = float(p['orientation_sigma'])
        self._n = normal

    def sample(self, q, w, a, R, g):
        n, so = self._n, self.so
        qw, qx, qy, qz = q
        # small rotation noise: q * (1, d/2)
        dx, dy, dz = 0.5 * so * n(), 0.5 * so * n(), 0.5 * so * n()
        rw = qw - qx * dx - qy * dy - qz * dz
        rx = qx + qw * dx + qy * dz - qz * dy
        ry = qy + qw * dy - qx * dz + qz * dx
        rz = qz + qw * dz + qx * dy - qy * dx
        k = 1.0 / math.sqrt(rw * rw + rx * rx + ry * ry + rz * rz)
        ax, ay, az = a[0], a[1], a[2] + g
        acc = (R[0] * ax + R[3] * ay + R[6] * az + self.sa * n(),
               R[1] * ax + R[4] * ay + R[7] * az + self.sa * n(),
               R[2] * ax + R[5] * ay + R[8] * az + self.sa * n())
        gyro = (w[0] + self.sg * n(), w[1] + self.sg * n(), w[2] + self.sg * n())
        return (np.array((rx * k, ry * k, rz * k, rw * k)), np.array(gyro), np.array(acc))


class Garmin:
    """Garmin LIDAR-Lite v3 on its mount; the ray is the mount frame's +x axis.

    :param p: ``sensors.garmin``; :param normal: noise stream; :param xyz, rpy: mount in the body
    frame (uav_frames.yaml ``frames.garmin``)."""

    def __init__(self, p, normal, xyz, rpy):
        self.min_range = float(p['min_range'])
        self.max_range = float(p['max_range'])
        self.sigma = float(p['sigma'])
        self.sigma_near = float(p['sigma_near'])
        self.period = 1.0 / float(p['rate'])
        self._n = normal
        self.xyz = tuple(xyz)
        m = rpy_to_rot(*rpy)
        self.dir_body = (m[0], m[3], m[6])      # mount +x axis in the body frame

    def ray(self, px, py, pz, R):
        """World (origin (3,), unit direction (3,)) numpy arrays of the ray for pose (p, R)."""
        bx, by, bz = self.xyz
        dx, dy, dz = self.dir_body
        o = (px + R[0] * bx + R[1] * by + R[2] * bz, py + R[3] * bx + R[4] * by + R[5] * bz,
             pz + R[6] * bx + R[7] * by + R[8] * bz)
        d = (R[0] * dx + R[1] * dy + R[2] * dz, R[3] * dx + R[4] * dy + R[5] * dz,
             R[6] * dx + R[7] * dy + R[8] * dz)
        return np.array(o), np.array(d)

    def measure(self, true_range):
        """Noisy range [m] for a true range [m], or None outside [min_range, max_range]."""
        if true_range is None or not (self.min_range <= true_range <= self.max_range):
            return None
        s = self.sigma if true_range >= 1.0 else self.sigma_near
        r = true_range + s * self._n()
        return r if r >= self.min_range else self.min_range


class Battery:
    """One LiPo pack: energy integrated from rotor power (momentum theory) + avionics power.

    Rotor electrical power ``P_i = T_i^1.5 / (sqrt(2 rho A) FM eta)`` (A = prop disc area); pack
    voltage ``V = cells * OCV(soc) - I R`` with ``I = P / V``.  25.2 V full for 6S."""

    def __init__(self, p):
        self.cells = int(p['cells'])
        self.capacity_as = float(p['capacity']) * 3600.0     # [A s]
        self.soc = float(p['initial_charge'])
        self.r_int = float(p['internal_resistance'])
        self.p_avionics = float(p['avionics_power'])
        area = math.pi * (0.5 * float(p['prop_diameter'])) ** 2
        self.k_rotor = 1.0 / (math.sqrt(2.0 * float(p['air_density']) * area)
                              * float(p['figure_of_merit']) * float(p['drive_efficiency']))
        self.current = 0.0
        self.power = 0.0
        self.voltage = self.cells * cell_ocv(self.soc)

    def update(self, dt, rotor_thrusts, motors_on):
        """Drain the pack for ``dt`` [s] with per-rotor thrusts [N]."""
        pw = self.p_avionics
        if motors_on:
            k = self.k_rotor
            for f in rotor_thrusts:
                if f > 0.0:
                    pw += k * f * math.sqrt(f)
        ocv = self.cells * cell_ocv(self.soc)
        v = self.voltage if self.voltage > 0.5 * ocv else ocv
        i = pw / v
        self.soc -= i * dt / self.capacity_as
        if self.soc < 0.0:
            self.soc = 0.0
        self.voltage = max(0.0, self.cells * cell_ocv(self.soc) - i * self.r_int)
        self.current = i
        self.power = pw
