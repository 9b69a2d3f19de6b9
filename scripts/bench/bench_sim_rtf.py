#!/usr/bin/env python3
"""Real-time factor of the simulator core with three UAVs flying (physics + control + environment,
no ROS I/O): take-off, then waypoints 10 m apart until 120 s of sim time.  Target: >= 20x (issue 2)."""
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from results import record  # noqa: E402

from wall_building.arena import load_arena  # noqa: E402
from wall_building.sim.config import CONFIG_DIR  # noqa: E402
from wall_building.sim.world import World  # noqa: E402

SIM_SECONDS = 120.0


def main():
    arena = load_arena(os.path.join(CONFIG_DIR, 'arenas', 'default.yaml'))
    world = World(arena, ['uav1', 'uav2', 'uav3'], seed=1, dt=0.005)
    for uav in world.uavs.values():
        ok, msg = uav.takeoff()
        assert ok, msg
    t0 = time.perf_counter()
    legs = 0
    while world.t < SIM_SECONDS:
        world.run_until(world.t + 1.0)
        for i, uav in enumerate(world.uavs.values()):
            d = uav.diagnostics()
            if d['state'] == 'FLYING' and not d['has_goal']:
                x, y, h = arena.uav_start[i]
                k = legs % 4
                target = np.array((x + 10.0 * (k in (1, 2)), y + 10.0 * (k >= 2), 3.0 + i))
                ok, msg = uav.goto(target, h)
                legs += ok
    wall = time.perf_counter() - t0
    flying = sum(u.diagnostics()['state'] == 'FLYING' for u in world.uavs.values())
    print(f'{flying}/3 UAVs flying at the end, {legs} waypoint legs flown, {world.t:.0f} s sim in {wall:.1f} s')
    record('sim_rtf_physics', world.t / wall, 'x real time', 'target >= 20x, issue 2; paper: n/a')
    return 0 if flying == 3 else 1


if __name__ == '__main__':
    sys.exit(main())
