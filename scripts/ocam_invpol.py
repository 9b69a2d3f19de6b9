#!/usr/bin/env python3
"""Fit the world2cam polynomial (invpol) of an OCamCalib model to its cam2world polynomial (pol).

Usage: scripts/ocam_invpol.py [config/bluefox_ocam.yaml]   -> prints an `invpol:` YAML line

Same method as OCamCalib's findinvpoly and render::OcamModel::fitInverse: sample the sensor
radius r uniformly from 0 to the radius of (fov/2 + 2 deg) off the axis, theta(r) = atan(pol(r)/r),
least-squares fit r = invpol(theta) with the lowest degree whose largest error is < 0.01 px.
"""
import math
import os
import sys

import numpy as np
import yaml


def fit_invpol(pol, fov_deg, tol=0.01, max_degree=20):
    theta_max = math.radians(fov_deg / 2 + 2) - math.pi / 2
    z = np.polynomial.polynomial.Polynomial(pol)
    r_max = 0.5
    while math.atan(z(r_max) / r_max) < theta_max:
        r_max += 0.5
        if r_max > 1e4:
            raise ValueError('pol never reaches the field of view edge')
    rs = np.linspace(0.0, r_max, 2000)
    th = np.where(rs > 0, np.arctan(z(rs) / np.maximum(rs, 1e-12)), -math.pi / 2)
    if np.any(np.diff(th) <= 0):
        raise ValueError('pol is not monotonic over the field of view')
    for deg in range(4, max_degree + 1):
        a = np.vander(th, deg + 1, increasing=True)
        coef = np.linalg.lstsq(a, rs, rcond=None)[0]
        err = float(np.max(np.abs(a @ coef - rs)))
        if err < tol:
            break
    return [float(c) for c in coef], err


def main():
    path = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
        os.path.dirname(os.path.abspath(__file__)), '..', 'config', 'bluefox_ocam.yaml')
    with open(path) as f:
        cfg = yaml.safe_load(f)
    coef, err = fit_invpol(cfg['pol'], cfg['fov_deg'])
    print(f'# fitted by scripts/ocam_invpol.py: degree {len(coef) - 1}, largest error {err:.4f} px')
    print('invpol: [' + ', '.join(repr(c) for c in coef) + ']')
    return 0


if __name__ == '__main__':
    sys.exit(main())
