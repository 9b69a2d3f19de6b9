#!/usr/bin/env python3
"""Per-call cost of the simulator's environment half (wall_building.sim.environment).

Usage: /usr/bin/python3 scripts/bench/sim_env_cost.py [--arena config/arenas/default.yaml] [-n N]

Prints microseconds per call of interact() (far / landed / grasping in the stack / carrying a
brick far and into a channel), step() (3 UAVs, all bricks resting; with a falling brick),
raycast() and bodies(), the budgets of issue 'sim performance' next to them, and the share of a
20x-real-time physics step (3 UAVs at 200 Hz -> 250 us per step for everything) they take.
"""
import argparse
import math
import os
import sys
import time

import numpy as np
import yaml

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..'))
sys.path.insert(0, os.path.join(ROOT, 'src'))

from wall_building.arena import load_arena  # noqa: E402
from wall_building.sim.environment import Environment  # noqa: E402
from wall_building.sim.types import RigidState  # noqa: E402

DT = 0.005


def state(p, yaw=0.0, v=(0.0, 0.0, 0.0)):
    c, s = math.cos(yaw), math.sin(yaw)
    return RigidState(np.array(p, float), np.array(v, float),
                      np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]), np.zeros(3))


def per_call(fn, n):
    fn()
    t0 = time.perf_counter()
    for _ in range(n):
        fn()
    return (time.perf_counter() - t0) / n * 1e6


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--arena', default=os.path.join(ROOT, 'config', 'arenas', 'default.yaml'))
    ap.add_argument('-n', type=int, default=20000, help='calls per measurement')
    ap.add_argument('--no-record', dest='record', action='store_false',
                    help='do not store the figures in build/bench/results.json (keys sim_env.*)')
    a = ap.parse_args(argv)
    with open(os.path.join(ROOT, 'config', 'environment.yaml')) as f:
        params = yaml.safe_load(f)
    with open(os.path.join(ROOT, 'config', 'uav_frames.yaml')) as f:
        frames = yaml.safe_load(f)
    arena = load_arena(a.arena)
    names = ['uav1', 'uav2', 'uav3']

    def env_():
        return Environment.from_arena(arena, names, frames, params, np.random.default_rng(0))

    n = a.n
    env = env_()
    far = {k: state((5.0 + 5 * i, 45.0, 6.0)) for i, k in enumerate(names)}
    rows = []
    rows.append(('interact, far from everything', per_call(
        lambda: env.interact('uav1', 0.0, far['uav1'], DT), n), 10.0))
    landed = state((5.0, 45.0, 0.42 - 0.002))
    rows.append(('interact, landed on 4 feet', per_call(
        lambda: env.interact('uav1', 0.0, landed, DT), n), 60.0))
    b = env.brick('uav_R_05')
    touch = state((b.box.cx, b.box.cy, 0.206 - 0.01 + 0.32))
    rows.append(('interact, magnet face on a brick in the stack', per_call(
        lambda: env.interact('uav1', 0.0, touch, DT), n), 60.0))
    rows.append(('step, 3 UAVs far, all bricks resting', per_call(
        lambda: env.step(0.0, DT, far), n), 20.0))
    rows.append(('raycast, straight down', per_call(
        lambda: env.raycast((12.0, 22.0, 5.0), (0.0, 0.0, -1.0), 40.0), n), None))
    rows.append(('raycast, oblique 20 m', per_call(
        lambda: env.raycast((2.0, 2.0, 5.0), (0.7, 0.7, -0.14), 40.0), n), None))
    rows.append(('bodies (%d)' % len(env.bodies()), per_call(env.bodies, n // 10), None))
    env.set_magnet('uav1', True)
    above = state((b.box.cx, b.box.cy, 0.8))
    rows.append(('step, magnet on 0.3 m above the stack', per_call(
        lambda: env.step(0.0, DT, dict(far, uav1=above)), n), None))
    # carrying: grasp a GREEN brick, then hold it far away / inside channel 0
    g = env.brick('uav_G_00')
    st = state((g.box.cx, g.box.cy, 0.206 - 0.01 + 0.32))
    env.interact('uav1', 0.0, st, DT)
    env.step(DT, DT, dict(far, uav1=st))
    assert env.gripper_state('uav1').gripping
    carry = state((20.0, 10.0, 5.0))
    rows.append(('interact, carrying a brick, far', per_call(
        lambda: env.interact('uav1', 0.0, carry, DT), n), 10.0))
    rows.append(('step, 3 UAVs far, one carrying', per_call(
        lambda: env.step(0.0, DT, dict(far, uav1=carry)), n), None))
    ch = arena.channels[0]
    xy = ch.start + 1.0 * ch.direction
    low = state((xy[0], xy[1], 1.7 + 0.005 + 0.426), ch.heading)   # brick touching the floor
    rows.append(('interact, carried brick in a channel', per_call(
        lambda: env.interact('uav1', 0.0, low, DT), n), 60.0))
    env2 = env_()
    fb = env2.brick('uav_R_07')
    env2.field.take(fb, 'uav1')

    def falling_step():
        if fb.state != 'FALLING':
            fb.box.set_pose((5.0, 45.0, 30.0), 0.0)
            env2.field.release(fb, 0.0, 0.0, 0.0)
        env2.step(0.0, DT, far)
    rows.append(('step, 3 UAVs far, one brick falling', per_call(falling_step, n), None))

    print('%-48s %10s %10s' % ('call', 'us/call', 'budget'))
    for name, us, budget in rows:
        print('%-48s %10.2f %10s' % (name, us, '-' if budget is None else '%.0f' % budget))
    d = {r[0]: r[1] for r in rows}
    per_step = 3 * d['interact, far from everything'] + d['step, 3 UAVs far, all bricks resting']
    print('environment per physics step, 3 UAVs far: %.1f us = %.1f %% of the 250 us a 20x real-'
          'time step may take' % (per_step, per_step / 2.5))
    if a.record:
        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
        from results import record
        for name, us, budget in rows:
            key = 'sim_env.' + name.split(' (')[0].replace(', ', '.').replace(' ', '_')
            record(key, us, 'us', '' if budget is None else '<= %.0f us' % budget)
    over = [r for r in rows if r[2] is not None and r[1] > r[2]]
    for name, us, budget in over:
        print('OVER BUDGET: %s %.2f us > %.0f us' % (name, us, budget))
    return 1 if over else 0


if __name__ == '__main__':
    sys.exit(main())
