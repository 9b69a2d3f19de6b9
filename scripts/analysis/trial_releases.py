#!/usr/bin/env python3
"""Every brick a UAV let go in a trial: when, which, its centre in the body frame at the magnet-off,
where along the channel it was let go and where it came to rest (channel, along, lateral, wall or
ground), and the simulator's stay-or-bounce verdict at the channel's mouth (lateral at entry,
p_bounce, reason).  Reads REPORT_DIR/trial.bag and REPORT_DIR/arena.yaml of run_trial.

    scripts/ros_env.sh python3 scripts/analysis/trial_releases.py REPORT_DIR
"""
import argparse
import os
import sys

import rosbag

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bag_util import body_frame, channel_coords, yaw  # noqa: E402
from wall_building.arena import load_arena  # noqa: E402

ATTACHED = 3            # Body.STATE_ATTACHED
REST_AFTER = 8          # world-state frames (2 Hz in the trial bag) after the release: where it rests


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('report_dir')
    a = ap.parse_args()
    arena = load_arena(os.path.join(a.report_dir, 'arena.yaml'))
    frames, events = [], []
    with rosbag.Bag(os.path.join(a.report_dir, 'trial.bag')) as b:
        for top, m, _ in b.read_messages(topics=['/trial/world_state', '/sim/events']):
            if top == '/trial/world_state':
                frames.append((m.header.stamp.to_sec(), {x.name: x for x in m.bodies}))
            elif m.kind in ('BRICK_ON_WALL', 'BRICK_BOUNCED'):
                events.append((m.header.stamp.to_sec(), m.kind, m.text))
    if not frames:
        print('no /trial/world_state in the bag', file=sys.stderr)
        return 1
    held = {}
    for i, (t, bodies) in enumerate(frames):
        now = {n: x.attached_to for n, x in bodies.items() if x.state == ATTACHED}
        for name, uav in list(held.items()):
            if name in now:
                continue
            t_rel, before = frames[i - 1]
            u, br = before[uav].pose, before[name].pose
            off = body_frame(yaw(u.orientation), br.position.x - u.position.x, br.position.y - u.position.y)
            c, a_rel, _ = channel_coords(arena, br.position.x, br.position.y)
            rest = frames[min(i + REST_AFTER, len(frames) - 1)][1][name].pose.position
            rc, ra, rl = channel_coords(arena, rest.x, rest.y)
            ev = [e for e in events if t_rel - 0.5 <= e[0] <= t_rel + 3.0]
            print('%7.1f %s %-9s held at body (%+.3f, %+.3f)  let go ch %d along %5.2f  rests ch %d along '
                  '%5.2f lat %+.3f %s%s' % (t_rel, uav, name, off[0], off[1], c.index, a_rel, rc.index, ra, rl,
                                            'WALL' if rest.z > 1.5 else 'ground',
                                            '  | %s %s' % (ev[0][1], ev[0][2]) if ev else ''))
            del held[name]
        held.update(now)
    return 0


if __name__ == '__main__':
    sys.exit(main())
