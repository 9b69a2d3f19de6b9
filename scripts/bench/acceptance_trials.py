#!/usr/bin/env python3
"""Issue 7 acceptance over several seeds: full simulated trials, one after the other.

    scripts/ros_env.sh python3 scripts/bench/acceptance_trials.py [--seeds 1 2 3 4 5]
        [--duration 1500] [--out build/acceptance] [-- extra run_trial arguments]

Each seed runs ``run_trial --seed N --report OUT/seed_N`` (its own ROS master on a free port) and
its report.json is read back.  Printed: one line per seed (bricks placed correctly, placed,
grasped/tried, dropped, bounced, layers reached per channel, BLUE placed, collisions, border
events, crashes, map source) and the acceptance verdicts of the issue:

* median bricks placed correctly >= 20 (the paper placed 10 in its first trial),
* both layers reached on at least one channel (in at least one trial),
* BLUE bricks placed (in at least one trial),
* no UAV-UAV collision and no border violation (in any trial).

The figures go to build/bench/results.json (``acceptance_*`` keys).  Not part of ``make bench``
(the name does not match bench_*.py): five 25-minute trials take about an hour of wall time on
two idle cores.  A seed whose run_trial fails or writes no report counts as 0 bricks and is named.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from results import record  # noqa: E402

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..'))
TARGET_MEDIAN = 20   # issue 7 acceptance


def summarise(rep):
    """The figures of one report.json (dict) that the acceptance needs."""
    score, bricks, ev = rep.get('score', {}), rep.get('bricks', {}), rep.get('events', {})
    by_layer = score.get('placed_by_colour_layer', {}) or {}
    blue = sum(int(n) for n in (by_layer.get('BLUE') or by_layer.get('blue') or {}).values())
    layers = {str(k): v for k, v in (rep.get('layers_reached') or {}).items()}
    return {'placed_correctly': int(score.get('placed_correctly', 0) or 0),
            'placed': int(bricks.get('placed', 0) or 0),
            'grasped': int(bricks.get('grasped', 0) or 0),
            'grasp_attempts': int(bricks.get('grasp_attempts', 0) or 0),
            'dropped': int(bricks.get('dropped', 0) or 0),
            'bounced': int(bricks.get('bounced', 0) or 0),
            'points': score.get('points'), 'mistakes': score.get('mistakes'),
            'layers_reached': layers,
            'both_layers': any((v or 0) >= 2 for v in layers.values()),
            'blue_placed': blue,
            'collisions': int(ev.get('collisions', 0) or 0),
            'border': int(ev.get('border', 0) or 0),
            'crashes': int(ev.get('crashes', 0) or 0),
            'map_source': rep.get('map_source'),
            'sim_duration_s': rep.get('sim_duration_s'),
            'wall_time_s': rep.get('wall_time_s')}


def verdicts(rows):
    """Acceptance verdicts over the per-seed summaries: {name: (ok, text)}."""
    ok_rows = [r for r in rows if r is not None]
    placed = [r['placed_correctly'] if r else 0 for r in rows]
    med = statistics.median(placed) if placed else 0.0
    out = {'median': (med >= TARGET_MEDIAN,
                      'median bricks placed correctly %.1f (target >= %d; paper: 10 in its first trial)'
                      % (med, TARGET_MEDIAN)),
           'both_layers': (any(r['both_layers'] for r in ok_rows),
                           'both layers reached on a channel in %d of %d trials'
                           % (sum(r['both_layers'] for r in ok_rows), len(rows))),
           'blue': (any(r['blue_placed'] > 0 for r in ok_rows),
                    'BLUE bricks placed correctly: %d in all trials' % sum(r['blue_placed'] for r in ok_rows)),
           'collisions': (bool(ok_rows) and all(r['collisions'] == 0 for r in ok_rows),
                          'UAV-UAV collisions: %d in all trials' % sum(r['collisions'] for r in ok_rows)),
           'border': (bool(ok_rows) and all(r['border'] == 0 for r in ok_rows),
                      'border violations: %d in all trials' % sum(r['border'] for r in ok_rows))}
    return med, out


def run_seed(seed, duration, out_dir, extra):
    report_dir = os.path.join(out_dir, 'seed_%d' % seed)
    cmd = [os.path.join(ROOT, 'scripts', 'ros_env.sh'), 'rosrun', 'wall_building', 'run_trial',
           '--seed', str(seed), '--duration', str(duration), '--report', report_dir,
           '--print-period', '30'] + list(extra)
    print('$ ' + ' '.join(cmd), flush=True)
    rc = subprocess.call(cmd)
    path = os.path.join(report_dir, 'report.json')
    if not os.path.exists(path):
        print('seed %d: run_trial exited %d without %s' % (seed, rc, path), flush=True)
        return None
    try:
        with open(path) as f:
            return summarise(json.load(f))
    except (OSError, ValueError) as e:
        print('seed %d: unreadable %s: %s' % (seed, path, e), flush=True)
        return None


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument('--seeds', type=int, nargs='+', default=[1, 2, 3, 4, 5])
    p.add_argument('--duration', type=float, default=1500.0, help='[s sim] per trial (default 25 min)')
    p.add_argument('--out', default=os.path.join(ROOT, 'build', 'acceptance'))
    p.add_argument('extra', nargs=argparse.REMAINDER, help='after --: passed to run_trial')
    a = p.parse_args(argv)
    extra = a.extra[1:] if a.extra[:1] == ['--'] else a.extra
    rows = [run_seed(s, a.duration, a.out, extra) for s in a.seeds]
    print('\nseed  correct placed grasped/tried dropped bounced layers        BLUE coll border crash map')
    for s, r in zip(a.seeds, rows):
        if r is None:
            print('%4d  no report' % s)
            continue
        print('%4d  %7d %6d %7d/%-5d %7d %7d %-13s %4d %4d %6d %5d %s'
              % (s, r['placed_correctly'], r['placed'], r['grasped'], r['grasp_attempts'], r['dropped'],
                 r['bounced'], json.dumps(r['layers_reached'], separators=(',', ':')), r['blue_placed'],
                 r['collisions'], r['border'], r['crashes'], r['map_source']))
    med, out = verdicts(rows)
    for ok, text in out.values():
        print(('PASS  ' if ok else 'FAIL  ') + text)
    record('acceptance_median_placed_correctly', med, 'bricks', 'target >= 20 over 5 seeds')
    record('acceptance_collisions', sum(r['collisions'] for r in rows if r), '', 'target 0')
    return 0 if all(ok for ok, _ in out.values()) else 1


if __name__ == '__main__':
    sys.exit(main())
