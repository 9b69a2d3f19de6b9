"""Scan planner (paper Sec. 5.1): coverage, turn radius, margin, speed profile, trajectory."""
import math
import os

import numpy as np
import pytest

from wall_building.arena import generate_arena, load_arena, parse_arena
from wall_building.arena.geometry import inside_depth
from wall_building.planning import ScanParams, coverage, load_planning_config, plan_scan, shrink_convex

ROOT = os.path.join(os.path.dirname(__file__), '..', '..')
DEFAULT = os.path.join(ROOT, 'config', 'arenas', 'default.yaml')
HEXAGON = np.array([[0, 10], [15, 0], [35, 0], [45, 15], [35, 40], [10, 40]], float)


@pytest.fixture(scope='module')
def arena():
    return load_arena(DEFAULT)


@pytest.fixture(scope='module')
def plan(arena):
    scan, _, _ = load_planning_config(os.path.join(ROOT, 'config', 'planning.yaml'))
    return plan_scan(arena.border, scan, start=arena.uav_start[0][:2])


def circumradius(a, b, c):
    ab, bc, ca = np.linalg.norm(b - a), np.linalg.norm(c - b), np.linalg.norm(a - c)
    cross = abs((b - a)[0] * (c - a)[1] - (b - a)[1] * (c - a)[0])
    return math.inf if cross < 1e-12 else ab * bc * ca / (2.0 * cross)


def test_config_is_the_paper(plan):
    p = plan.params
    assert (p.altitude, p.v_turn, p.a_max, p.v_scan, p.dt) == (4.5, 1.5, 2.0, 3.0, 0.2)
    assert p.turn_radius == pytest.approx(1.125)
    assert math.degrees(p.fov_across) == pytest.approx(87.0)
    along, across = p.footprint()          # at the 1.7 m wall top, from 2.8 m above it
    assert across == pytest.approx(2 * 2.8 * math.tan(math.radians(43.5)))
    assert p.swath == pytest.approx(across * (1 - p.overlap))


def test_every_point_of_the_arena_is_seen(plan, arena):
    frac, miss = coverage(plan, plan.coverage_polygon, resolution=0.2)   # wall-top plane
    assert frac == 1.0, 'uncovered at the wall top: %s' % miss[:5]
    frac, miss = coverage(plan, arena.border, z=0.0, resolution=0.2)     # ground, up to the net
    assert frac == 1.0, 'uncovered on the ground: %s' % miss[:5]
    # every structure of the arena lies in the checked region
    for ch in arena.channels:
        assert inside_depth(plan.coverage_polygon, ch.footprint()).min() > 0.0


def test_coverage_check_finds_gaps(plan):
    """The checker is not vacuous: the same path seen from closer (smaller footprint) has gaps,
    and so has the path without its last lane."""
    frac, miss = coverage(plan, plan.coverage_polygon, z=3.6)
    assert frac < 0.95 and len(miss) > 100
    cut = plan.s < plan.s[-1] - 50.0
    short = type(plan)(**{**plan.__dict__, 'points': plan.points[cut]})
    assert coverage(short, plan.coverage_polygon)[0] < 0.99


def test_path_inside_the_margin(plan, arena):
    m = plan.params.safety_margin
    assert inside_depth(arena.border, plan.points).min() >= m - 1e-6
    _, xyz, _ = plan.sample()
    assert inside_depth(arena.border, xyz[:, :2]).min() >= m - 1e-6
    # and it uses the room: the turns touch the margin
    assert inside_depth(arena.border, plan.points).min() <= m + 1e-3


def test_turn_radius(plan):
    rho = plan.params.turn_radius
    arcs = [p for p in plan.primitives if p[0] == 'arc']
    assert len(arcs) >= 2 * (plan.lanes - 1)
    assert all(r == pytest.approx(rho) for _, _, r, _, _ in arcs)
    # the sampled trajectory itself never bends tighter than rho
    _, xyz, _ = plan.sample()
    xy = xyz[:, :2]
    moving = np.hypot(*np.diff(xy, axis=0).T) > 1e-3
    idx = [i for i in range(1, len(xy) - 1) if moving[i - 1] and moving[i]]
    radii = [circumradius(xy[i - 1], xy[i], xy[i + 1]) for i in idx]
    # (points interpolated between dense path samples sit on chords: 0.5 % tolerance)
    assert min(radii) >= rho * (1 - 5e-3)
    assert min(radii) <= rho * 1.01             # the turns are really of radius rho


def test_speed_profile(plan):
    p = plan.params
    assert plan.v.max() == pytest.approx(p.v_scan)
    assert plan.v[0] == 0.0 and plan.v[-1] == 0.0
    ds = np.diff(plan.s)
    acc = np.diff(plan.v ** 2) / (2 * ds)
    assert np.abs(acc).max() <= p.a_max + 1e-9
    # on the arcs the speed is v_t: lateral acceleration v^2 / rho = a_max
    on_arc = np.zeros(len(plan.points), bool)
    for _, c, r, _, _ in (q for q in plan.primitives if q[0] == 'arc'):
        on_arc |= np.abs(np.hypot(*(plan.points - c).T) - r) < 1e-6
    assert on_arc.sum() > 100
    assert (plan.v[on_arc] ** 2 / p.turn_radius).max() <= p.a_max + 1e-6
    # from the sampled trajectory (finite differences at dt)
    tt, xyz, hh = plan.sample()
    assert np.allclose(np.diff(tt)[:-1], p.dt)
    v = np.hypot(*np.diff(xyz[:, :2], axis=0).T) / np.diff(tt)
    assert v.max() <= p.v_scan + 1e-6
    assert np.all(xyz[:, 2] == p.altitude) and np.all(hh == plan.body_heading)
    assert np.hypot(*(xyz[-1, :2] - plan.points[-1])) < 1e-9


def test_figures_against_the_lower_bound(plan):
    s = plan.summary()
    assert s['length_m'] >= s['lower_bound_length_m']
    assert s['duration_s'] >= s['lower_bound_duration_s']
    assert s['duration_ratio'] < 1.25            # default arena: ~1.14
    assert plan.lanes == 9


def test_start_variant_closest(arena):
    start = np.array(arena.uav_start[0][:2])
    best = plan_scan(arena.border, start=start)
    for corner in ((0, 0), (40, 0), (0, 50), (40, 50)):
        other = plan_scan(arena.border, start=corner)
        assert np.hypot(*(best.points[0] - start)) <= np.hypot(*(other.points[0] - start)) + 1e-9
        assert other.duration == pytest.approx(best.duration, rel=1e-3)


@pytest.mark.parametrize('seed', [1, 2, 3])
def test_generated_arenas(seed):
    a, problems = parse_arena(generate_arena(seed))
    assert not problems
    p = plan_scan(a.border, start=a.uav_start[0][:2])
    assert coverage(p, p.coverage_polygon)[0] == 1.0
    assert inside_depth(a.border, p.points).min() >= p.params.safety_margin - 1e-6


def test_non_rectangular_border():
    """A slanted border: the margin and the turn radius still hold; the corners next to slanted
    edges may keep small gaps (reported by coverage)."""
    p = plan_scan(HEXAGON)
    assert inside_depth(HEXAGON, p.points).min() >= p.params.safety_margin - 1e-6
    assert all(q[2] == pytest.approx(p.params.turn_radius) for q in p.primitives if q[0] == 'arc')
    assert coverage(p, p.coverage_polygon)[0] > 0.98
    assert coverage(p, HEXAGON, z=0.0)[0] > 0.99


def test_shrink_convex():
    sq = np.array([[0, 0], [10, 0], [10, 10], [0, 10]], float)
    s = shrink_convex(sq, 2.0)
    assert sorted(map(tuple, np.round(s, 9))) == [(2, 2), (2, 8), (8, 2), (8, 8)]
    assert len(shrink_convex(sq, 6.0)) == 0


def _rpy(r, p, y):
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return (np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]]) @ np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
            @ np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]]))


def test_the_depth_cameras_wide_axis_lies_across_the_lanes(plan):
    """The scanning UAV's heading (body_yaw from the lanes) puts the D435's image x axis (its
    87 deg one, cameras.yaml) across the lanes whatever the mount (uav_frames.yaml)."""
    import yaml
    with open(os.path.join(ROOT, 'config', 'uav_frames.yaml')) as f:
        mount = yaml.safe_load(f)['frames']['rgbd']['rpy']
    x_body = _rpy(*mount)[:, 0]
    yaw = plan.body_heading + math.atan2(x_body[1], x_body[0])       # image x in the world
    lane = plan.heading
    assert abs(math.cos(yaw - lane)) < math.sin(math.radians(5.0))
    assert abs(math.degrees(plan.params.body_yaw)) == pytest.approx(90.0)
    _, _, hh = plan.sample()
    assert np.allclose(hh, plan.body_heading)
    assert abs(math.cos(plan.body_heading - plan.heading)) < 1e-9     # sideways along the lanes


def test_parameter_validation():
    with pytest.raises(ValueError, match='overlap'):
        ScanParams(overlap=1.0)
    with pytest.raises(ValueError, match='altitude'):
        ScanParams(altitude=1.5)
    with pytest.raises(ValueError, match='unknown scan parameter'):
        ScanParams.from_dict({'altitud': 4.5})
    assert ScanParams.from_dict({'fov_across_deg': 90}).fov_across == pytest.approx(math.pi / 2)
    with pytest.raises(ValueError, match='too small'):
        plan_scan([[0, 0], [5, 0], [5, 5], [0, 5]])
