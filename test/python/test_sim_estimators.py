"""Estimators of the simulated UAV (GPS, OPTFLOW, BRICK) and switching between them."""
import math
import os

import numpy as np
import pytest

from wall_building.sim.uav import UavSim, quiet_params
from wall_building.sim.uav.estimators import EstimatorBank
from wall_building.sim.uav.noise import NormalPool

CONFIG = os.path.join(os.path.dirname(__file__), '..', '..', 'config')
DT = 0.005



def bank(params, seed=5):
    return EstimatorBank(params['estimation'], NormalPool(np.random.default_rng(seed)),
                         NormalPool(np.random.default_rng(seed + 100)), (0.0, 0.0, 0.0, 0.0))


class Flight:
    def __init__(self, params, frames, seed=1, quiet=True):
        p = quiet_params(params) if quiet else params
        self.u = UavSim('uav1', p, frames, rng=np.random.default_rng(seed), standalone_ground=True)
        self.t = 0.0
        self.brick = None          # (bx, by, bz, yaw) of a brick fed as measurements at 20 Hz
        self.n = 0

    def run(self, seconds, cb=None):
        for _ in range(int(round(seconds / DT))):
            if self.brick is not None and self.n % 10 == 0:
                self.feed()
            self.u.step(self.t, DT)
            self.t += DT
            self.n += 1
            if cb is not None:
                cb(self.u)
        return self

    def brick_pose(self):
        """The true UAV pose in the brick frame (brick at origin, long axis = +x)."""
        bx, by, bz, yaw = self.brick
        tr = self.u.truth
        c, s = math.cos(yaw), math.sin(yaw)
        dx, dy = tr.position[0] - bx, tr.position[1] - by
        h = math.atan2(tr.rotation[1, 0], tr.rotation[0, 0]) - yaw
        return np.array([c * dx + s * dy, -s * dx + c * dy, tr.position[2] - bz]), h

    def feed(self):
        p, h = self.brick_pose()
        assert self.u.feed_brick_measurement(self.t, p, h)[0]

    def airborne(self):
        assert self.u.takeoff()[0]
        for _ in range(60):
            self.run(0.5)
            if self.u.diagnostics()['state'] == 'FLYING':
                break
        return self.run(1.0)


def max_move(f, seconds):
    p0 = f.u.truth.position.copy()
    out = [0.0]
    f.run(seconds, cb=lambda u: out.__setitem__(0, max(out[0], np.linalg.norm(u.truth.position - p0))))
    return out[0]


def test_gps_drift_is_the_configured_gauss_markov_process(params):
    g = params['estimation']['gps']
    b = bank(params)
    n, dt = 300000, 1.0 / g['rate']          # 30000 s = 100 correlation times at 10 Hz
    xs = np.empty((n, 2))
    for k in range(n):
        b.update((k + 1) * dt, dt, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        xs[k] = b.drift[0].x, b.drift[1].x
    sigma, tau = g['drift_sigma'], g['drift_tau']
    assert xs.std(axis=0) == pytest.approx([sigma, sigma], rel=0.15)
    lag = int(round(tau / dt))
    for i in (0, 1):
        x = xs[:, i]
        ac = np.mean(x[:-lag] * x[lag:]) / np.mean(x * x)
        assert ac == pytest.approx(math.exp(-1.0), abs=0.1)
        # exact discretisation: x_{k+1} - a x_k ~ N(0, (1 - a^2) sigma^2)
        a = math.exp(-dt / tau)
        assert (x[1:] - a * x[:-1]).std() == pytest.approx(math.sqrt(1 - a * a) * sigma, rel=0.02)


def test_gps_estimate_error_is_the_drift_plus_filtered_noise(params):
    b = bank(params, seed=9)
    errs, drift = [], []
    for k in range(60000):          # 600 s at 100 Hz
        b.update((k + 1) * 0.01, 0.01, 1.0, 2.0, 3.0, 0.0, 0.0, 0.0, 0.0)
        p, v, h = b.pose('GPS')
        errs.append((p[0] - 1.0, p[1] - 2.0, p[2] - 3.0))
        drift.append((b.drift[0].x, b.drift[1].x, b.drift[2].x))
    e, d = np.array(errs), np.array(drift)
    # horizontal error follows the drift; the white fix noise is filtered to ~2 cm
    assert np.std(e[:, :2] - d[:, :2]) < 0.05
    assert np.std(e[:, 2] - d[:, 2]) < 0.03
    # vertical (barometer + Garmin fusion) is much smaller than horizontal
    assert np.abs(e[:, 2]).max() < 0.3


def test_optflow_drifts_slowly_from_the_gps_start(params):
    b = bank(params, seed=3)
    p0, _, _ = b.pose('OPTFLOW')
    g0, _, _ = b.pose('GPS')
    assert p0 == pytest.approx(g0[:2] + (p0[2],))           # coincident at start
    x = 0.0
    for k in range(6000):           # 60 s flying at 1 m/s
        x += 0.01
        b.update((k + 1) * 0.01, 0.01, x, 0.0, 3.0, 1.0, 0.0, 0.0, 0.0)
    p, v, _ = b.pose('OPTFLOW')
    err = math.hypot(p[0] - x - p0[0], p[1] - p0[1])
    assert 0.0 < err < 2.0
    assert abs(v[0] - 1.0) < 0.2


def test_brick_estimate_follows_the_measurements(params, frames):
    f = Flight(params, frames).airborne()
    f.brick = (1.0, -1.5, 0.2, 0.7)
    assert f.u.goto(f.u.estimate()['position'] + (1.0, 0.5, 0.0), 0.3)[0]
    f.run(4.0)
    p, v, h = f.u.est.pose('BRICK')
    tp, th = f.brick_pose()
    assert np.allclose(p, tp, atol=0.02)
    assert abs(math.remainder(h - th, 2 * math.pi)) < 0.01
    assert f.u.diagnostics()['brick_estimator_healthy']


def test_brick_needs_a_recent_measurement(params, frames):
    f = Flight(params, frames).airborne()
    ok, msg = f.u.change_estimator('BRICK')
    assert not ok and 'BRICK' in msg
    f.brick = (0.0, 0.0, 0.2, 0.0)
    f.run(0.5)
    f.brick = None
    f.run(0.6)                                        # older than the 0.5 s timeout
    ok, msg = f.u.change_estimator('BRICK')
    assert not ok and 'timeout' in msg
    assert f.u.diagnostics()['active_estimator'] == 'GPS'


def test_switch_to_brick_without_a_lurch(params, frames):
    f = Flight(params, frames).airborne()
    f.brick = (1.5, -2.0, 0.2, 0.7)                   # brick frame 2.5 m away, rotated 0.7 rad
    f.run(1.0)
    ok, msg = f.u.change_estimator('BRICK')
    assert ok, msg
    est = f.u.estimate()
    tp, th = f.brick_pose()
    assert np.allclose(est['position'], tp, atol=0.02)
    assert est['heading'] == pytest.approx(th, abs=0.01)
    assert f.u.diagnostics()['reference'][1] == pytest.approx(th, abs=0.01)
    assert max_move(f, 1.0) < 0.1
    # references are now in the brick frame: 1.2 m above the brick's frame origin
    ok, msg = f.u.goto((0.0, 0.0, 1.2), 0.0)
    assert ok, msg
    f.run(8.0)
    tr = f.u.truth
    assert np.allclose(tr.position, (1.5, -2.0, 1.4), atol=0.05)
    assert math.atan2(tr.rotation[1, 0], tr.rotation[0, 0]) == pytest.approx(0.7, abs=0.02)


def test_switch_with_a_2m_frame_offset_does_not_lurch(params, frames):
    f = Flight(params, frames).airborne()
    f.u.est.of_eps[0] += 2.0                          # OPTFLOW frame 2 m off the GPS frame
    f.u.est.of_eps[1] -= 0.5
    ok, msg = f.u.change_estimator('OPTFLOW')
    assert ok, msg
    assert f.u.estimate()['frame_offset']['translation'][0] == pytest.approx(2.0, abs=0.01)
    assert max_move(f, 1.0) < 0.1
    assert f.u.change_estimator('GPS')[0]
    assert max_move(f, 1.0) < 0.1


def test_switch_during_a_trajectory_keeps_the_true_path(params, frames):
    f = Flight(params, frames).airborne()
    p0 = f.u.estimate()['position']
    pts = [(p0 + (0.05 * k, 0.0, 0.0), 0.0) for k in range(101)]     # 0.5 m/s along x, 10 s
    assert f.u.set_trajectory(0.1, pts)[0]
    f.run(4.0)
    truth_y = f.u.truth.position[1]
    f.u.est.of_eps[1] += 2.0
    assert f.u.change_estimator('OPTFLOW')[0]
    ys = []
    f.run(8.0, cb=lambda u: ys.append(u.truth.position[1]))
    assert max(abs(y - truth_y) for y in ys) < 0.1
    assert f.u.truth.position[0] == pytest.approx(p0[0] + 5.0, abs=0.1)


def test_brick_timeout_falls_back_with_a_warning(params, frames):
    f = Flight(params, frames).airborne()
    f.brick = (0.5, 0.5, 0.2, -1.0)
    f.run(1.0)
    assert f.u.change_estimator('BRICK')[0]
    f.run(1.0)
    f.brick = None                                    # the brick is lost from view
    moved = max_move(f, 2.0)
    d = f.u.diagnostics()
    assert d['active_estimator'] == params['estimation']['fallback'] == 'OPTFLOW'
    assert 'BRICK' in d['last_warning'] and 'fell back' in d['last_warning']
    assert moved < 0.1
    assert d['state'] == 'FLYING'


def test_estimate_outputs(params, frames):
    f = Flight(params, frames, quiet=False, seed=11).airborne()
    e = f.u.estimate()
    assert set(e) >= {'position', 'velocity', 'rotation', 'omega', 'frame_offset'}
    R = e['rotation']
    assert R.shape == (3, 3) and np.allclose(R @ R.T, np.eye(3), atol=1e-9)
    # x_frame = Rz(yaw) x_world + translation
    off = e['frame_offset']
    c, s = math.cos(off['yaw']), math.sin(off['yaw'])
    tr = f.u.truth.position
    x = np.array([c * tr[0] - s * tr[1], s * tr[0] + c * tr[1], tr[2]]) + off['translation']
    assert np.allclose(x, e['position'], atol=0.05)     # (the truth moved for < 10 ms since)
    assert np.linalg.norm(e['position'] - tr) < 3 * 0.7 * 1.5
