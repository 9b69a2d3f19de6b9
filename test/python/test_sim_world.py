"""sim.world.World: the whole simulator core, stepped without ROS."""
import os

import numpy as np
import pytest

from wall_building.arena import load_arena
from wall_building.sim.world import World

ARENA = os.path.join(os.path.dirname(__file__), '..', '..', 'config', 'arenas', 'default.yaml')
NAMES = ['uav1', 'uav2', 'uav3']


@pytest.fixture(scope='module')
def arena():
    return load_arena(ARENA)


def until_flying(w, limit=30.0):
    while not all(u.diagnostics()['state'] == 'FLYING' for u in w.uavs.values()):
        assert w.t < limit, {n: u.diagnostics()['state'] for n, u in w.uavs.items()}
        w.run_until(w.t + 0.1)


def fly(arena, seed, seconds=20.0):
    w = World(arena, NAMES, seed=seed)
    for u in w.uavs.values():
        assert u.takeoff()[0]
    until_flying(w)
    for i, u in enumerate(w.uavs.values()):
        x, y, h = arena.uav_start[i]
        ok, msg = u.goto(np.array((x + 3.0, y + 2.0, 3.0 + i)), h)
        assert ok, msg
    w.run_until(seconds)
    return w


def test_same_seed_same_run_bit_for_bit(arena):
    a, b = fly(arena, 11), fly(arena, 11)
    for name in NAMES:
        assert np.array_equal(a.uavs[name].truth.position, b.uavs[name].truth.position)
        assert np.array_equal(a.uavs[name].estimate()['position'], b.uavs[name].estimate()['position'])
    assert a.t == b.t == pytest.approx(20.0)


def test_other_seed_other_noise(arena):
    a, b = fly(arena, 11), fly(arena, 12)
    assert not np.array_equal(a.uavs['uav1'].estimate()['position'], b.uavs['uav1'].estimate()['position'])


def test_sim_clock_is_an_exact_step_count(arena):
    w = World(arena, ['uav1'], seed=0, dt=0.005)
    w.run_until(3.0)
    assert w.steps == 600 and w.t == 600 * 0.005


def test_landed_uavs_stay_on_the_ground(arena):
    w = World(arena, NAMES, seed=2)
    start = {n: u.truth.position.copy() for n, u in w.uavs.items()}
    w.run_until(5.0)
    for n, u in w.uavs.items():
        assert np.linalg.norm(u.truth.position - start[n]) < 0.01, n
        assert u.diagnostics()['state'] == 'LANDED'


def test_flying_into_the_wall_is_a_crash_and_the_uav_stops(arena):
    w = World(arena, ['uav1'], seed=4)
    u = w.uavs['uav1']
    assert u.takeoff()[0]
    until_flying(w)
    ch = arena.channels[1]
    # fly low, fast, through the middle of a wall block (1.7 m high)
    assert u.set_constraints('fast')[0]
    ok, msg = u.goto(np.array((ch.center[0], ch.center[1], 1.0)), 0.0)
    assert ok, msg
    events = w.run_until(60.0)
    kinds = [e.kind for e in events]
    assert 'CRASH' in kinds, kinds
    assert u.diagnostics()['state'] == 'CRASHED'
    assert not u.takeoff()[0]


def test_more_uavs_than_start_positions_refused(arena):
    with pytest.raises(ValueError, match='uav_start'):
        World(arena, ['a', 'b', 'c', 'd'], seed=0)
