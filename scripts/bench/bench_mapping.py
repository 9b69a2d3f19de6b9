#!/usr/bin/env python3
"""Mapping quality in the simulator (issue 5): evaluate_mapping over generated arenas.

Runs ``evaluate_mapping --seed SEED --seeds N --json`` (the planner's scan flown by uav1 with
cameras, detectors, detection map and topological mapper; about 3-4 min real time per arena) and
records the summary next to the acceptance of issue 5 (over 20 arenas there; N = 3 by default
to keep `make bench` short, BENCH_MAPPING_SEEDS=20 for the acceptance run).  Figures:
mapping_map_rate (runs that gave a map), mapping_w_order_rate, mapping_uav_stack_rate,
mapping_channel_center_median_m, mapping_channel_center_max_m, mapping_channel_heading_median_rad,
mapping_brick_line_max_m (errors in the scanning UAV's GPS frame in which each object was seen,
mapping.evaluation.seen_offsets; NaN -> not recorded), and mapping_mean_frame_channel_center_median_m,
mapping_mean_frame_brick_line_max_m (the same in the mean GPS frame of each whole scan).
"""
import json
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from results import record  # noqa: E402

TARGETS = {'w_order_rate': '>= 1.0', 'uav_stack_rate': '>= 1.0', 'channel_center_median_m': '<= 0.15 m',
           'channel_center_max_m': '<= 0.40 m', 'channel_heading_median_rad': '<= 0.03 rad',
           'brick_line_max_m': '<= 0.30 m'}


def main():
    seeds = int(os.environ.get('BENCH_MAPPING_SEEDS', '3'))
    first = int(os.environ.get('BENCH_MAPPING_FIRST_SEED', '1'))
    out = subprocess.run(['rosrun', 'wall_building', 'evaluate_mapping', '--seed', str(first),
                          '--seeds', str(seeds), '--json'], stdout=subprocess.PIPE, text=True)
    rows = [json.loads(line) for line in out.stdout.splitlines() if line.startswith('{')]
    summary = [r for r in rows if r.get('summary')]
    if not summary:
        print('bench_mapping: evaluate_mapping printed no summary (exit %d)' % out.returncode)
        return 1
    s = summary[0]
    for r in rows:
        if not r.get('summary'):
            print('seed %s: map %s %s' % (r['seed'], r['map_ok'], r['failure']))
    record('mapping_map_rate', s['maps'] / s['runs'], '', 'every run gives a map; %d arenas' % s['runs'])
    for k, target in TARGETS.items():
        v = s['values'].get(k)
        if v is None or not math.isfinite(v):
            print('mapping_%s: - (no value: %d of %d runs without a map)   (issue 5: %s)'
                  % (k, s['runs'] - s['maps'], s['runs'], target))
            continue
        record('mapping_' + k, v, '', 'issue 5: %s' % target)
    for k in ('channel_center_median_m', 'brick_line_max_m'):
        v = s.get('mean_frame', {}).get('values', {}).get(k)
        if v is not None and math.isfinite(v):
            record('mapping_mean_frame_' + k, v, '', 'issue 5: %s (in the seen frame)' % TARGETS[k])
    return 0


if __name__ == '__main__':
    sys.exit(main())
