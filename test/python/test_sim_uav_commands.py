"""Command API, state machine, bad inputs, determinism, crash, sensors and parameters of UavSim."""
import copy
import math
import os

import numpy as np
import pytest

from wall_building.sim.uav import STATES, UavSim, quiet_params, validate_uav_params

CONFIG = os.path.join(os.path.dirname(__file__), '..', '..', 'config')
DT = 0.005
AREA = np.array([[-20.0, -20.0], [20.0, -20.0], [20.0, 20.0], [-20.0, 20.0]])



class Flight:
    def __init__(self, params, frames, seed=1, quiet=True, area=AREA, start=(0.0, 0.0, 0.0)):
        p = quiet_params(params) if quiet else params
        self.u = UavSim('uav1', p, frames, start=start, safety_area=area,
                        rng=np.random.default_rng(seed), standalone_ground=True)
        self.t = 0.0
        self.states = [self.u.diagnostics()['state']]

    def run(self, seconds, range_fn=None):
        for _ in range(int(round(seconds / DT))):
            self.note()
            self.u.step(self.t, DT, None, range_fn)
            self.t += DT
        self.note()
        return self

    def note(self):
        s = self.u.diagnostics()['state']
        if self.states[-1] != s:
            self.states.append(s)

    def until(self, state, limit=60.0):
        for _ in range(int(limit / 0.1)):
            if self.u.diagnostics()['state'] == state:
                return self
            self.run(0.1)
        raise AssertionError(f'never reached {state}: {self.states}')

    def airborne(self):
        assert self.u.takeoff()[0]
        return self.until('FLYING').run(1.0)


def test_takeoff_and_land_state_sequence(params, frames):
    f = Flight(params, frames, start=(3.0, -2.0, 1.0))
    u = f.u
    assert u.diagnostics()['state'] == 'LANDED' and u.truth.position[2] == pytest.approx(0.42)
    ok, msg = u.takeoff()
    assert ok, msg
    f.until('FLYING')
    f.run(2.0)
    d = u.diagnostics()
    assert d['flying_normally'] and not d['has_goal']
    assert u.truth.position[2] == pytest.approx(params['landoff']['takeoff_height'], abs=0.05)
    assert np.allclose(u.truth.position[:2], (3.0, -2.0), atol=0.05)
    assert math.atan2(u.truth.rotation[1, 0], u.truth.rotation[0, 0]) == pytest.approx(1.0, abs=0.02)
    ok, msg = u.land()
    assert ok, msg
    f.until('LANDED')
    assert f.states == ['LANDED', 'TAKING_OFF', 'FLYING', 'LANDING', 'LANDED']
    f.run(2.0)
    assert u.truth.position[2] == pytest.approx(0.42, abs=0.01)
    assert u.af.thrust() < 1e-6 and u.diagnostics()['motors'] == 'OFF'   # disarmed on touch-down
    assert all(s in STATES for s in f.states)
    assert u.takeoff()[0]                                                 # and again
    f.until('FLYING')


def test_commands_not_allowed_in_the_current_state(params, frames):
    f = Flight(params, frames)
    u = f.u
    for call in (u.land, u.land_home, u.eland, u.hover, lambda: u.goto((0, 0, 3), 0.0),
                 lambda: u.set_trajectory(0.1, [((0, 0, 3), 0.0)]), lambda: u.set_heading(1.0)):
        ok, msg = call()
        assert not ok and 'LANDED' in msg
    f.airborne()
    ok, msg = u.takeoff()
    assert not ok and 'FLYING' in msg
    assert u.land()[0]
    ok, msg = u.goto((0, 0, 3), 0.0)
    assert not ok and 'LANDING' in msg


def test_eland_is_faster_than_land(params, frames):
    times = {}
    for cmd in ('land', 'eland'):
        f = Flight(params, frames).airborne()
        u = f.u
        assert u.goto(u.estimate()['position'] + (0, 0, 3.0), 0.0)[0]
        f.run(6.0)
        t0 = f.t
        assert getattr(u, cmd)()[0]
        assert u.diagnostics()['state'] == ('LANDING' if cmd == 'land' else 'ELAND')
        f.until('LANDED')
        times[cmd] = f.t - t0
    assert times['eland'] < times['land']


def test_land_home(params, frames):
    f = Flight(params, frames, start=(1.0, 1.0, 0.0)).airborne()
    u = f.u
    assert u.goto((7.0, -3.0, 4.0), 0.0)[0]
    f.run(8.0)
    ok, msg = u.land_home()
    assert ok, msg
    assert u.diagnostics()['landing_home']
    f.until('LANDED')
    assert 'LANDING' in f.states
    assert np.allclose(u.truth.position, (1.0, 1.0, 0.42), atol=0.05)


def test_land_home_after_a_visual_servoing_detour_lands_at_the_take_off_position(params, frames):
    """ROS trial seed 31 (session 6): the home re-expressed through a BRICK frame whose relation to
    the GPS frame changed while it was active (its heading error) moved metres, and land_home was
    refused.  The home stays in the GPS frame."""
    f = Flight(params, frames, start=(1.0, 1.0, 0.0)).airborne()
    u = f.u
    assert u.goto((6.0, -2.0, 2.0), 0.0)[0]
    f.run(8.0)
    # the UAV 'over a brick' at (6, -2): measurements of its pose in the brick frame, the brick
    # seen 0.3 rad off, then (after the switch) the detector's heading estimate settles on 0.0
    for k in range(5):
        assert u.feed_brick_measurement(f.t, (0.0, 0.0, 1.8), 0.3)[0]
        f.run(0.05)
    assert u.change_estimator('BRICK')[0]
    for k in range(40):
        assert u.feed_brick_measurement(f.t, (0.0, 0.0, 1.8), 0.3 * (1.0 - k / 39.0))[0]
        f.run(0.05)
    assert u.change_estimator('GPS')[0]
    f.run(2.0)
    ok, msg = u.land_home()
    assert ok, msg
    f.until('LANDED', limit=90.0)
    assert np.allclose(u.truth.position[:2], (1.0, 1.0), atol=0.1)


def test_hover_stops_a_moving_uav(params, frames):
    f = Flight(params, frames).airborne()
    u = f.u
    assert u.set_constraints('fast')[0]
    assert u.goto(u.estimate()['position'] + (15.0, 0.0, 0.0), 0.0)[0]
    f.run(3.0)
    assert np.linalg.norm(u.truth.velocity) > 2.0
    assert u.hover()[0]
    f.run(4.0)
    p = u.truth.position.copy()
    f.run(2.0)
    assert np.linalg.norm(u.truth.position - p) < 0.02
    assert not u.diagnostics()['has_goal']


BAD = {
    'nan position': lambda u: u.goto((math.nan, 0.0, 3.0), 0.0),
    'inf position': lambda u: u.goto((0.0, math.inf, 3.0), 0.0),
    'short position': lambda u: u.goto((0.0, 3.0), 0.0),
    'text position': lambda u: u.goto('up', 0.0),
    'nan heading': lambda u: u.goto((0.0, 0.0, 3.0), math.nan),
    'outside safety area': lambda u: u.goto((25.0, 0.0, 3.0), 0.0),
    'below min height': lambda u: u.goto((0.0, 0.0, 0.4), 0.0),
    'above max height': lambda u: u.goto((0.0, 0.0, 18.5), 0.0),
    'trajectory dt 0': lambda u: u.set_trajectory(0.0, [((0.0, 0.0, 3.0), 0.0)]),
    'trajectory dt < 0': lambda u: u.set_trajectory(-0.1, [((0.0, 0.0, 3.0), 0.0)]),
    'trajectory dt nan': lambda u: u.set_trajectory(math.nan, [((0.0, 0.0, 3.0), 0.0)]),
    'trajectory empty': lambda u: u.set_trajectory(0.1, []),
    'trajectory too long': lambda u: u.set_trajectory(0.1, [((0.0, 0.0, 3.0), 0.0)] * 5001),
    'trajectory nan point': lambda u: u.set_trajectory(0.1, [((0.0, 0.0, 3.0), 0.0),
                                                             ((0.0, math.nan, 3.0), 0.0)]),
    'trajectory point outside': lambda u: u.set_trajectory(0.1, [((0.0, 0.0, 3.0), 0.0),
                                                                 ((0.0, 30.0, 3.0), 0.0)]),
    'trajectory malformed': lambda u: u.set_trajectory(0.1, [(0.0, 0.0, 3.0)]),
    'unknown estimator': lambda u: u.change_estimator('RTK'),
    'brick without measurement': lambda u: u.change_estimator('BRICK'),
    'unknown constraints': lambda u: u.set_constraints('ludicrous'),
    'nan set_heading': lambda u: u.set_heading(math.inf),
}


@pytest.mark.parametrize('case', sorted(BAD))
def test_bad_input_is_rejected_and_the_uav_keeps_hovering(params, frames, case):
    f = Flight(params, frames).airborne()
    u = f.u
    before = u.diagnostics()
    p0 = u.truth.position.copy()
    ok, msg = BAD[case](u)
    assert ok is False
    assert isinstance(msg, str) and len(msg) > 10 and 'uav1' in msg
    f.run(2.0)
    after = u.diagnostics()
    assert np.linalg.norm(u.truth.position - p0) < 0.03
    assert after['state'] == 'FLYING' and not after['has_goal']
    assert np.allclose(after['reference'][0], before['reference'][0])
    assert after['active_estimator'] == before['active_estimator']
    assert after['active_constraints'] == before['active_constraints']


def test_goto_whose_path_leaves_a_concave_area_is_rejected(params, frames):
    u_area = np.array([[-10, -10], [10, -10], [10, 10], [5, 10], [5, -5], [-5, -5], [-5, 10], [-10, 10]])
    f = Flight(params, frames, area=u_area, start=(-7.0, 0.0, 0.0)).airborne()
    ok, msg = f.u.goto((7.0, 0.0, 3.0), 0.0)          # both ends inside, the path crosses the notch
    assert not ok and 'path' in msg
    assert f.u.goto((-7.0, -7.0, 3.0), 0.0)[0]


def test_headings_are_wrapped(params, frames):
    f = Flight(params, frames).airborne()
    u = f.u
    assert u.goto(u.estimate()['position'], 4.0)[0]
    assert u.diagnostics()['reference'][1] == pytest.approx(4.0 - 2 * math.pi)
    f.run(6.0)
    heading = math.atan2(u.truth.rotation[1, 0], u.truth.rotation[0, 0])
    assert heading == pytest.approx(4.0 - 2 * math.pi, abs=0.02)


def _flight_log(params, frames, seed):
    f = Flight(params, frames, seed=seed, quiet=False).airborne()
    assert f.u.goto((4.0, 3.0, 3.0), 1.0)[0]
    log = []
    for _ in range(400):
        f.run(0.01)
        tr = f.u.truth
        log.append(np.concatenate([tr.position, tr.velocity, tr.rotation.ravel(), f.u.imu()[2],
                                   [f.u.garmin(3.0), f.u.battery_voltage()]]))
    return np.array(log)


def test_same_seed_same_flight(params, frames):
    a, b = _flight_log(params, frames, 42), _flight_log(params, frames, 42)
    assert np.array_equal(a, b)
    c = _flight_log(params, frames, 43)
    assert not np.allclose(a, c)


def test_crash_stops_the_uav(params, frames):
    f = Flight(params, frames).airborne()
    u = f.u
    ok, msg = u.crash('hit the wall')
    assert 'hit the wall' in msg
    d = u.diagnostics()
    assert d['state'] == 'CRASHED' and d['crash_reason'] == 'hit the wall'
    f.run(3.0)
    assert u.af.thrust() < 1e-6                       # motors off
    assert u.truth.position[2] < 0.45                 # fell onto the (standalone) ground
    for call in (u.takeoff, u.land, u.eland, u.hover, lambda: u.goto((0, 0, 3), 0.0),
                 lambda: u.change_estimator('OPTFLOW'), lambda: u.set_constraints('slow')):
        ok, msg = call()
        assert not ok and 'crash' in msg
    assert u.diagnostics()['state'] == 'CRASHED'


def test_imu_garmin_battery(params, frames):
    f = Flight(params, frames, quiet=False, seed=3)
    u = f.u
    assert u.battery_voltage() == pytest.approx(25.2, abs=0.01)
    f.run(1.0)
    v_landed = u.battery_voltage()
    f.airborne()
    q, w, a = u.imu()
    assert q.shape == (4,) and np.linalg.norm(q) == pytest.approx(1.0)
    tr = u.truth.rotation
    assert math.atan2(2 * (q[3] * q[2] + q[0] * q[1]), 1 - 2 * (q[1] ** 2 + q[2] ** 2)) == \
        pytest.approx(math.atan2(tr[1, 0], tr[0, 0]), abs=0.02)
    assert a[2] == pytest.approx(9.81, abs=0.5) and np.linalg.norm(w) < 0.2
    # Garmin: the ray points down from its mount on the left side
    o, d = u.garmin_ray()
    assert np.allclose(d, (0, 0, -1), atol=0.05)
    assert o[2] == pytest.approx(u.truth.position[2] - 0.10, abs=0.02)
    rs = [u.garmin(5.0) for _ in range(2000)]
    assert np.mean(rs) == pytest.approx(5.0, abs=0.005) and np.std(rs) == pytest.approx(0.02, rel=0.15)
    assert u.garmin(0.05) is None and u.garmin(40.0) is None and u.garmin(math.inf) is None
    calls = []
    f.run(0.2, range_fn=lambda o, d, m: calls.append(m) or (o[2] - 0.0) / -d[2])
    assert len(calls) >= 19 and calls[0] == pytest.approx(36.0)
    assert u.garmin() == pytest.approx(o[2], abs=0.1)
    # battery drains faster in flight than on the ground
    v0, t0 = u.battery_voltage(), f.t
    f.run(20.0)
    assert u.battery_voltage() < v0 < v_landed <= 25.2
    assert 300.0 < u.battery.power < 700.0            # hover power of a 3.5 kg, 15" quad [W]


def test_params_are_validated(params, frames):
    with pytest.raises(ValueError, match='dynamics.mass'):
        bad = copy.deepcopy(params)
        del bad['dynamics']['mass']
        UavSim('uav1', bad, frames, rng=np.random.default_rng(0))
    with pytest.raises(ValueError, match='se3.max_tilt'):
        bad = copy.deepcopy(params)
        bad['se3']['max_tilt'] = 2.0
        validate_uav_params(bad)
    with pytest.raises(ValueError, match='constraints.sets.slow.descending_speed'):
        bad = copy.deepcopy(params)
        bad['constraints']['sets']['slow']['descending_speed'] = math.nan
        validate_uav_params(bad)
    with pytest.raises(ValueError, match='constraints.default'):
        bad = copy.deepcopy(params)
        bad['constraints']['default'] = 'warp'
        validate_uav_params(bad)
    with pytest.raises(ValueError, match='estimation.default'):
        bad = copy.deepcopy(params)
        bad['estimation']['default'] = 'BRICK'
        validate_uav_params(bad)
    with pytest.raises(ValueError, match='rng'):
        UavSim('uav1', params, frames)
    with pytest.raises(ValueError, match='safety_area'):
        UavSim('uav1', params, frames, safety_area=[[0, 0], [1, 1]], rng=np.random.default_rng(0))
    assert validate_uav_params(quiet_params(params, sensors=True))


def test_every_estimator_is_offered_beside_the_active_one(params, frames):
    # (the MRS estimation manager publishes each estimator's odometry; the placing measures the GPS
    # frame's motion against the optic flow)
    f = Flight(params, frames, quiet=False, seed=4)
    u = f.u
    f.airborne().run(20.0)
    tr = u.truth.position
    g, o = u.estimate_of('GPS'), u.estimate_of('OPTFLOW')
    assert np.allclose(g['position'], u.estimate()['position'])       # GPS is active
    assert not np.allclose(g['position'][:2], o['position'][:2], atol=1e-6)
    for e in (g, o):
        assert np.linalg.norm(e['position'][:2] - tr[:2]) < 3.0
        R = e['rotation']
        assert math.atan2(R[1, 0], R[0, 0]) == pytest.approx(e['heading'], abs=1e-9)
    # the optic-flow frame moves far less than the GPS frame over a few seconds
    d0 = (g['position'] - o['position'])[:2]
    e0 = (o['position'] - tr)[:2]
    f.run(4.0)
    g, o, tr = u.estimate_of('GPS'), u.estimate_of('OPTFLOW'), u.truth.position
    assert np.linalg.norm((o['position'] - tr)[:2] - e0) < 0.1
    assert np.isfinite(d0).all()
    with pytest.raises(ValueError):
        u.estimate_of('BRICK')
