"""The magnet gripper: attach rule, Hall sensors, hanging offset, payload wrench, release, drops."""
import math
import os

import numpy as np
import pytest
import yaml

from wall_building.sim.bricks import BrickInit
from wall_building.sim.environment import Environment
from wall_building.sim.types import RigidState

CFG = os.path.join(os.path.dirname(__file__), '..', '..', 'config')
with open(os.path.join(CFG, 'environment.yaml')) as f:
    PARAMS = yaml.safe_load(f)
with open(os.path.join(CFG, 'uav_frames.yaml')) as f:
    FRAMES = yaml.safe_load(f)
DT = 0.005
PLATE_TOP = 0.2 + 0.006
FACE = -0.32
G = 9.81


def make_env(bricks, seed=0):
    border = [(-50, -50), (50, -50), (50, 50), (-50, 50)]
    return Environment([], bricks, [], border, ['uav1'], FRAMES, PARAMS,
                       np.random.default_rng(seed))


def rot_z(yaw):
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def state(x, y, z, yaw=0.0, v=(0.0, 0.0, 0.0)):
    return RigidState(np.array([x, y, z], float), np.array(v, float), rot_z(yaw), np.zeros(3))


def touching(x, y, yaw=0.0, squeeze=0.01):
    """UAV state whose magnet face is ``squeeze`` [m] into the plate top at (x, y)."""
    return state(x, y, PLATE_TOP - squeeze - FACE, yaw)


def settle(env, st, steps=1):
    ev = []
    for k in range(steps):
        env.interact('uav1', k * DT, st, DT)
        ev += env.step((k + 1) * DT, DT, {'uav1': st})
    return ev


def test_magnet_off_never_attaches():
    env = make_env([BrickInit('r', 'RED', (0.0, 0.0, 0.1), 0.0)])
    ev = settle(env, touching(0.0, 0.0), 5)
    gs = env.gripper_state('uav1')
    assert not gs.gripping and gs.hall == (False, False) and not gs.magnet_on
    assert ev == [] and env.brick('r').state == 'RESTING'


def test_touching_plate_with_magnet_on_attaches_and_sets_hall_sensors():
    env = make_env([BrickInit('r', 'RED', (1.0, 2.0, 0.1), 0.4)])
    assert env.set_magnet('uav1', True) == (True, 'magnet on')
    ev = settle(env, touching(1.0, 2.0, 0.4))
    gs = env.gripper_state('uav1')
    assert gs.gripping and gs.hall == (True, True) and gs.brick_id == 'r'
    assert [e.kind for e in ev] == ['BRICK_ATTACHED'] and ev[0].other == 'r'
    assert ev[0].value == pytest.approx(0.0, abs=1e-9)
    assert env.brick('r').state == 'ATTACHED'
    body = [b for b in env.bodies() if b['name'] == 'r'][0]
    assert body['state'] == 'ATTACHED' and body['attached_to'] == 'uav1'


@pytest.mark.parametrize('dx, dy', [(0.3, 0.0), (0.0, 0.2), (0.2 + 0.1, 0.05)])
def test_off_the_plate_does_not_attach(dx, dy):
    # the RED plate is 0.20 x 0.15 m: 0.2 m beyond its edge (or 0.2 m across) is off it
    env = make_env([BrickInit('r', 'RED', (0.0, 0.0, 0.1), 0.0)])
    env.set_magnet('uav1', True)
    settle(env, touching(dx, dy), 3)
    assert not env.gripper_state('uav1').gripping


def test_hovering_above_the_plate_does_not_attach():
    env = make_env([BrickInit('r', 'RED', (0.0, 0.0, 0.1), 0.0)])
    env.set_magnet('uav1', True)
    settle(env, touching(0.0, 0.0, squeeze=-0.03), 3)          # 3 cm above the plate
    assert not env.gripper_state('uav1').gripping
    settle(env, touching(0.0, 0.0, squeeze=0.04), 1)           # spring compressed 4 cm
    assert env.gripper_state('uav1').gripping


def test_one_magnet_on_the_plate_edge():
    env = make_env([BrickInit('r', 'RED', (0.0, 0.0, 0.1), 0.0)])
    env.set_magnet('uav1', True)
    # magnets at body x = +-0.03; face at 0.115: magnet 1 at 0.145 (off), magnet 2 at 0.085 (on)
    settle(env, touching(0.115, 0.0))
    gs = env.gripper_state('uav1')
    assert gs.gripping and gs.hall == (False, True)


def test_orange_side_plates_at_0p805():
    for x, ok in ((0.805, True), (-0.805, True), (0.0, True), (0.4, False)):
        env = make_env([BrickInit('o', 'ORANGE', (0.0, 0.0, 0.1), 0.0)])
        env.set_magnet('uav1', True)
        settle(env, touching(x, 0.0))
        assert env.gripper_state('uav1').gripping == ok, x


def test_held_brick_hangs_at_its_grasp_offset_and_weighs():
    env = make_env([BrickInit('g', 'GREEN', (0.0, 0.0, 0.1), 0.0)])
    env.set_magnet('uav1', True)
    settle(env, touching(0.1, 0.0))            # grasped 0.1 m ahead of the brick's centre
    assert env.gripper_state('uav1').gripping
    up = state(3.0, 1.0, 4.0, yaw=0.5)
    inter = env.interact('uav1', 0.0, up, DT)
    env.step(DT, DT, {'uav1': up})
    b = env.brick('g')
    # the brick's centre is 0.1 m behind the face along body x, flush below the face
    c = np.array(b.box.center)
    expect = up.position + up.rotation @ np.array([-0.1, 0.0, FACE - 0.006 - 0.1])
    assert c == pytest.approx(expect, abs=1e-9)
    assert b.box.heading == pytest.approx(0.5)
    assert inter.extra_mass == pytest.approx(1.0)
    assert inter.force == pytest.approx([0.0, 0.0, -1.0 * G])
    # weight at body x = -0.1: torque_y = x F_z... r x F with r = (-0.1, 0, -0.426), F = -m g z
    assert inter.torque[1] == pytest.approx(-0.1 * 1.0 * G)
    assert inter.torque[0] == pytest.approx(0.0, abs=1e-9)
    assert not inter.contact


def test_magnet_off_releases_with_the_gripper_velocity():
    env = make_env([BrickInit('r', 'RED', (0.0, 0.0, 0.1), 0.0)])
    env.set_magnet('uav1', True)
    settle(env, touching(0.0, 0.0))
    fly = state(0.0, 0.0, 3.0, v=(1.5, -0.5, 0.2))
    settle(env, fly)
    ok, msg = env.set_magnet('uav1', False)
    assert ok and 'releasing r' in msg
    ev = env.step(2 * DT, DT, {'uav1': fly})
    assert [e.kind for e in ev] == ['BRICK_RELEASED']
    b = env.brick('r')
    assert b.state == 'FALLING'
    # released with the gripper's velocity, then already one step of free fall
    assert (b.vx, b.vy, b.vz) == pytest.approx((1.5, -0.5, 0.2 - G * DT))
    gs = env.gripper_state('uav1')
    assert not gs.gripping and gs.hall == (False, False)
    t, kinds = 2 * DT, []
    while b.state == 'FALLING' and t < 3.0:
        t += DT
        kinds += [e.kind for e in env.step(t, DT, {'uav1': fly})]
    assert kinds == ['BRICK_LANDED'] and b.box.cz == pytest.approx(0.1)


def hover_drops(colour, grasp_x, seeds, seconds):
    """How many of the seeds drop a brick grasped grasp_x [m] from its centre while hovering."""
    n = 0
    for seed in seeds:
        env = make_env([BrickInit('b', colour, (0.0, 0.0, 0.1), 0.0)], seed=seed)
        env.set_magnet('uav1', True)
        settle(env, touching(grasp_x, 0.0))
        assert env.gripper_state('uav1').gripping
        hover = state(grasp_x, 0.0, 5.0)
        t = 0.0
        for _ in range(int(seconds / DT)):
            t += DT
            if any(e.kind == 'BRICK_DROPPED' for e in env.step(t, DT, {'uav1': hover})):
                n += 1
                break
    return n


def test_in_flight_drops_are_likelier_for_long_bricks_grasped_off_centre():
    seeds = range(10)
    assert hover_drops('RED', 0.02, seeds, 20.0) == 0
    assert hover_drops('GREEN', 0.02, seeds, 20.0) == 0
    assert hover_drops('BLUE', 0.02, seeds, 20.0) == 0
    assert hover_drops('BLUE', 0.15, seeds, 20.0) >= 5        # model: 85 % within 20 s
    assert hover_drops('ORANGE', 0.805, seeds, 0.5) == 10     # held by a side plate


def test_drop_hazard_grows_with_offset_and_length():
    def util(colour, x):
        env = make_env([BrickInit('b', colour, (0.0, 0.0, 0.1), 0.0)])
        env.set_magnet('uav1', True)
        settle(env, touching(x, 0.0))
        g = env.uavs['uav1'].gripper
        hover = state(x, 0.0, 5.0)
        env.step(DT, DT, {'uav1': hover})
        return g.last_utilisation
    assert util('RED', 0.0) < util('RED', 0.08) < util('GREEN', 0.14) < util('BLUE', 0.14)
    # a centred grasp only pulls: u = m g / (2 magnets x 245 N x efficiency)
    assert util('RED', 0.0) == pytest.approx(1.0 * G / (2 * 245.0 * 0.35), rel=1e-6)


def rot_y(pitch):
    c, s = math.cos(pitch), math.sin(pitch)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


@pytest.mark.parametrize('colour, pitch', [('GREEN', 0.03), ('GREEN', 0.04), ('BLUE', 0.02),
                                           ('BLUE', 0.04)])
def test_a_brick_still_resting_on_the_ground_is_never_dropped(colour, pitch):
    """The magnet descent presses the brick onto the ground while the Hall sensors confirm the
    grasp (~0.3 s).  With the UAV pitched by 0.02-0.04 rad (the tilt at the attach measured in the
    ROS trial seed 31) the rigid hold presses one end of the brick into the ground and the
    ground's reaction reads as a peeling moment (u > 0.7); the old hazard 'dropped' the brick
    there (GREEN 0.04 rad: 5 of 5 seeds) and the attach rule grasped it again a few ms later.  A
    supported brick cannot fall: no drop, the brick stays held."""
    worst = 0.0
    for seed in range(5):
        env = make_env([BrickInit('b', colour, (0.0, 0.0, 0.1), 0.0)], seed=seed)
        env.set_magnet('uav1', True)
        pressed = RigidState(np.array([0.0, 0.0, PLATE_TOP + 0.004 - FACE]), np.zeros(3),
                             rot_y(pitch), np.zeros(3))
        g = env.uavs['uav1'].gripper
        events, t = [], 0.0
        for _ in range(60):                         # 0.3 s pressed (hall_confirm_time)
            env.interact('uav1', t, pressed, DT)
            t += DT
            events += env.step(t, DT, {'uav1': pressed})
            if g.brick is not None:
                worst = max(worst, g.last_utilisation)
        assert [e.kind for e in events] == ['BRICK_ATTACHED'], (seed, events)
        assert env.gripper_state('uav1').gripping and g.supported()
        # lifted off: no surface under it any more, the in-flight hazard applies again
        env.interact('uav1', t, state(0.0, 0.0, 3.0), DT)
        assert not g.supported() and g.drop_hazard(1.0) == pytest.approx(PARAMS['gripper'][
            'drop_rate_at_capacity'])
    assert worst > 0.7           # the load the rigid hold computes there: a drop before the rule
