"""``evaluate_mapping``: fly the simulated scan over arenas and print the map's errors (issue 5).

    rosrun wall_building evaluate_mapping --arena FILE [--seed N] [--json]
    rosrun wall_building evaluate_mapping --seed N [--seeds M] [--json]

Each run starts its own ROS master (a free port) with launch/evaluate_mapping.launch: the
simulator with cameras and detectors, the detection map and topological mapper of uav1, and the
scanning flight (ros/mapping_scan_flight.py, in lockstep with the simulator), which writes a
result file.  This script (no rospy) then compares the map with the arena (mapping.evaluation)
and prints it; ``--seeds M`` runs seeds N .. N+M-1 (generated arenas) and prints a summary table
with the acceptance of issue 5.  ``--json`` prints one JSON object per arena instead (and the
summary as a last object with ``"summary": true``).  Errors are given in the scanning UAV's GPS
frame in which each object was seen (the map minus the UAV's estimate - truth offset averaged
while it flew within mapping.evaluation.SEEN_RADIUS of the object, evaluation.seen_offsets: the
GPS offset drifts by up to ~1 m during the scan, and the map cannot know that drift); the same
errors in the mean GPS frame of the whole scan are under ``mean_frame`` and against the raw
truth under ``raw``.

Exit status: 0 when every run produced a map and the acceptance passed, 1 otherwise (every
failure is reported), 2 on bad arguments.
"""
import argparse
import json
import os
import signal
import socket
import subprocess
import sys
import time

import numpy as np
import yaml

from wall_building.arena import generate_arena, load_arena
from wall_building.arena.loader import dump_arena_yaml
from wall_building.mapping import ArenaMap, BrickLine, MapChannel, StackMap
from wall_building.mapping.evaluation import (SEEN_RADIUS, evaluate_map, failed_evaluation,
                                              format_evaluation, format_table, hypothesis_stats,
                                              jsonable, seen_offsets, summarize)

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.realpath(__file__)), '..', '..', '..'))


def free_port():
    s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    s.bind(('127.0.0.1', 0))
    port = s.getsockname()[1]
    s.close()
    return port


def map_from_result(d):
    """mapping.ArenaMap of the result file's 'map' (ros/mapping_scan_flight.map_msg_to_dict)."""
    chans = [MapChannel(int(c['index']), np.array(c['center'][:2], float), float(c['heading']),
                        float(c['length']), float(c['center'][2])) for c in d['channels']]
    lines = [BrickLine(ln['colour'], np.array(ln['center'], float), float(ln['heading']),
                       float(ln['length']), int(ln['count'])) for ln in d['lines']]
    st = d['uav_stack']
    poly = np.array(st['polygon'], float)
    size = (np.array([np.hypot(*(poly[1] - poly[0])), np.hypot(*(poly[2] - poly[1]))])
            if len(poly) == 4 else np.zeros(2))
    return ArenaMap(chans, lines, StackMap(np.array(st['center'], float), float(st['heading']), size),
                    d.get('source_uav', ''), float(d.get('stamp', 0.0)))


def run_once(arena_file, seed, out_dir, rtf, timeout, quiet):
    """Run one scan; returns the result dict (with 'failure' when something went wrong)."""
    out_dir = os.path.abspath(out_dir)
    os.makedirs(out_dir, exist_ok=True)
    result_file = os.path.join(out_dir, 'result.json')
    if os.path.exists(result_file):
        os.unlink(result_file)
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI='http://localhost:%d' % port)
    cmd = ['roslaunch', '-p', str(port), 'wall_building', 'evaluate_mapping.launch',
           'arena:=%s' % os.path.abspath(arena_file), 'seed:=%d' % seed, 'rtf:=%g' % rtf,
           'result_file:=%s' % result_file, 'map_file:=%s' % os.path.join(out_dir, 'arena_map.yaml'),
           'detection_map_file:=%s' % os.path.join(out_dir, 'detection_map.yaml')]
    log_path = os.path.join(out_dir, 'launch.log')
    t0 = time.monotonic()
    with open(log_path, 'w') as log:
        proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=env, start_new_session=True)
        try:
            proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            pass
        finally:
            _stop(proc)
    wall = time.monotonic() - t0
    if not quiet:
        print('  run finished in %.0f s real time (log %s)' % (wall, log_path), file=sys.stderr, flush=True)
    try:
        with open(result_file) as f:
            res = json.load(f)
    except (OSError, ValueError) as e:
        res = {'ok': False, 'failure': 'no result file (%s); see %s' % (e, log_path)}
    res['wall_time'] = wall
    return res


def _stop(proc):
    """SIGINT the launch's process group (roslaunch shuts its nodes down), then SIGKILL."""
    for sig, wait in ((signal.SIGINT, 20.0), (signal.SIGTERM, 5.0), (signal.SIGKILL, 5.0)):
        if proc.poll() is not None:
            return
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            return
        try:
            proc.wait(timeout=wait)
        except subprocess.TimeoutExpired:
            continue


def evaluate_result(res, arena):
    """(evaluation in the GPS frame each object was seen in, evaluation in the scan's mean GPS
    frame, raw evaluation) of a result dict; without a track (older result files) the first is
    the second.  Failures never raise."""
    if not res.get('ok') or 'map' not in res:
        e = failed_evaluation(arena, res.get('failure') or 'no map')
        return e, e, e
    try:
        amap = map_from_result(res['map'])
    except (KeyError, TypeError, ValueError, IndexError) as err:
        e = failed_evaluation(arena, 'malformed map in the result file: %r' % (err,))
        return e, e, e
    offset = res.get('gps_offset')
    mean = evaluate_map(amap, arena, offset=offset)
    seen = mean
    if res.get('track'):
        try:
            offs = seen_offsets(res['track'], arena)
        except ValueError as err:
            seen = failed_evaluation(arena, 'bad track in the result file: %s' % err)
        else:
            seen = evaluate_map(amap, arena, offset=offset, offsets=offs)
            seen.warnings += ['never within %.0f m of the scanning UAV: %s' % (SEEN_RADIUS, u)
                              for u in offs['unseen']]
    return seen, mean, evaluate_map(amap, arena)


def detection_map_stats(path, arena, offset):
    """hypothesis_stats of the run's detection_map.yaml, or None when it is missing or bad."""
    try:
        with open(path) as f:
            rows = yaml.safe_load(f)['hypotheses']
        hyps = [(int(r['type']), r['position'][:2], int(r['corrections'])) for r in rows]
    except (OSError, KeyError, TypeError, ValueError, yaml.YAMLError):
        return None
    return hypothesis_stats(hyps, arena, offset=offset)


def main(argv=None):
    ap = argparse.ArgumentParser(prog='evaluate_mapping', description=__doc__.split('\n')[0])
    src = ap.add_mutually_exclusive_group(required=False)
    src.add_argument('--arena', help='arena YAML file (sim seed: --seed, default 0)')
    ap.add_argument('--seed', type=int, default=None, help='generated arena of this seed (and sim seed)')
    ap.add_argument('--seeds', type=int, default=1, help='number of consecutive seeds from --seed')
    ap.add_argument('--json', action='store_true', help='one JSON object per arena')
    ap.add_argument('--out', default=os.path.join(ROOT, 'build', 'evaluate_mapping'),
                    help='directory for arenas, logs, maps and result files')
    ap.add_argument('--rtf', type=float, default=0.0, help='max real-time factor (0 = as fast as possible)')
    ap.add_argument('--timeout', type=float, default=900.0, help='[s real] per run')
    a = ap.parse_args(argv)
    a.out = os.path.abspath(a.out)      # the launched nodes run in ROS_HOME
    if a.arena is None and a.seed is None:
        ap.error('give --arena FILE or --seed N')
    if a.seeds < 1 or (a.arena and a.seeds != 1):
        ap.error('--seeds N >= 1, and only with generated arenas (--seed)')
    runs = []
    if a.arena:
        try:
            load_arena(a.arena)
        except Exception as e:      # noqa: BLE001 - ArenaError / OSError / YAML: all bad input
            print('evaluate_mapping: %s: %s' % (a.arena, e), file=sys.stderr)
            return 2
        runs.append((os.path.splitext(os.path.basename(a.arena))[0], a.arena, a.seed or 0))
    else:
        for s in range(a.seed, a.seed + a.seeds):
            d = os.path.join(a.out, 'seed_%d' % s)
            os.makedirs(d, exist_ok=True)
            path = os.path.join(d, 'arena.yaml')
            with open(path, 'w') as f:
                f.write(dump_arena_yaml(generate_arena(s), header='generated arena, seed %d' % s))
            runs.append(('seed %d' % s, path, s))
    labels, evals, means = [], [], []
    for label, path, seed in runs:
        print('evaluate_mapping: %s (arena %s, sim seed %d) ...' % (label, path, seed), file=sys.stderr, flush=True)
        arena = load_arena(path)
        run_dir = os.path.join(a.out, label.replace(' ', '_'))
        res = run_once(path, seed, run_dir, a.rtf, a.timeout, a.json)
        ev, mean, raw = evaluate_result(res, arena)
        stats = detection_map_stats(os.path.join(run_dir, 'detection_map.yaml'), arena, res.get('gps_offset'))
        labels.append(label)
        evals.append(ev)
        means.append(mean)
        extra = {'arena': path, 'seed': seed, 'gps_offset_m': res.get('gps_offset'),
                 'hypotheses': res.get('hypotheses'), 'detection_map_truth': stats, 'scan': res.get('scan'),
                 'wall_time_s': round(res['wall_time'], 1)}
        if a.json:
            d = json.loads(ev.to_json(**extra))
            for key, e in (('mean_frame', mean), ('raw', raw)):
                d[key] = {k: v for k, v in e.to_dict().items()
                          if k.endswith('_m') or k.endswith('_rad') or k.endswith('_correct')}
            print(json.dumps(d), flush=True)
        else:
            for line in format_evaluation(ev, '%s, GPS frame in which each object was seen' % label):
                print(line)
            if mean.map_ok:
                print('  in the mean GPS frame of the whole scan (offset %s m): centre error %s m, '
                      'brick line error max %.3f m' % (
                          np.round(res.get('gps_offset', [0, 0]), 3).tolist(),
                          ' '.join('%.3f' % x for x in mean.channel_center_error_m),
                          max(mean.brick_line_error_m.values(), default=float('nan'))))
            if ev.map_ok:
                print('  raw (vs truth, GPS offset %s m not removed): centre error max %.3f m, '
                      'W order %s, stack %s' % (np.round(res.get('gps_offset', [0, 0]), 3).tolist(),
                                                max(raw.channel_center_error_m), raw.w_order_correct,
                                                raw.uav_stack_correct))
            print('  detection map: hypotheses %s; against the truth %s' % (res.get('hypotheses'), stats))
            print('  scan %s' % res.get('scan'), flush=True)
    s = summarize(evals)
    sm = summarize(means)
    if a.json:
        print(json.dumps(jsonable({'summary': True, **s, 'mean_frame': sm}), allow_nan=False))
    elif len(evals) > 1:
        for line in format_table(labels, evals, s):
            print(line)
        print('the same in the mean GPS frame of each scan (not the frame the objects were seen in):')
        for k, v in sm['values'].items():
            print('  %-28s %.3f' % (k, v))
    return 0 if s['maps'] == s['runs'] and s['all_passed'] else 1


if __name__ == '__main__':
    sys.exit(main())
