"""The Environment as the world uses it: built from the arena model, grasp -> carry -> place,
ray casts, ground-truth bodies, determinism."""
import math
import os

import numpy as np
import pytest
import yaml

from wall_building.arena import load_arena
from wall_building.sim.environment import Environment
from wall_building.sim.types import RigidState

ROOT = os.path.join(os.path.dirname(__file__), '..', '..')
CFG = os.path.join(ROOT, 'config')
with open(os.path.join(CFG, 'environment.yaml')) as f:
    PARAMS = yaml.safe_load(f)
with open(os.path.join(CFG, 'uav_frames.yaml')) as f:
    FRAMES = yaml.safe_load(f)
ARENA = load_arena(os.path.join(CFG, 'arenas', 'default.yaml'))
NAMES = ['uav1', 'uav2', 'uav3']
DT = 0.005
HANG = 0.32 + 0.006 + 0.1          # body origin above a held brick's centre [m]


def make_env(seed=0):
    return Environment.from_arena(ARENA, NAMES, FRAMES, PARAMS, np.random.default_rng(seed))


def rot_z(yaw):
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def state(p, yaw=0.0, v=(0.0, 0.0, 0.0)):
    return RigidState(np.array(p, float), np.array(v, float), rot_z(yaw), np.zeros(3))


class Script:
    """Kinematic driver: teleports uav1 and steps the environment like the world does."""

    def __init__(self, env):
        self.env, self.t, self.events = env, 0.0, []
        self.others = {'uav2': state((2.0, 2.0, 0.42)), 'uav3': state((5.0, 2.0, 0.42))}

    def step(self, st, n=1):
        for _ in range(n):
            states = dict(self.others, uav1=st)
            for name, s in states.items():
                self.env.interact(name, self.t, s, DT)
            self.t += DT
            self.events += self.env.step(self.t, DT, states)

    def grasp(self, brick_id, dx=0.0):
        b = self.env.brick(brick_id)
        self.env.set_magnet('uav1', True)
        c, h = b.box.center, b.box.heading
        p = (c[0] + dx * math.cos(h), c[1] + dx * math.sin(h), c[2] + 0.1 + 0.006 - 0.01 + 0.32)
        self.step(state(p, h))
        assert self.env.gripper_state('uav1').gripping

    def place(self, channel, along, lat=0.0, yaw_err=0.0, height=0.15, v=(0.0, 0.0, 0.0)):
        ch = ARENA.channels[channel]
        xy = ch.start + along * ch.direction + lat * ch.lateral
        st = state((xy[0], xy[1], ch.floor_z + height + HANG), ch.heading + yaw_err, v)
        self.step(st, 5)
        self.env.set_magnet('uav1', False)
        self.step(st, 200)


def test_from_arena_builds_everything():
    env = make_env()
    assert len(env.channels) == 4 and len(env.static) == len(ARENA.static_boxes())
    assert len(env.brick_poses()) == len(ARENA.uav_bricks()) + len(ARENA.ugv_bricks())
    types = {b['type'] for b in env.bodies()}
    assert {'UAV_WALL', 'UAV_WALL_WING', 'UGV_WALL', 'BRICK_RED', 'BRICK_GREEN', 'BRICK_BLUE',
            'BRICK_ORANGE'} <= types
    assert all(s == 'RESTING' for *_, s in env.brick_poses())
    # the UGV stack's pillars know who rests on whom
    ugv = [env.brick(b.id) for b in ARENA.ugv_bricks()]
    assert sum(1 for b in ugv if b.supported_by is not None) == len(ugv) - 8


def test_far_uav_feels_nothing_and_landed_uav_stands():
    env = make_env()
    inter = env.interact('uav1', 0.0, state((20.0, 10.0, 5.0)), DT)
    assert not inter.contact and np.all(inter.force == 0.0) and inter.extra_mass == 0.0
    inter = env.interact('uav2', 0.0, state((20.0, 10.0, 0.42 - 0.003)), DT)
    assert inter.contact and inter.force[2] > 0.0


def test_grasp_carry_and_place_into_channel():
    env = make_env()
    s = Script(env)
    s.grasp('uav_R_00')
    s.place(0, 1.0)
    kinds = [e.kind for e in s.events]
    assert kinds == ['BRICK_ATTACHED', 'BRICK_RELEASED', 'BRICK_ON_WALL'], s.events
    b = env.brick('uav_R_00')
    assert b.state == 'ON_WALL' and b.channel == 0 and b.layer == 1
    assert b.along == pytest.approx(1.0, abs=1e-6)
    assert b.box.cz == pytest.approx(1.8)
    pose = [p for p in env.brick_poses() if p[0] == 'uav_R_00'][0]
    assert pose[4] == 'ON_WALL'
    # a brick on the wall stays there: a UAV landing on it neither moves nor grasps it
    z0 = b.box.center
    env.set_magnet('uav1', True)
    s.step(state((b.box.cx, b.box.cy, 2.0 + 0.006 - 0.02 + 0.32)), 20)
    assert b.state == 'ON_WALL' and b.box.center == z0
    assert not env.gripper_state('uav1').gripping


def test_second_layer_and_a_bounce_in_the_arena():
    env = make_env()
    s = Script(env)
    s.grasp('uav_R_00')
    s.place(1, 0.5)
    s.grasp('uav_R_01')
    s.place(1, 0.5, height=0.3)                           # straight on top of it
    s.grasp('uav_R_02')
    s.place(1, 2.0, lat=0.25)                              # misses the channel
    b0, b1, b2 = (env.brick('uav_R_0%d' % i) for i in range(3))
    assert (b0.layer, b1.layer) == (1, 2) and b1.box.cz == pytest.approx(2.0)
    assert b2.state == 'RESTING' and b2.box.cz == pytest.approx(0.1)
    assert [e.kind for e in s.events][-2:] == ['BRICK_BOUNCED', 'BRICK_LANDED']


def test_raycasts():
    env = make_env()
    inf = math.inf
    assert env.raycast((20.0, 10.0, 5.0), (0.0, 0.0, -1.0), 40.0) == pytest.approx(5.0)
    assert env.raycast((20.0, 10.0, 5.0), (0.0, 0.0, 1.0), 40.0) == inf
    assert env.raycast((20.0, 10.0, 5.0), (0.0, 0.0, -2.0), 3.0) == inf          # out of range
    b = env.brick('uav_R_00')
    assert env.raycast((b.box.cx, b.box.cy, 3.0), (0, 0, -1), 40.0) == pytest.approx(2.8)
    ch = env.channels[0]
    assert env.raycast((ch.cx, ch.cy, 4.0), (0, 0, -1), 40.0) == pytest.approx(4.0 - 1.7)
    # horizontally into the side of wall block 0 (0.15 m from its axis)
    x, y = ch.point(0.0, -3.0)
    d = env.raycast((x, y, 1.0), (-ch.s, ch.c, 0.0), 40.0)
    assert d == pytest.approx(3.0 - 0.15)
    # a carried brick hides the ground under it; another UAV is a sphere
    s = Script(env)
    s.grasp('uav_G_00')
    st = state((20.0, 10.0, 5.0))
    s.step(st)
    # the held GREEN brick (0.6 m along x) seen end-on from 3 m away at its centre height
    assert env.raycast((17.0, 10.0, 5.0 - HANG), (1, 0, 0), 40.0) == pytest.approx(2.7)
    assert env.raycast((17.0, 10.3, 5.0 - HANG), (1, 0, 0), 40.0) == math.inf
    s.others['uav2'] = state((25.0, 10.0, 2.0))
    s.step(st)
    r = PARAMS['raycast']['uav_radius']
    assert env.raycast((25.0, 10.0, 6.0), (0, 0, -1), 40.0) == pytest.approx(4.0 - r)


def test_bodies_are_cached_and_follow_a_carried_brick():
    env = make_env()
    first = {b['name']: b for b in env.bodies()}
    again = {b['name']: b for b in env.bodies()}
    assert all(first[n] is again[n] for n in first)
    s = Script(env)
    v0 = env.version
    s.grasp('uav_B_00')
    st = state((20.0, 10.0, 5.0), yaw=0.7)
    s.step(st)
    assert env.version > v0
    body = {b['name']: b for b in env.bodies()}['uav_B_00']
    assert body['state'] == 'ATTACHED' and body['attached_to'] == 'uav1'
    assert body['center'] == pytest.approx((20.0, 10.0, 5.0 - HANG))
    q = body['rotation']
    assert 2.0 * math.atan2(q[2], q[3]) == pytest.approx(0.7)
    assert body['size'] == (1.2, 0.2, 0.2)


def scripted_trial(seed):
    env = make_env(seed)
    s = Script(env)
    for k, bid in enumerate(['uav_R_0%d' % i for i in range(6)]):
        s.grasp(bid, dx=0.01 * k)
        s.place(k % 3, 0.3 + 0.6 * k, lat=0.07 * (-1) ** k, yaw_err=math.radians(5.0))
    return [(e.kind, e.other, round(e.value, 9)) for e in s.events], env.brick_poses()


def test_same_seed_same_trial_different_seed_different_outcomes():
    ev1, poses1 = scripted_trial(7)
    ev2, poses2 = scripted_trial(7)
    assert ev1 == ev2 and poses1 == poses2
    outcomes = {tuple(k for k, *_ in scripted_trial(seed)[0]) for seed in range(1, 6)}
    assert len(outcomes) > 1
    assert 'BRICK_BOUNCED' in ' '.join(' '.join(o) for o in outcomes)
    assert 'BRICK_ON_WALL' in ' '.join(' '.join(o) for o in outcomes)


def test_a_uav_does_not_see_its_own_sphere():
    env = make_env()
    s = Script(env)
    s.others['uav2'] = state((25.0, 10.0, 3.0))
    s.step(state((30.0, 10.0, 3.0)))
    # RealSense-like mount 0.33 m from uav2's origin, looking at the UAV's centre and beyond
    o = (25.23, 9.77, 2.92)
    d = env.raycast(o, (-0.23, 0.23, -0.3), 40.0)
    assert d == pytest.approx(2.92 / 0.3 * math.sqrt(0.23 ** 2 * 2 + 0.09), rel=1e-6)  # ground
    # the same ray from 3 m away hits uav2's sphere
    assert env.raycast((25.0, 7.0, 3.0), (0.0, 1.0, 0.0), 40.0) == \
        pytest.approx(3.0 - PARAMS['raycast']['uav_radius'])
