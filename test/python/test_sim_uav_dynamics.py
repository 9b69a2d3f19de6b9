"""Airframe physics of the simulated UAV: rigid body, rotor lag, drag, wind, external wrench."""
import math
import os

import numpy as np
import pytest

from wall_building.sim.types import Interaction
from wall_building.sim.uav import UavSim, quiet_params
from wall_building.sim.uav.dynamics import MOTORS_ACTIVE, MOTORS_IDLE, MOTORS_OFF, Airframe
from wall_building.sim.uav.noise import GaussMarkov, NormalPool

CONFIG = os.path.join(os.path.dirname(__file__), '..', '..', 'config')
DT = 0.005



def airframe(params, z=10.0, heading=0.0, seed=0):
    p = quiet_params(params)
    return Airframe(p['dynamics'], p['pixhawk'], p['wind'], NormalPool(np.random.default_rng(seed)),
                    0.0, 0.0, z, heading)


def run(af, seconds, thrust=0.0, rates=(0.0, 0.0, 0.0), mode=MOTORS_OFF, wrench=(0.0,) * 6, me=0.0,
        t0=0.0):
    t = t0
    for _ in range(int(round(seconds / DT))):
        af.step(t, DT, thrust, rates[0], rates[1], rates[2], mode, True, *wrench, me, False)
        t += DT
    return t


def test_mass_and_thrust_to_weight_match_the_issue(params):
    af = airframe(params)
    assert af.mass == pytest.approx(3.5)
    assert af.max_total_thrust / (af.mass * af.g) == pytest.approx(3.0)


def test_free_fall_with_motors_off(params):
    af = airframe(params)
    run(af, 0.3)
    # drag is small at < 3 m/s: within 3 % of the vacuum fall
    assert af.pz == pytest.approx(10.0 - 0.5 * 9.81 * 0.3 ** 2, rel=0.03)
    assert af.vz == pytest.approx(-9.81 * 0.3, rel=0.03)
    assert af.vz > -9.81 * 0.3          # drag slows the fall


def test_hover_thrust_holds_altitude(params):
    af = airframe(params)
    m_g = af.mass * af.g
    af.f = [m_g / 4.0] * 4                    # motors already at hover thrust
    run(af, 2.0, thrust=m_g, mode=MOTORS_ACTIVE)
    assert abs(af.vz) < 1e-6 and abs(af.pz - 10.0) < 1e-6
    assert af.thrust() == pytest.approx(m_g, rel=1e-9)


def test_motor_thrust_first_order_lag(params):
    af = airframe(params)
    m_g = af.mass * af.g
    tau = params['dynamics']['motor_time_constant']
    run(af, tau, thrust=m_g, mode=MOTORS_ACTIVE)
    # after one time constant: 63 % of the step (exactly discretised, so within 1 %)
    assert af.thrust() == pytest.approx(m_g * (1.0 - math.exp(-1.0)), rel=0.01)


def test_rotation_stays_orthonormal_while_tumbling(params):
    af = airframe(params, z=1000.0)
    af.wx, af.wy, af.wz = 7.0, -3.0, 11.0
    run(af, 5.0, wrench=(0.0, 0.0, 0.0, 0.2, -0.3, 0.1))
    R = np.array(af.rotation()).reshape(3, 3)
    assert np.allclose(R @ R.T, np.eye(3), atol=1e-9)
    assert np.linalg.det(R) == pytest.approx(1.0, abs=1e-9)


def test_external_torque_accelerates_the_body(params):
    af = airframe(params)
    jx = params['dynamics']['inertia'][0]
    run(af, 0.1, wrench=(0.0, 0.0, 0.0, 0.3, 0.0, 0.0))
    assert af.wx == pytest.approx(0.3 / jx * 0.1, rel=1e-6)
    # a carried brick adds roll/pitch inertia m * arm^2 (uav_dynamics.yaml extra_mass_arm)
    af2 = airframe(params)
    arm = params['dynamics']['extra_mass_arm']
    run(af2, 0.1, wrench=(0.0, 0.0, -9.81, 0.3, 0.0, 0.0), me=1.0)
    assert af2.wx == pytest.approx(0.3 / (jx + arm ** 2) * 0.1, rel=1e-6)


def test_extra_mass_adds_translational_inertia(params):
    af = airframe(params)
    run(af, 0.1, wrench=(9.0, 0.0, 0.0, 0.0, 0.0, 0.0), me=1.0)
    # a = F / (m + me) (+ a little drag)
    assert af.vx == pytest.approx(9.0 / 4.5 * 0.1, rel=0.02)


def test_drag_in_wind_pushes_downwind(params):
    p = quiet_params(params)
    p['wind'].update(mean_speed=3.0, mean_direction=math.pi / 2)
    af = Airframe(p['dynamics'], p['pixhawk'], p['wind'], NormalPool(np.random.default_rng(0)),
                  0.0, 0.0, 50.0, 0.0)
    af.step(0.0, DT, 0.0, 0, 0, 0, MOTORS_OFF, True, 0, 0, 0, 0, 0, 0, 0.0, False)
    c1 = p['dynamics']['drag_linear'][0]
    c2 = p['dynamics']['drag_quadratic']
    assert af.ay == pytest.approx((c1 * 3.0 + c2 * 9.0) / 3.5, rel=1e-6)
    assert abs(af.ax) < 1e-9


def test_wind_gusts_are_seeded_gauss_markov(params):
    p = dict(params['wind'], mean_speed=0.0, gust_sigma_horizontal=0.8, gust_time_constant=2.0)
    from wall_building.sim.uav.dynamics import Wind
    w1 = Wind(p, NormalPool(np.random.default_rng(4)))
    w2 = Wind(p, NormalPool(np.random.default_rng(4)))
    xs = []
    for k in range(200000):
        a = w1.update(k * 0.05)
        assert a == w2.update(k * 0.05)
        xs.append(a[0])
    xs = np.array(xs)
    assert xs.std() == pytest.approx(0.8, rel=0.1)
    lag = int(2.0 / 0.05)
    ac = np.mean(xs[:-lag] * xs[lag:]) / np.mean(xs * xs)
    assert ac == pytest.approx(math.exp(-1.0), abs=0.08)


def test_gauss_markov_exact_discretisation():
    g = GaussMarkov(2.0, 10.0, NormalPool(np.random.default_rng(1)))
    xs = np.array([g.step(0.5) for _ in range(100000)])
    a = math.exp(-0.5 / 10.0)
    innov = xs[1:] - a * xs[:-1]
    assert innov.std() == pytest.approx(math.sqrt(1 - a * a) * 2.0, rel=0.02)


def test_mixer_saturates_each_motor(params):
    af = airframe(params)
    run(af, 0.3, thrust=1000.0, rates=(50.0, -50.0, 50.0), mode=MOTORS_ACTIVE)
    assert max(af.f) <= af.f_max + 1e-9
    assert min(af.f) >= 0.0
    assert af.thrust() <= af.max_total_thrust + 1e-9


def test_idle_motors_give_idle_thrust(params):
    af = airframe(params)
    run(af, 1.0, thrust=100.0, mode=MOTORS_IDLE)
    assert af.thrust() == pytest.approx(4 * af.f_idle, rel=1e-3)


def test_landed_uav_rests_on_standalone_ground(params, frames):
    u = UavSim('uav1', params, frames, start=(1.0, 2.0, 0.3), rng=np.random.default_rng(0),
               standalone_ground=True)
    assert u.truth.position[2] == pytest.approx(0.42)          # feet at -0.42 touch z = 0
    t = 0.0
    for _ in range(1000):
        u.step(t, DT)
        t += DT
    tr = u.truth
    assert tr.position[2] == pytest.approx(0.42, abs=0.01)
    assert np.allclose(tr.position[:2], (1.0, 2.0), atol=0.01)
    assert np.linalg.norm(tr.velocity) < 0.02
    assert u.diagnostics()['state'] == 'LANDED'


def test_without_ground_and_contact_the_uav_falls(params, frames):
    # the world's environment provides the contact forces; UavSim alone does not invent a ground
    u = UavSim('uav1', params, frames, rng=np.random.default_rng(0))
    t = 0.0
    for _ in range(100):
        u.step(t, DT, Interaction())
        t += DT
    assert u.truth.position[2] < 0.3


def test_environment_contact_force_supports_the_uav(params, frames):
    # an Interaction carrying the ground reaction (contact=True) replaces the standalone ground,
    # which would otherwise add its own support and push the UAV up
    u = UavSim('uav1', quiet_params(params), frames, rng=np.random.default_rng(0),
               standalone_ground=True)
    u.af.f = [u.af.f_idle] * 4
    support = Interaction(force=np.array([0.0, 0.0, 3.5 * 9.81 - 4 * u.af.f_idle]), contact=True)
    t = 0.0
    for _ in range(400):
        u.step(t, DT, support)
        t += DT
    assert np.linalg.norm(u.truth.velocity) < 1e-6
    assert u.truth.position[2] == pytest.approx(0.42, abs=1e-6)
