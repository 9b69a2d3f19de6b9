#!/usr/bin/env python3
"""The complete place spots of a trial (layer 1, or ``--layer 2``) against the truth, along and across the channel:
median and spread of their errors [m] per carried brick length and per 0.1 m band of the body's
true height above the layer's surface (layer 1: the channel floor, layer 2: the top of the layer-1 bricks).  Each spot (``/<uav>/detector/place``,
GPS frame) is moved into the world by the UAV's GPS offset at that instant (``/tf`` world ->
<uav>/fcu against ``/sim/<uav>/ground_truth``) and measured in the channel the UAV is over: across
from its axis, along from the true slot after the row (the farthest end of the layer-1 bricks
resting in that channel, ``/trial/world_state``, + the 0.05 m gap + half the carried length; the
channel's start when the layer is empty).  Reads REPORT_DIR/trial.bag and REPORT_DIR/arena.yaml.

    scripts/ros_env.sh python3 scripts/analysis/trial_spot_error.py REPORT_DIR [--uav uav1 ...]
        [--incomplete] [--layer 2]

``--incomplete``: the incomplete spots instead (the free stretch's start not in view: their along
position means nothing, their across one is the channel's axis as the detector saw it).
"""
import argparse
import collections
import os
import sys

import numpy as np
import rosbag

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bag_util import channel_coords  # noqa: E402
from wall_building.arena import load_arena  # noqa: E402
from wall_building.arena import constants as K  # noqa: E402

COMPLETE = 0.99          # weight of a complete spot (detector: 1.0; incomplete ones lower)
LAYER_TOL = 0.05         # [m] a spot's z within this of its layer's surface
BRICKS = (1, 2, 3, 4)    # Body.TYPE_BRICK_*
RESTING = 1              # Body.STATE_RESTING
GAP = 0.05               # [m] the slot gap of channels 0-2 (arena constants: slot layout)


def row_ends(arena, bodies, floor, layer=1):
    """{channel index: along [m] of the farthest end of its resting bricks in ``layer``}."""
    ends = {}
    for x in bodies:
        if x.type not in BRICKS or x.state != RESTING:
            continue
        p = x.pose.position
        base = floor + (layer - 1) * K.BRICK_HEIGHT
        if not base < p.z < base + K.BRICK_HEIGHT:
            continue                        # (its centre: in the layer)
        c, a, lat = channel_coords(arena, p.x, p.y)
        if abs(lat) < 0.2 and 0.0 <= a <= c.length:
            ends[c.index] = max(ends.get(c.index, 0.0), a + 0.5 * x.size.x)
    return ends


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('report_dir')
    ap.add_argument('--uav', nargs='+', default=['uav1', 'uav2', 'uav3'])
    ap.add_argument('--min-count', type=int, default=5, help='bands with fewer spots are not printed')
    ap.add_argument('--incomplete', action='store_true', help='the incomplete spots (across only)')
    ap.add_argument('--layer', type=int, choices=(1, 2), default=1, help='the spots of this layer')
    a = ap.parse_args()
    arena = load_arena(os.path.join(a.report_dir, 'arena.yaml'))
    floor = float(arena.channels[0].floor_z)
    surface = floor + (a.layer - 1) * K.BRICK_HEIGHT
    rows = collections.defaultdict(list)
    with rosbag.Bag(os.path.join(a.report_dir, 'trial.bag')) as b:
        for uav in a.uav:
            est = truth = ends = None
            topics = ['/tf', '/sim/%s/ground_truth' % uav, '/%s/detector/place' % uav, '/trial/world_state']
            for top, m, _ in b.read_messages(topics=topics):
                if top == '/tf':
                    for tr in m.transforms:
                        if tr.header.frame_id == 'world' and tr.child_frame_id == uav + '/fcu':
                            est = tr.transform.translation
                elif top.endswith('ground_truth'):
                    truth = m.pose.pose.position
                elif top == '/trial/world_state':
                    ends = row_ends(arena, m.bodies, floor, a.layer)
                elif est is not None and truth is not None and ends is not None and m.detections:
                    d = m.detections[0]
                    if (d.weight < COMPLETE) != a.incomplete or abs(d.position.z - surface) > LAYER_TOL:
                        continue
                    x, y = d.position.x - (est.x - truth.x), d.position.y - (est.y - truth.y)
                    c_uav = channel_coords(arena, truth.x, truth.y)[0]
                    c, al, lat = channel_coords(arena, x, y)
                    if c is not c_uav:
                        continue            # a spot on another channel (the W joint)
                    slot = ends.get(c.index, 0.0) + GAP + 0.5 * d.length
                    band = round((truth.z - surface) * 10.0) / 10.0
                    rows[(round(d.length, 1), band)].append((al - slot, lat))
    if not rows:
        print('no %s layer-%d place spots in the bag' % ('incomplete' if a.incomplete else 'complete', a.layer),
              file=sys.stderr)
        return 1
    print('carried [m]  above layer [m]     n | along median    p10    p90 | across median    p10    p90  '
          '|lat| > 0.06 m')
    for (length, band) in sorted(rows):
        v = np.array(rows[(length, band)])
        if len(v) < a.min_count:
            continue
        al, lat = v[:, 0], v[:, 1]
        print('%8.1f %14.1f %9d | %+12.3f %+7.3f %+7.3f | %+13.3f %+7.3f %+7.3f %8.0f %%' % (
            length, band, len(v), np.median(al), np.percentile(al, 10), np.percentile(al, 90),
            np.median(lat), np.percentile(lat, 10), np.percentile(lat, 90), 100.0 * np.mean(np.abs(lat) > 0.06)))
    return 0


if __name__ == '__main__':
    sys.exit(main())
