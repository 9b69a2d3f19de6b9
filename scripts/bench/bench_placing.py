#!/usr/bin/env python3
"""Placing on the ROS-free plant: how many released bricks stay, and whether the release check
tells it right (issue 7; paper Sec. 8 / Table 2: 7 of 17 released bricks bounced off, 41 %).

Flies one grasp (S10) and one placing (S12, mission/placing.py) per seed on the plant
(test/python/mission_plant.py: the simulator World and its stay-or-bounce model, the place
detector modelled from ground truth plus noise, blind below 1.1 m while a brick is carried as the
rendered detector measured) and prints per outcome the counts (the check's verdict / the truth)
and the lateral release error the simulator charged.

    scripts/ros_env.sh python3 scripts/bench/bench_placing.py [--seeds N] [--first S]
        [--occlusion SHARE] [--set section.key=value ...]

``--occlusion SHARE`` (default 0.2): the plant's detector hides the wall under the body while a
brick is carried and gives SHARE of complete spots 0.2-0.7 m too far (mission_plant.py), as the
ROS trials showed; 0 = the ideal detector model.
``--set`` overrides mission parameters (e.g. ``--set place.release_gap=0.25``).
BENCH_PLACING_SEEDS sets N for ``make bench`` (default 10).
Figures: placing_stayed, placing_check_correct, placing_lateral_median_m.
"""
import argparse
import os
import re
import statistics
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, '..', '..'))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(ROOT, 'test', 'python'))
try:
    import wall_building  # noqa: F401  (the devel space's package when run through ros_env.sh)
except ImportError:
    sys.path.insert(0, os.path.join(ROOT, 'src'))

from results import record  # noqa: E402

PAPER = 'paper Table 2: 10 of 17 released bricks stayed (59 %)'


def overrides(pairs):
    out = {}
    for a in pairs:
        k, _, v = a.partition('=')
        sec, _, key = k.partition('.')
        if not (sec and key and v):
            raise SystemExit('--set expects section.key=value, got %r' % a)
        out.setdefault(sec, {})[key] = _value(v)
    return out or None


def _value(v):
    """A --set value: true / false, a number, else the string (e.g. an estimator name)."""
    if v.lower() in ('true', 'false'):
        return v.lower() == 'true'
    try:
        return float(v)
    except ValueError:
        return v


def run(seed, ov, occlusion=0.0):
    from mission_plant import SimPort, airborne, make_context, with_plan
    from wall_building.arena import load_arena
    from wall_building.mission.grasping import grasping_machine
    from wall_building.mission.placing import placing_machine
    arena = load_arena(os.path.join(ROOT, 'config', 'arenas', 'default.yaml'))
    port = SimPort(arena, 'uav1', seed=seed, time_limit=250.0)
    if occlusion:
        port.occlusion, port.spot_outliers = True, occlusion
    ctx = with_plan(make_context(port, overrides=ov))
    airborne(port)
    if grasping_machine(ctx).execute() != 'grasped':
        return 'not grasped', None, None, None
    bid = port.env.gripper_state(port.name).brick_id
    verdict = placing_machine(ctx).execute()
    truth = port.env.brick(bid).state == 'ON_WALL'
    lat = al = None
    for e in port.world.events:
        if e.other == bid and e.kind in ('BRICK_BOUNCED', 'BRICK_ON_WALL'):
            m = re.search(r'lat (-?[\d.]+)', e.text)
            lat = abs(float(m.group(1))) if m else None
        if e.other == bid and e.kind == 'BRICK_ON_WALL':
            m = re.search(r'along (-?[\d.]+)', e.text)
            # the first slot's centre: the spot gap after the channel's start + half the brick
            al = float(m.group(1)) - (0.05 + 0.5 * ctx.item.length) if m else None
    return verdict, truth, lat, al


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--seeds', type=int, default=int(os.environ.get('BENCH_PLACING_SEEDS', 10)))
    ap.add_argument('--first', type=int, default=11)
    ap.add_argument('--set', nargs='*', default=[], metavar='SECTION.KEY=VALUE')
    ap.add_argument('--occlusion', type=float, default=0.2, metavar='SHARE',
                    help='the plant\'s place detector as the ROS trials showed it (the wall under the '
                    'body hidden while a brick is carried) with this share of stray complete spots; '
                    '0 = the ideal detector model (default 0.2)')
    args = ap.parse_args()
    ov = overrides(args.set)
    print('placing bench: %d seeds from %d, overrides %s, occlusion %.2f' % (
        args.seeds, args.first, ov, args.occlusion))
    rows = [run(s, ov, args.occlusion) for s in range(args.first, args.first + args.seeds)]
    released = [r for r in rows if r[1] is not None]
    counts = {}
    for v, t, _, _ in released:
        k = '%s / %s' % (v, 'on the wall' if t else 'off the wall')
        counts[k] = counts.get(k, 0) + 1
    stayed = sum(1 for r in released if r[1])
    right = sum(1 for v, t, _, _ in released if (v == 'placed') == t)
    als = [r[3] for r in released if r[3] is not None]
    lats = [r[2] for r in released if r[2] is not None]
    n = max(1, len(released))
    print('check verdict / truth: %s' % ', '.join('%s: %d' % kv for kv in sorted(counts.items())))
    print('%-44s %-22s %s' % ('figure', 'measured', 'reference'))
    print('%-44s %-22s %s' % ('released bricks that stayed', '%d/%d' % (stayed, len(released)), PAPER))
    print('%-44s %-22s %s' % ('release check verdict right', '%d/%d' % (right, len(released)), 'all'))
    if lats:
        print('%-44s %-22s %s' % ('|lateral error| at the wall, median / max', '%.3f / %.3f m' % (
            statistics.median(lats), max(lats)), 'sim bounce model calibrated at N(0, 0.08 m)'))
    if als:
        print('%-44s %-22s %s' % ('along error on the wall, median / max |.|', '%+.3f / %.3f m' % (
            statistics.median(als), max(abs(a) for a in als)), 'scoring.SLOT_TOL 0.15 m'))
    record('placing_stayed', stayed / n, '', '%d seeds, plant; %s' % (args.seeds, PAPER))
    record('placing_check_correct', right / n, '', 'release check verdict against the truth')
    if lats:
        record('placing_lateral_median_m', statistics.median(lats), 'm', 'brick centre to channel axis')


if __name__ == '__main__':
    main()
