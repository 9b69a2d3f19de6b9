#!/usr/bin/env python3
"""The BRICK estimator's input against the truth in a trial: every
``estimation_manager/brick/measurement`` (the UAV in the tracked brick's frame, eq. 7) compared with
the true body position relative to the nearest brick, as the median error in the body frame per
band of height above the brick.  Reads REPORT_DIR/trial.bag of run_trial (any UAV).

    scripts/ros_env.sh python3 scripts/analysis/trial_brick_measurement.py REPORT_DIR [--uav uav1]
"""
import argparse
import math
import os
import sys

import numpy as np
import rosbag

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bag_util import body_frame, nearest, yaw  # noqa: E402

BANDS = ((1.5, 9.0), (1.0, 1.5), (0.8, 1.0), (0.6, 0.8), (0.45, 0.6), (0.3, 0.45), (0.0, 0.3))  # [m]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('report_dir')
    ap.add_argument('--uav', default='uav1')
    a = ap.parse_args()
    gt_t, gt, ws_t, ws, meas = [], [], [], [], []
    with rosbag.Bag(os.path.join(a.report_dir, 'trial.bag')) as b:
        for top, m, _ in b.read_messages(topics=['/sim/%s/ground_truth' % a.uav, '/trial/world_state',
                                                 '/%s/estimation_manager/brick/measurement' % a.uav]):
            if top.endswith('ground_truth'):
                p = m.pose.pose
                gt_t.append(m.header.stamp.to_sec())
                gt.append((p.position.x, p.position.y, p.position.z, yaw(p.orientation)))
            elif top == '/trial/world_state':
                ws_t.append(m.header.stamp.to_sec())
                ws.append([(x.pose.position.x, x.pose.position.y, x.pose.position.z) for x in m.bodies
                           if 1 <= x.type <= 4])
            else:
                p = m.pose
                meas.append((m.header.stamp.to_sec(), p.position.x, p.position.y, p.position.z, yaw(p.orientation)))
    if not meas or not gt or not ws:
        print('no measurements, ground truth or world state in the bag', file=sys.stderr)
        return 1
    rows = []
    for t, rx, ry, rz, yp in meas:
        bx, by, bz, byaw = nearest(gt_t, gt, t)
        br = min(nearest(ws_t, ws, t), key=lambda q: math.hypot(q[0] - bx, q[1] - by))
        eta = byaw - yp                                   # the brick frame's heading (eq. 6)
        mx = math.cos(eta) * rx - math.sin(eta) * ry      # measured body - brick, world
        my = math.sin(eta) * rx + math.cos(eta) * ry
        ex, ey = body_frame(byaw, mx - (bx - br[0]), my - (by - br[1]))
        rows.append((bz - br[2], ex, ey, rz - (bz - br[2])))
    r = np.array(rows)
    print('%d measurements of %s; error = measured - true, body frame (x forward, y left)' % (len(r), a.uav))
    for lo, hi in BANDS:
        s = r[(r[:, 0] >= lo) & (r[:, 0] < hi)]
        if len(s):
            print('body %.2f-%.2f m above the brick centre: n %4d  median x %+.3f y %+.3f  height %+.3f m  '
                  '|e| p90 %.3f m' % (lo, hi, len(s), np.median(s[:, 1]), np.median(s[:, 2]), np.median(s[:, 3]),
                                     np.percentile(np.hypot(s[:, 1], s[:, 2]), 90)))
    return 0


if __name__ == '__main__':
    sys.exit(main())
