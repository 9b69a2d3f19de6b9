#!/usr/bin/env python3
"""Real-time factor of three UavSim stepping at the physics rate in free flight with a zero
Interaction (physics + estimators + tracker + controller only, no environment, no ROS).

The UAVs take off (standalone ground for the take-off only), then fly 10 m legs; only the flying
part is timed.  Prints our figure next to the target "target >= 20x (issue 2)" and the cost of one
UavSim.step (the UAV budget is ~55 us per step so that 3 UAVs + environment reach >= 20x).
Usage: /usr/bin/python3 scripts/bench/sim_uav_rtf.py [sim_seconds]
"""
import os
import sys
import time

import numpy as np
import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, '..', '..'))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(ROOT, 'src'))
from results import record  # noqa: E402

from wall_building.sim.types import Interaction  # noqa: E402
from wall_building.sim.uav import UavSim, load_uav_params  # noqa: E402

DT = 0.005


def main():
    sim_seconds = float(sys.argv[1]) if len(sys.argv) > 1 else 60.0
    cfg = os.path.join(ROOT, 'config')
    params = load_uav_params(cfg)
    with open(os.path.join(cfg, 'uav_frames.yaml')) as f:
        frames = yaml.safe_load(f)
    seeds = np.random.SeedSequence(1).spawn(3)
    uavs = [UavSim(f'uav{i + 1}', params, frames, start=(5.0 * i, 0.0, 0.0),
                   rng=np.random.default_rng(seeds[i]), standalone_ground=True) for i in range(3)]
    zero = Interaction()
    t = 0.0
    for u in uavs:
        ok, msg = u.takeoff()
        assert ok, msg
    while t < 12.0:                       # take-off (untimed)
        for u in uavs:
            u.step(t, DT, zero)
        t += DT
    assert all(u.diagnostics()['state'] == 'FLYING' for u in uavs)
    legs = 0
    steps = 0
    t_end = t + sim_seconds
    wall0 = time.perf_counter()
    while t < t_end:
        if steps % 200 == 0:
            for i, u in enumerate(uavs):
                if not u.diagnostics()['has_goal']:
                    k = legs % 4
                    u.goto((5.0 * i + 10.0 * (k in (1, 2)), 10.0 * (k >= 2), 3.0 + i), 0.5 * k)
                    legs += 1
        for u in uavs:
            u.step(t, DT, zero)
        t += DT
        steps += 1
    wall = time.perf_counter() - wall0
    flying = sum(u.diagnostics()['state'] == 'FLYING' for u in uavs)
    per_step = wall / (3 * steps) * 1e6
    print(f'{flying}/3 UAVs flying, {legs} legs, {sim_seconds:.0f} s sim in {wall:.2f} s wall, '
          f'{per_step:.1f} us per UavSim.step')
    record('sim_uav_rtf', sim_seconds / wall, 'x real time (3 UAVs, physics + control only)',
           'target >= 20x (issue 2)')
    return 0 if flying == 3 else 1


if __name__ == '__main__':
    sys.exit(main())
