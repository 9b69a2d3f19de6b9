#!/usr/bin/env python3
"""Arena generator speed: seconds to generate and validate 1,000 random arenas (target: a few
seconds, so that sweeps over many seeds and the generator's own test stay cheap)."""
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from results import record  # noqa: E402

from wall_building.arena import generate_arena, load_arena  # noqa: E402

N = 1000


def main():
    t0 = time.process_time()
    for seed in range(N):
        load_arena(generate_arena(seed, verify=False))
    cpu = time.process_time() - t0
    print('arena_generate_1000_s: %.2f CPU s for %d generated + validated arenas (target < 30 s)' % (cpu, N))
    record('arena_generate_1000_s', round(cpu, 3))


if __name__ == '__main__':
    main()
