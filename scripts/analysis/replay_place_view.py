#!/usr/bin/env python3
"""Render one UAV's depth view at a moment of a trial and run the place detection on it.

The trial's bag holds the ground truth of every body (/trial/world_state) but no camera images
(run_trial records them only on request): this rebuilds the scene at time T from the bag (walls,
bricks where they lay, the UAVs, a carried brick), renders the UAV's D435 view with its true pose
(level), and runs the detector pipeline of the nodelet in PLACE mode (vision_bench), printing each
frame's result in the channel's frame of the trial's arena (along from the channel's start, across
it, left +).  The automatic mask is built from the first frames of the replay (not from the carry
before T), the estimator's error is left out except its altitude (``--z-error``).

    scripts/ros_env.sh python3 scripts/analysis/replay_place_view.py TRIAL_DIR UAV T
        --channel I [--layer 1] [--carried RED] [--frames 12] [--z-error M] [--dump DIR]
        [--heading-error RAD] [--at ALONG ACROSS HEIGHT]   (the UAV moved there: channel frame, height above its floor,
                                      facing along the channel)
"""
import argparse
import math
import os
import subprocess
import sys
import tempfile

import rosbag

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, '..', 'bench'))
from bench_render import static_lines  # noqa: E402
from bench_detect import EXE, parse  # noqa: E402

from wall_building.arena import load_arena  # noqa: E402

TYPE = {'RED': 1, 'GREEN': 2, 'BLUE': 3, 'ORANGE': 4}


def channel_coords(ch, xy):
    """(along from the channel's start, across it, left +) [m] of xy."""
    vx, vy = xy[0] - ch.start[0], xy[1] - ch.start[1]
    return vx * ch.direction[0] + vy * ch.direction[1], -vx * ch.direction[1] + vy * ch.direction[0]


def world_at(bag_path, t):
    """The /trial/world_state message nearest to sim time t [s]."""
    best = None
    with rosbag.Bag(bag_path) as b:
        for _, m, st in b.read_messages(topics=['/trial/world_state']):
            s = m.header.stamp.to_sec()
            if best is None or abs(s - t) < abs(best.header.stamp.to_sec() - t):
                best = m
            if s > t + 1.0:
                break
    return best


def body_lines(ws):
    out = []
    for b in ws.bodies:
        p, q, s = b.pose.position, b.pose.orientation, b.size
        out.append('body %d %s %.6f %.6f %.6f %.9f %.9f %.9f %.9f %.6f %.6f %.6f' % (
            b.type, b.name, p.x, p.y, p.z, q.x, q.y, q.z, q.w, s.x, s.y, s.z))
    return out


def move_uav(ws, name, ch, along, across, height):
    """Put UAV ``name`` of world state ``ws`` (and the brick attached to it) at (along, across)
    of channel ``ch``, ``height`` above its floor, level, facing along the channel."""
    x = ch.start[0] + along * ch.direction[0] - across * ch.direction[1]
    y = ch.start[1] + along * ch.direction[1] + across * ch.direction[0]
    uav = [b for b in ws.bodies if b.name == name][0]
    p0 = uav.pose.position
    d = (x - p0.x, y - p0.y, ch.floor_z + height - p0.z)
    for b in ws.bodies:
        if b is uav or b.attached_to == name:
            b.pose.position.x += d[0]
            b.pose.position.y += d[1]
            b.pose.position.z += d[2]
    q = uav.pose.orientation
    q.x, q.y, q.z, q.w = 0.0, 0.0, math.sin(0.5 * ch.heading), math.cos(0.5 * ch.heading)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('trial_dir')
    ap.add_argument('uav')
    ap.add_argument('t', type=float, help='sim time [s]')
    ap.add_argument('--channel', type=int, required=True)
    ap.add_argument('--layer', type=int, default=1)
    ap.add_argument('--carried', default='RED', choices=sorted(TYPE))
    ap.add_argument('--frames', type=int, default=12)
    ap.add_argument('--z-error', type=float, default=0.0, help='[m] the altitude estimate minus the truth')
    ap.add_argument('--heading-error', type=float, default=0.0,
                    help='[rad] the mapped channel heading sent with the request minus the truth')
    ap.add_argument('--dump', help='directory for the rendered depth images (vision_bench VB_DUMP)')
    ap.add_argument('--at', type=float, nargs=3, metavar=('ALONG', 'ACROSS', 'HEIGHT'),
                    help='[m] put the UAV (and what it carries) there, facing along the channel')
    args = ap.parse_args()
    if not os.path.exists(EXE):
        print('vision_bench not built: run make build', file=sys.stderr)
        return 1
    arena = load_arena(os.path.join(args.trial_dir, 'arena.yaml'))
    ws = world_at(os.path.join(args.trial_dir, 'trial.bag'), args.t)
    if ws is None:
        print('no /trial/world_state in the bag', file=sys.stderr)
        return 1
    uav = [b for b in ws.bodies if b.name == args.uav]
    if not uav:
        print('%s not in the world state' % args.uav, file=sys.stderr)
        return 1
    ch = arena.channels[args.channel]
    if args.at:
        move_uav(ws, args.uav, ch, *args.at)
    lines = [ln for ln in static_lines(arena) if not ln.startswith('body ')] + body_lines(ws)
    lines.append('view replay %s place 0 %d %d %d %r' % (args.uav, args.layer, TYPE[args.carried], args.frames,
                                                         ch.heading + args.heading_error))
    env = dict(os.environ)
    if args.z_error:
        env['VB_Z_ERROR'] = repr(args.z_error)
    if args.dump:
        os.makedirs(args.dump, exist_ok=True)
        env['VB_DUMP'] = os.path.join(args.dump, '')
    with tempfile.NamedTemporaryFile('w', suffix='.scene', delete=False) as f:
        f.write('\n'.join(lines) + '\n')
        path = f.name
    res = subprocess.run([EXE, path], capture_output=True, text=True, env=env)
    os.unlink(path)
    if os.environ.get('BENCH_STDERR'):   # the detectors' own diagnosis output
        sys.stderr.write(res.stderr)
    if res.returncode != 0:
        print(res.stdout[-2000:] + res.stderr, file=sys.stderr)
        return 1
    _, _, _, places = parse(res.stdout)
    p = uav[0].pose.position
    a, lat = channel_coords(ch, (p.x, p.y))
    print('%s at t %.1f s: (%.2f, %.2f, %.2f), channel %d: %.2f m along, %+.2f m across, %.2f m above its floor' % (
        args.uav, ws.header.stamp.to_sec(), p.x, p.y, p.z, args.channel, a, lat, p.z - ch.floor_z))
    for (label, rep), v in sorted(places.items(), key=lambda kv: kv[0][1]):
        wall, spot, left_vis, x, y, z, lx, ly, heading, complete = v[:10]
        sa, sl = channel_coords(ch, (x, y))
        la, ll = channel_coords(ch, (lx, ly))
        print('  frame %2d: wall %d spot %d complete %d left_end_visible %d | spot %.3f along %+.3f across z %.2f'
              ' | left end %.3f along %+.3f | heading %+.3f' % (rep, wall, spot, complete, left_vis, sa, sl, z,
                                                               la, ll, heading))
    return 0


if __name__ == '__main__':
    sys.exit(main())
