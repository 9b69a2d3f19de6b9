"""Tracking controller + tracker + mass estimator of the simulated UAV (closed loop on UavSim)."""
import math
import os

import numpy as np
import pytest

from wall_building.sim.types import Interaction
from wall_building.sim.uav import UavSim, quiet_params

CONFIG = os.path.join(os.path.dirname(__file__), '..', '..', 'config')
DT = 0.005



class Flight:
    """A UavSim on the standalone ground, stepped by the test (noise-free unless told)."""

    def __init__(self, params, frames, seed=1, quiet=True, start=(0.0, 0.0, 0.0)):
        p = quiet_params(params) if quiet else params
        self.u = UavSim('uav1', p, frames, start=start, rng=np.random.default_rng(seed),
                        standalone_ground=True)
        self.t = 0.0

    def run(self, seconds, interaction=None, cb=None):
        for _ in range(int(round(seconds / DT))):
            self.u.step(self.t, DT, interaction)
            self.t += DT
            if cb is not None:
                cb(self.u)
        return self

    def airborne(self):
        ok, msg = self.u.takeoff()
        assert ok, msg
        for _ in range(60):
            self.run(0.5)
            if self.u.diagnostics()['state'] == 'FLYING':
                break
        assert self.u.diagnostics()['state'] == 'FLYING'
        return self.run(1.0)


def record(u, what):
    out = []
    return out, (lambda uu: out.append(what(uu)))


@pytest.mark.parametrize('constraints', ['slow', 'medium', 'fast'])
def test_horizontal_5m_step_response(params, frames, constraints):
    f = Flight(params, frames).airborne()
    u = f.u
    assert u.set_constraints(constraints)[0]
    x0 = u.truth.position.copy()
    ok, msg = u.goto(u.estimate()['position'] + (5.0, 0.0, 0.0), 0.0)
    assert ok, msg
    xs, cb = record(u, lambda uu: uu.truth.position[0] - x0[0])
    f.run(15.0, cb=cb)
    xs = np.array(xs)
    assert xs.max() - 5.0 < 0.1 * 5.0                  # overshoot < 10 %
    outside = np.nonzero(np.abs(xs - 5.0) > 0.2)[0]
    assert outside[-1] * DT < 8.0                       # within 0.2 m in < 8 s
    assert abs(xs[-1] - 5.0) < 0.03
    assert not u.diagnostics()['has_goal']


def test_altitude_step_response(params, frames):
    f = Flight(params, frames).airborne()
    u = f.u
    z0 = u.truth.position[2]
    assert u.goto(u.estimate()['position'] + (0.0, 0.0, 3.0), 0.0)[0]
    zs, cb = record(u, lambda uu: uu.truth.position[2] - z0)
    f.run(12.0, cb=cb)
    zs = np.array(zs)
    assert zs.max() - 3.0 < 0.3
    assert np.nonzero(np.abs(zs - 3.0) > 0.1)[0][-1] * DT < 8.0
    assert abs(zs[-1] - 3.0) < 0.02


@pytest.mark.parametrize('constraints, speed', [('slow', 1.0), ('fast', 3.0)])
def test_constraint_sets_limit_the_speed(params, frames, constraints, speed):
    f = Flight(params, frames).airborne()
    u = f.u
    assert u.set_constraints(constraints)[0]
    assert u.goto(u.estimate()['position'] + (20.0, 0.0, 0.0), 0.0)[0]
    vs, cb = record(u, lambda uu: math.hypot(*uu.truth.velocity[:2]))
    f.run(25.0, cb=cb)
    assert 0.9 * speed < max(vs) < 1.1 * speed


def test_slow_set_descends_at_grasping_speed(params, frames):
    # paper Sec. 8.5: descending speed 0.25 m/s
    f = Flight(params, frames).airborne()
    u = f.u
    assert u.goto(u.estimate()['position'] + (0.0, 0.0, 2.0), 0.0)[0]
    f.run(6.0)
    assert u.set_constraints('slow')[0]
    assert u.goto(u.estimate()['position'] - (0.0, 0.0, 1.5), 0.0)[0]
    vz, cb = record(u, lambda uu: uu.truth.velocity[2])
    f.run(10.0, cb=cb)
    assert -0.28 < min(vz) < -0.22


def test_circle_trajectory_tracking(params, frames):
    f = Flight(params, frames).airborne()
    u = f.u
    p0 = u.estimate()['position']
    r, v, dt = 4.0, 1.5, 0.1
    w = v / r
    n = int(2 * math.pi / w / dt) + 1
    centre = p0 - (r, 0.0, 0.0)
    pts = [(centre + (r * math.cos(w * k * dt), r * math.sin(w * k * dt), 0.0), w * k * dt + math.pi / 2)
           for k in range(n)]
    ok, msg = u.set_trajectory(dt, pts)
    assert ok, msg
    t0 = f.t
    errs = []

    def cb(uu):
        s = min((f.t - t0) / dt, n - 1)
        k = min(int(s), n - 2)
        ref = pts[k][0] + (s - k) * (pts[k + 1][0] - pts[k][0])
        errs.append(np.linalg.norm(uu.truth.position - ref))
    f.run((n - 1) * dt + 4.0, cb=cb)
    errs = np.array(errs)
    steady = errs[int(4.0 / DT):int(((n - 1) * dt - 2.0) / DT)]     # after the start-up transient
    assert steady.max() < 0.1
    assert errs[int(((n - 1) * dt) / DT):].max() < 0.5              # braked before the end: lags the clock
    assert np.linalg.norm(u.truth.position - pts[-1][0]) < 0.03
    # heading followed the tangent
    assert abs(math.remainder(math.atan2(u.truth.rotation[1, 0], u.truth.rotation[0, 0])
                              - pts[-1][1], 2 * math.pi)) < 0.05


def test_line_trajectory_tracking(params, frames):
    f = Flight(params, frames).airborne()
    u = f.u
    p0 = u.estimate()['position']
    dt, v = 0.05, 1.0
    direction = np.array([0.6, 0.8, 0.0])
    # accelerate smoothly over the first metre, then 1 m/s
    s = [0.0]
    while s[-1] < 8.0:
        s.append(s[-1] + dt * min(v, 0.2 + len(s) * dt * 0.8))
    pts = [(p0 + direction * si, 0.0) for si in s]
    assert u.set_trajectory(dt, pts)[0]
    t0 = f.t
    errs = []

    def cb(uu):
        s = min((f.t - t0) / dt, len(pts) - 1)
        k = min(int(s), len(pts) - 2)
        ref = pts[k][0] + (s - k) * (pts[k + 1][0] - pts[k][0])
        errs.append(np.linalg.norm(uu.truth.position - ref))
    f.run(len(pts) * dt + 3.0, cb=cb)
    n_end = int(((len(pts) - 1) * dt - 1.0) / DT)
    assert max(errs[:n_end]) < 0.1     # incl. the start
    assert max(errs) < 0.25            # the 1 m/s -> 0 stop at the last sample: braked early
    assert errs[-1] < 0.03


def test_mass_estimate_rises_with_a_carried_brick(params, frames):
    f = Flight(params, frames).airborne()
    u = f.u
    assert u.mass_estimate() == pytest.approx(u.nominal_mass, abs=0.02)
    z0 = u.truth.position[2]
    brick = Interaction(force=np.array([0.0, 0.0, -9.81]), extra_mass=1.0)   # a 1 kg RED brick
    zs, cb = record(u, lambda uu: uu.truth.position[2])
    f.run(3.0, brick, cb=cb)
    assert u.mass_estimate() == pytest.approx(4.5, abs=0.1)          # within a few seconds
    f.run(5.0, brick, cb=cb)
    assert u.mass_estimate() == pytest.approx(4.5, abs=0.02)
    assert z0 - min(zs) < 0.3                                         # the UAV sags, then recovers
    assert abs(u.truth.position[2] - z0) < 0.02


def test_mass_estimate_drops_when_weight_goes_to_a_support(params, frames):
    f = Flight(params, frames).airborne()
    u = f.u
    push = Interaction(force=np.array([0.0, 0.0, 15.0]), contact=True)
    f.run(2.0, push)
    assert u.mass_estimate() < u.nominal_mass - 1.0
    f.run(4.0, push)
    assert u.mass_estimate() == pytest.approx(u.nominal_mass - 15.0 / 9.81, abs=0.05)


def test_tilt_error_grows_with_an_off_centre_torque(params, frames):
    f = Flight(params, frames).airborne()
    u = f.u
    base, cb = record(u, lambda uu: uu.control_error()[1])
    f.run(1.0, cb=cb)
    assert max(base) < 0.01
    # 1 kg brick grasped 0.1 m off its centre: 1 N m about body x
    off = Interaction(force=np.array([0.0, 0.0, -9.81]), torque=np.array([0.98, 0.0, 0.0]), extra_mass=1.0)
    tilt, cb = record(u, lambda uu: (uu.control_error()[1], math.acos(uu.truth.rotation[2, 2])))
    f.run(4.0, off, cb=cb)
    tilt = np.array(tilt)
    assert tilt[:, 0].max() > 0.05          # the attitude error really grows
    assert tilt[:, 1].max() > 0.05          # and the UAV really tilts
    assert tilt[-1, 0] < 0.03               # the PixHawk rate integrator takes it back
    assert u.diagnostics()['state'] == 'FLYING'


def test_torque_beyond_authority_tumbles_the_uav(params, frames):
    f = Flight(params, frames).airborne()
    u = f.u
    errs, cb = record(u, lambda uu: uu.control_error()[1])
    f.run(1.0, Interaction(torque=np.array([12.0, 0.0, 0.0])), cb=cb)
    assert max(errs) > 0.5
    assert u.diagnostics()['state'] == 'CRASHED'
    assert 'tilt' in u.diagnostics()['crash_reason']


def test_heading_turns_the_short_way_across_pi(params, frames):
    f = Flight(params, frames, start=(0.0, 0.0, 3.0)).airborne()
    u = f.u
    assert u.goto(u.estimate()['position'], -3.0)[0]
    hs, cb = record(u, lambda uu: math.atan2(uu.truth.rotation[1, 0], uu.truth.rotation[0, 0]))
    f.run(6.0, cb=cb)
    assert min(abs(h) for h in hs) > 2.9            # never swung through 0
    assert abs(math.remainder(hs[-1] + 3.0, 2 * math.pi)) < 0.02
    assert abs(u.control_error()[2]) < 0.02


def test_flies_on_the_estimate_not_the_truth(params, frames):
    f = Flight(params, frames, quiet=False, seed=7).airborne()
    u = f.u
    goal = u.estimate()['position'] + (2.0, 1.0, 0.0)
    assert u.goto(goal, 0.0)[0]
    f.run(8.0)
    est = u.estimate()
    # the estimate reaches the goal; the truth is off by the estimation error (the GPS drift)
    assert np.linalg.norm(est['position'] - goal) < 0.15
    expected_truth = goal - est['frame_offset']['translation']
    assert np.linalg.norm(u.truth.position - expected_truth) < 0.15
    assert np.linalg.norm(est['frame_offset']['translation'][:2]) > 0.05   # there is a drift


def test_control_error_is_small_in_hover(params, frames):
    f = Flight(params, frames).airborne()
    pos, tilt, heading = f.u.control_error()
    assert pos.shape == (3,) and np.linalg.norm(pos) < 0.02
    assert tilt < 0.01 and abs(heading) < 0.01
