"""Contact wrench on a UAV: resting on the feet, weight transfer, torques, friction, the sprung
magnet face, a held brick against the wall."""
import math
import os

import numpy as np
import pytest
import yaml

from wall_building.sim.bricks import BrickInit
from wall_building.sim.environment import Environment
from wall_building.sim.geometry import Box
from wall_building.sim.types import RigidState

CFG = os.path.join(os.path.dirname(__file__), '..', '..', 'config')
with open(os.path.join(CFG, 'environment.yaml')) as f:
    PARAMS = yaml.safe_load(f)
with open(os.path.join(CFG, 'uav_frames.yaml')) as f:
    FRAMES = yaml.safe_load(f)
with open(os.path.join(CFG, 'uav_dynamics.yaml')) as f:
    DYN = yaml.safe_load(f)['dynamics']
DT, G = 0.005, 9.81
FEET_Z = -0.42


def make_env(boxes=(), bricks=()):
    border = [(-50, -50), (50, -50), (50, 50), (-50, 50)]
    return Environment(list(boxes), list(bricks), [], border, ['uav1'], FRAMES, PARAMS,
                       np.random.default_rng(0))


def state(x, y, z, v=(0.0, 0.0, 0.0), rot=None, w=(0.0, 0.0, 0.0)):
    return RigidState(np.array([x, y, z], float), np.array(v, float),
                      np.eye(3) if rot is None else rot, np.array(w, float))


class Body:
    """Semi-implicit Euler rigid body like sim/uav/dynamics.py: the wrench is held over the step."""

    def __init__(self, st, mass=DYN['mass'], inertia=DYN['inertia']):
        self.s, self.m, self.J = st, float(mass), np.array(inertia, float)

    def step(self, inter):
        s = self.s
        a = inter.force / self.m + np.array([0.0, 0.0, -G])
        s.velocity = s.velocity + a * DT
        s.position = s.position + s.velocity * DT
        w = s.omega
        s.omega = w + (inter.torque - np.cross(w, self.J * w)) / self.J * DT
        th = np.linalg.norm(s.omega) * DT
        if th > 0:
            k = s.omega / np.linalg.norm(s.omega)
            K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
            s.rotation = s.rotation @ (np.eye(3) + math.sin(th) * K + (1 - math.cos(th)) * K @ K)


def simulate(env, body, seconds, side_force=(0.0, 0.0, 0.0)):
    hist = []
    for k in range(int(round(seconds / DT))):
        inter = env.interact('uav1', k * DT, body.s, DT)
        inter.force = inter.force + np.array(side_force)
        body.step(inter)
        hist.append((body.s.position.copy(), inter.force.copy()))
    return hist


def test_uav_dropped_from_5cm_settles_on_its_feet_without_jitter_or_creep():
    env = make_env()
    body = Body(state(0.0, 0.0, -FEET_Z + 0.05))
    simulate(env, body, 1.0)
    assert np.linalg.norm(body.s.velocity) < 1e-3
    hist = simulate(env, body, 2.0, side_force=(2.0, 0.0, 0.0))    # a small sideways push too
    pos = np.array([h[0] for h in hist])
    fz = np.array([h[1][2] for h in hist])
    assert fz[-1] == pytest.approx(DYN['mass'] * G, rel=1e-3)      # support force = weight
    assert np.ptp(pos[-200:, 2]) < 1e-5                             # no jitter
    assert abs(pos[-1, 0] - pos[0, 0]) < 3e-3                       # stick, no creep
    assert 0.0 < -FEET_Z - pos[-1, 2] < 0.01                        # a few mm of sag
    assert not env.crashed('uav1')
    assert body.s.rotation[2, 2] == pytest.approx(1.0, abs=1e-6)


def test_tilted_sliding_touchdown_still_settles():
    env = make_env()
    c, s = math.cos(0.2), math.sin(0.2)
    rot = np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])
    body = Body(state(0.0, 0.0, 0.47, v=(0.5, 0.0, -0.5), rot=rot, w=(0.5, 1.0, 0.0)))
    simulate(env, body, 3.0)
    assert np.linalg.norm(body.s.velocity) < 5e-3 and np.linalg.norm(body.s.omega) < 0.05
    assert body.s.rotation[2, 2] == pytest.approx(1.0, abs=1e-3)


def test_feet_on_ground_support_and_off_centre_torque_sign():
    env = make_env([Box('step', 'ugv_wall', (0.25, 0.25, 0.1), 0.0, (0.2, 0.2, 0.2))])
    # only the front-left foot (+x, +y) is on the 0.2 m step, 1 cm deep
    inter = env.interact('uav1', 0.0, state(0.0, 0.0, 0.2 - FEET_Z - 0.01), DT)
    assert inter.contact
    fz = inter.force[2]
    assert fz == pytest.approx(PARAMS['contacts']['foot']['stiffness'] * 0.01)
    # r x F with r = (0.25, 0.25, -0.42): roll torque +0.25 F, pitch torque -0.25 F
    assert inter.torque[0] == pytest.approx(0.25 * fz)
    assert inter.torque[1] == pytest.approx(-0.25 * fz)


def test_sliding_foot_friction_opposes_motion_within_the_cone():
    env = make_env()
    st = state(0.0, 0.0, -FEET_Z - 0.004, v=(0.0, 0.0, 0.0))
    env.interact('uav1', 0.0, st, DT)                 # anchors the feet
    st.velocity = np.array([1.0, 0.0, 0.0])
    st.position = st.position + np.array([0.05, 0.0, 0.0])
    inter = env.interact('uav1', DT, st, DT)
    mu = PARAMS['contacts']['foot']['friction']
    assert inter.force[0] < 0.0
    assert abs(inter.force[0]) == pytest.approx(mu * inter.force[2], rel=1e-6)   # slipping


def test_magnet_face_spring_then_rigid():
    env = make_env(bricks=[BrickInit('r', 'RED', (0.0, 0.0, 0.1), 0.0)])
    top, face = 0.2, -0.32
    k = PARAMS['contacts']['face']
    f1 = env.interact('uav1', 0.0, state(0.0, 0.0, top - face - 0.03), DT)
    assert f1.force[2] == pytest.approx(k['spring'] * 0.03)
    assert f1.torque == pytest.approx([0.0, 0.0, 0.0], abs=1e-12)   # straight below the origin
    env2 = make_env(bricks=[BrickInit('r', 'RED', (0.0, 0.0, 0.1), 0.0)])
    f2 = env2.interact('uav1', 0.0, state(0.0, 0.0, top - face - 0.06), DT)
    # exactly the bottomed-out rod: the feet (0.1 m below the face, straddling the brick) are
    # still 0.04 m above the ground
    assert f2.force[2] == pytest.approx(k['spring'] * 0.05 + k['hard_stiffness'] * 0.01)


def test_uav_flying_into_a_wall_side_is_pushed_back_and_crashes_when_fast():
    wall = Box('w', 'uav_wall_block', (1.0, 0.0, 0.85), 0.0, (0.3, 4.0, 1.7))   # face at x = 0.85
    env = make_env([wall])
    st = state(0.85 - 0.25 + 0.01, 0.0, 1.2, v=(0.5, 0.0, 0.0))   # front feet 1 cm inside
    inter = env.interact('uav1', 0.0, st, DT)
    assert inter.force[0] < 0.0 and abs(inter.force[2]) < 1e-9
    env.step(DT, DT, {'uav1': st})
    assert not env.crashed('uav1')
    env = make_env([wall])
    st = state(0.85 - 0.25 + 0.01, 0.0, 1.2, v=(3.0, 0.0, 0.0))
    env.interact('uav1', 0.0, st, DT)
    ev = env.step(DT, DT, {'uav1': st})
    assert [e.kind for e in ev] == ['CRASH'] and env.crashed('uav1')


def grasp(env, x=0.0):
    env.set_magnet('uav1', True)
    st = state(x, 0.0, 0.206 - 0.01 + 0.32)
    env.interact('uav1', 0.0, st, DT)
    env.step(DT, DT, {'uav1': st})
    assert env.gripper_state('uav1').gripping


def test_weight_transfer_when_a_held_brick_or_the_feet_touch():
    env = make_env(bricks=[BrickInit('r', 'RED', (0.0, 0.0, 0.1), 0.0)])
    grasp(env)
    bottom = -0.32 - 0.006 - 0.2                    # held brick's bottom, body z
    f_air = env.interact('uav1', 0.0, state(5.0, 5.0, 3.0), DT).force[2]
    assert f_air == pytest.approx(-1.0 * G)          # hanging: just its weight
    zs = [-bottom + 0.005, -bottom - 0.002, -bottom - 0.005]   # descending onto the ground
    fz = [env.interact('uav1', 0.0, state(5.0, 5.0, z), DT).force[2] for z in zs]
    assert fz[0] == pytest.approx(-G)
    assert fz[0] < fz[1] < fz[2] and fz[2] > 0.0      # the ground takes the brick, then the UAV
    # a grasp that missed: the feet land on the ground on both sides of a brick
    env2 = make_env(bricks=[BrickInit('r', 'RED', (0.0, 0.0, 0.1), 0.0)])
    inter = env2.interact('uav1', 0.0, state(0.0, 1.0, -FEET_Z - 0.01), DT)
    assert inter.force[2] == pytest.approx(4 * PARAMS['contacts']['foot']['stiffness'] * 0.01)


def test_held_brick_against_the_wall_top_pushes_up_and_tilts():
    wall = Box('w', 'uav_wall_block', (0.0, 0.0, 0.85), math.pi / 2, (4.0, 0.3, 1.7))  # along y
    env = make_env([wall], bricks=[BrickInit('g', 'GREEN', (5.0, 0.0, 0.1), math.pi / 2)])
    grasp(env, x=5.0)
    bottom = -0.32 - 0.006 - 0.2                      # held brick's bottom, body z
    # the GREEN brick lies along world y (its 0.2 m width across x); the block spans |x| < 0.15
    st = state(0.3, 0.0, 1.7 - bottom - 0.01)         # brick spans x 0.2..0.4 (width across x)
    inter = env.interact('uav1', 0.0, st, DT)
    assert not inter.contact                          # beside the block (block: |x| < 0.15)
    st = state(0.2, 0.0, 1.7 - bottom - 0.01)         # now x 0.1..0.3: its -x edge over the block
    inter = env.interact('uav1', 0.0, st, DT)
    assert inter.contact and inter.force[2] > -G
    # the support is at -x of the UAV: r x F with r_x < 0, F_z > 0 -> pitch torque > 0
    assert inter.torque[1] > 0.0


def test_held_brick_on_a_sloped_wing_is_guided_toward_the_channel_axis():
    roll = math.atan2(0.1, 0.075)                   # wing from 0.12 m (z 1.7) to 0.195 m (z 1.8)
    wing = Box('wing', 'uav_wall_wing', (0.0, 0.1575, 1.75), 0.0, (4.0, 0.125, 0.01), roll=roll)
    env = make_env([wing], bricks=[BrickInit('r', 'RED', (5.0, 0.0, 0.1), 0.0)])
    grasp(env, x=5.0)
    bottom = -0.32 - 0.006 - 0.2
    # brick centre 0.05 m toward the wing: its +y bottom edge (lat 0.15) meets the slope at 1.74 m
    st = state(0.0, 0.05, 1.745 - bottom)
    inter = env.interact('uav1', 0.0, st, DT)
    assert inter.contact
    assert inter.force[1] < 0.0 and inter.force[2] > -G     # pushed toward the axis and up
    st = state(0.0, 0.0, 1.745 - bottom)                     # centred: clear of the wing
    assert not env.interact('uav1', 0.0, st, DT).contact
