#!/usr/bin/env python3
"""Grasp success with and without the BRICK estimator (issue 7 acceptance: the GPS-only ablation).

Flies the grasping sub-machine (S10, mission/grasping.py) on the ROS-free plant
(test/python/mission_plant.py: the simulator World, the detector modelled as ground truth plus
its measured noise, the brick position placed with the UAV's GPS pose) over N seeds, once with the
visual servoing of the paper (grasp.brick_estimator true: BRICK estimator below 0.8 m, Sec. 6.2)
and once GPS-only (grasp.brick_estimator false: the whole grasp in the GPS frame on the detected
brick, the controller's 0.5 m GPS floor), and prints both success rates next to the paper's claim
(Sec. 1: "relying on a traditional GPS ... making a precise grasping manoeuvre an unfavorable
probabilistic event").  A success is S10 ending 'grasped' with the brick held; per run also the
magnet descents, the grasp offset from the brick's centre of mass and why descents were aborted.

    scripts/ros_env.sh python3 scripts/bench/bench_grasp_ablation.py [--seeds N] [--first S]
        [--reports NORMAL_DIR GPS_ONLY_DIR]

``--reports`` also prints bricks.grasp_success of two run_trial report folders (a normal run and
one with ``--gps-only``) side by side.  BENCH_GRASP_SEEDS sets N for ``make bench`` (default 10).
Figures: grasp_success_brick, grasp_success_gps_only, grasp_offset_median_brick_m,
grasp_offset_median_gps_only_m, grasp_descents_mean_brick, grasp_descents_mean_gps_only.
"""
import argparse
import json
import os
import re
import statistics
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, '..', '..'))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(ROOT, 'test', 'python'))
try:
    import wall_building  # noqa: F401  (the devel space's package when run through ros_env.sh)
except ImportError:
    sys.path.insert(0, os.path.join(ROOT, 'src'))

from results import record  # noqa: E402

ARENA = os.path.join(ROOT, 'config', 'arenas', 'default.yaml')
PAPER = 'paper Sec. 1/6: GPS-only grasping is unreliable ("an unfavorable probabilistic event")'
MODES = (('brick', True), ('gps_only', False))


def one_grasp(arena, seed, brick_estimator, colour):
    """(outcome, descents, offset [m] or None, abort reasons, wall s) of one S10 from take-off."""
    from mission_plant import SimPort, airborne, make_context, with_plan
    from wall_building.mission.grasping import grasping_machine
    t0 = time.monotonic()
    port = SimPort(arena, 'uav1', seed=seed, time_limit=250.0)
    ctx = with_plan(make_context(port, overrides={'grasp': {'brick_estimator': brick_estimator}}))
    ctx.item = next(it for it in ctx.plan.items if it.colour == colour)
    airborne(port)
    outcome = grasping_machine(ctx).execute()
    held = port.gripper().gripping
    ok = outcome == 'grasped' and held
    att = [e for e in port.world.events if e.kind == 'BRICK_ATTACHED']
    offset = att[-1].value if ok and att else None
    aborts = [re.sub(r'-?\d+\.\d+', 'x', m.group(1)) for _, _, text in port.log
              for m in [re.search(r'grasp aborted \((.*)\)', text)] if m]
    return ('grasped' if ok else outcome), ctx.grasp.get('attempts', 0), offset, aborts, \
        time.monotonic() - t0


def plant(seeds):
    from wall_building.arena import load_arena
    arena = load_arena(ARENA)
    rows = {m: [] for m, _ in MODES}
    print('%-5s %-6s | %-28s | %-28s' % ('seed', 'brick', 'BRICK estimator (paper)', 'GPS-only'))
    for seed in seeds:
        colour = 'RED' if seed % 2 else 'GREEN'
        cells = []
        for mode, flag in MODES:
            r = one_grasp(arena, seed, flag, colour)
            rows[mode].append(r)
            cells.append('%-8s %d desc. %s' % (r[0], r[1], '%.3f m' % r[2] if r[2] is not None
                                                else '-'))
        print('%-5d %-6s | %-28s | %-28s' % (seed, colour, cells[0], cells[1]), flush=True)
    n = len(seeds)
    for mode, _ in MODES:
        rs = rows[mode]
        ok = [r for r in rs if r[0] == 'grasped']
        why = {}
        for r in rs:
            for a in r[3]:
                why[a] = why.get(a, 0) + 1
        print('%s: %d of %d grasped; aborted descents: %s' % (
            mode, len(ok), n, ', '.join('%d x %s' % (k, w) for w, k in
                                        sorted(why.items(), key=lambda x: -x[1])) or 'none'))
    for mode, _ in MODES:
        rs = rows[mode]
        ok = [r for r in rs if r[0] == 'grasped']
        record('grasp_success_' + mode, len(ok) / n, '',
               ('%d seeds, plant; ' % n) + ('paper: visual servoing grasps reliably'
                                            if mode == 'brick' else PAPER))
        if ok:
            record('grasp_offset_median_%s_m' % mode, statistics.median(r[2] for r in ok), 'm',
                   'magnet pair to the brick centre of mass; plates are 0.20-0.30 m long')
        record('grasp_descents_mean_' + mode, statistics.mean(r[1] for r in rs), '',
               'magnet descents per S10 (max_grasp_attempts 3)')


def reports(normal, gps_only):
    print('run_trial reports (bricks.grasp_success):')
    for label, d in (('normal', normal), ('gps-only', gps_only)):
        with open(os.path.join(d, 'report.json')) as f:
            rep = json.load(f)
        gs = rep['bricks'].get('grasp_success') or {}
        print('  %-8s %s: gps_only=%s, %s of %s grasped (%s still in S10 at the end; rate %s, '
              '%s), dropped %s, %.0f s sim' % (
                  label, d, rep.get('gps_only'), gs.get('grasped'), gs.get('attempts'),
                  gs.get('in_progress', '?'), gs.get('rate'), gs.get('source'),
                  rep['bricks'].get('dropped'), rep.get('sim_duration_s', 0.0)))
    print('  (%s)' % PAPER)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    p.add_argument('--seeds', type=int, default=int(os.environ.get('BENCH_GRASP_SEEDS', '10')))
    p.add_argument('--first', type=int, default=1)
    p.add_argument('--reports', nargs=2, metavar=('NORMAL_DIR', 'GPS_ONLY_DIR'))
    a = p.parse_args(argv)
    if a.seeds < 1:
        p.error('--seeds must be >= 1')
    plant(list(range(a.first, a.first + a.seeds)))
    if a.reports:
        reports(*a.reports)
    return 0


if __name__ == '__main__':
    sys.exit(main())
