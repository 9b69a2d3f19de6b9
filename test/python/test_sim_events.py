"""Trial events: proximity, border and crashes, each episode reported once (hysteresis)."""
import math
import os

import numpy as np
import pytest
import yaml

from wall_building.sim.environment import Environment
from wall_building.sim.events import EventMonitor, crash_reason
from wall_building.sim.geometry import Box
from wall_building.sim.types import RigidState

CFG = os.path.join(os.path.dirname(__file__), '..', '..', 'config')
with open(os.path.join(CFG, 'environment.yaml')) as f:
    PARAMS = yaml.safe_load(f)
with open(os.path.join(CFG, 'uav_frames.yaml')) as f:
    FRAMES = yaml.safe_load(f)
EV = PARAMS['events']
DT = 0.005
BORDER = [(0.0, 0.0), (40.0, 0.0), (40.0, 50.0), (0.0, 50.0)]


def state(x, y, z, v=(0.0, 0.0, 0.0), rot=None):
    return RigidState(np.array([x, y, z], float), np.array(v, float),
                      np.eye(3) if rot is None else rot, np.zeros(3))


def make_env(boxes=(), names=('uav1', 'uav2')):
    return Environment(list(boxes), [], [], BORDER, list(names), FRAMES, PARAMS,
                       np.random.default_rng(0))


def kinds(events):
    return [e.kind for e in events]


def test_proximity_once_per_episode_with_hysteresis():
    m = EventMonitor(['uav2', 'uav1'], BORDER, EV)
    seq = [3.0, 1.9, 1.5, 2.2, 1.9, 2.6, 1.8]       # threshold 2.0, re-armed beyond 2.5
    got = []
    for k, d in enumerate(seq):
        ev, coll = m.step(k * DT, {'uav1': (10.0, 10.0, 3.0), 'uav2': (10.0 + d, 10.0, 3.0)}, set())
        got.append(kinds(ev))
        assert coll == []
    assert got == [[], ['UAV_PROXIMITY'], [], [], [], [], ['UAV_PROXIMITY']]
    ev, _ = m.step(0.0, {'uav1': (10.0, 10.0, 3.0), 'uav2': (30.0, 10.0, 3.0)}, set())
    ev, _ = m.step(0.0, {'uav1': (10.0, 10.0, 3.0), 'uav2': (11.5, 10.0, 3.0)}, set())
    e = ev[0]
    assert (e.uav, e.other, e.value) == ('uav1', 'uav2', pytest.approx(1.5))


def test_border_once_per_excursion():
    m = EventMonitor(['uav1'], BORDER, EV)
    xs = [1.0, -0.1, 0.1, -0.2, 0.3, 0.8, -0.05]      # re-armed once 0.5 m back inside
    got = [kinds(m.step(0.0, {'uav1': (x, 20.0, 3.0)}, set())[0]) for x in xs]
    assert got == [[], ['BORDER'], [], [], [], [], ['BORDER']]
    assert m.border_depth(-0.1, 20.0) == pytest.approx(-0.1)


def test_fast_ground_impact_crashes_once_and_stays_crashed():
    env = make_env(names=('uav1',))
    st = state(5.0, 5.0, 0.42 - 0.005, v=(0.0, 0.0, -3.0))
    env.interact('uav1', 0.0, st, DT)
    ev = env.step(DT, DT, {'uav1': st})
    assert kinds(ev) == ['CRASH'] and ev[0].value == pytest.approx(3.0)
    assert env.crashed('uav1')
    for k in range(5):
        env.interact('uav1', (k + 1) * DT, st, DT)
        assert kinds(env.step((k + 2) * DT, DT, {'uav1': st})) == []
    assert env.crashed('uav1')
    assert env.set_magnet('uav1', True)[0] is False


def test_gentle_landing_is_not_a_crash():
    env = make_env(names=('uav1',))
    st = state(5.0, 5.0, 0.42 - 0.005, v=(0.3, 0.0, -1.0))
    env.interact('uav1', 0.0, st, DT)
    assert kinds(env.step(DT, DT, {'uav1': st})) == []
    assert not env.crashed('uav1')


def test_wall_impact_and_prop_strike_crash():
    wall = Box('w', 'uav_wall_block', (10.0, 10.0, 0.85), 0.0, (4.0, 0.3, 1.7))
    env = make_env([wall], names=('uav1',))
    # moving sideways into the wall's side at 2.5 m/s with the feet first
    st = state(10.0, 10.0 - 0.15 - 0.25 + 0.005, 1.0, v=(0.0, 2.5, 0.0))
    env.interact('uav1', 0.0, st, DT)
    ev = env.step(DT, DT, {'uav1': st})
    assert kinds(ev) == ['CRASH'] and 'uav_wall_block' in ev[0].text
    # tipped over on the ground: a motor touches, whatever the speed
    env = make_env(names=('uav1',))
    a = math.radians(70.0)
    rot = np.array([[math.cos(a), 0.0, math.sin(a)], [0.0, 1.0, 0.0],
                    [-math.sin(a), 0.0, math.cos(a)]])
    st = state(5.0, 5.0, 0.2, rot=rot)
    env.interact('uav1', 0.0, st, DT)
    ev = env.step(DT, DT, {'uav1': st})
    assert kinds(ev) == ['CRASH'] and 'prop strike' in ev[0].text


def test_uav_collision_crashes_both_and_proximity_is_reported():
    env = make_env()
    a, b = state(10.0, 10.0, 3.0), state(10.8, 10.0, 3.1)
    ev = env.step(DT, DT, {'uav1': a, 'uav2': b})
    assert sorted(kinds(ev)) == ['CRASH', 'CRASH', 'UAV_PROXIMITY']
    assert env.crashed('uav1') and env.crashed('uav2')
    assert kinds(env.step(2 * DT, DT, {'uav1': a, 'uav2': b})) == []
    # one above the other by more than the collision height: near, not colliding
    env = make_env()
    ev = env.step(DT, DT, {'uav1': a, 'uav2': state(10.0, 10.0, 4.0)})
    assert kinds(ev) == ['UAV_PROXIMITY'] and not env.crashed('uav1')


def test_crash_reason_thresholds():
    lim = EV['crash_impact_speed']
    assert crash_reason([(lim - 0.1, 'foot', 'ground', 'ground')], lim, 0.0) is None
    assert crash_reason([(lim + 0.1, 'brick', 'w', 'uav_wall_block')], lim, 0.0) is not None
    assert crash_reason([(0.01, 'prop', 'ground', 'ground')], lim, 0.0) is not None
