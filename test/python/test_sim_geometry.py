"""Geometry of the simulator's environment: boxes, rays, penetration, footprints, broad phase."""
import math

import pytest

from wall_building.sim import geometry as G


def box(center=(0.0, 0.0, 0.5), heading=0.0, size=(2.0, 1.0, 1.0), roll=0.0, name='b'):
    return G.Box(name, 'test', center, heading, size, roll=roll)


def test_box_bounds_follow_heading():
    b = box(heading=math.pi / 2)          # length now along y
    assert b.xmin == pytest.approx(-0.5) and b.xmax == pytest.approx(0.5)
    assert b.ymin == pytest.approx(-1.0) and b.ymax == pytest.approx(1.0)
    assert b.zmin == pytest.approx(0.0) and b.zmax == pytest.approx(1.0)
    b.set_pose((3.0, 0.0, 1.0), 0.0)
    assert (b.xmin, b.xmax, b.zmin) == pytest.approx((2.0, 4.0, 0.5))


def test_ray_hits_and_misses_axis_aligned():
    b = box()
    assert G.ray_box(b, 0.0, 0.0, 5.0, 0.0, 0.0, -1.0) == pytest.approx(4.0)
    assert G.ray_box(b, 1.5, 0.0, 5.0, 0.0, 0.0, -1.0) == math.inf         # beside it
    assert G.ray_box(b, 0.0, 0.0, 5.0, 0.0, 0.0, 1.0) == math.inf          # pointing away
    assert G.ray_box(b, -5.0, 0.0, 0.5, 1.0, 0.0, 0.0) == pytest.approx(4.0)
    assert G.ray_box(b, 0.0, 0.0, 5.0, 0.0, 0.0, -1.0, max_range=3.0) == math.inf
    assert G.ray_box(b, 0.0, 0.0, 0.5, 1.0, 0.0, 0.0) == 0.0               # starts inside


def test_ray_rotated_box():
    b = box(heading=math.radians(45.0))
    # at x = 0.9, y = 0 the unrotated box would be hit; the rotated one (half width 0.5 across
    # the 45 deg axis) is: distance of (0.9, 0) from the axis = 0.9 sin 45 = 0.64 > 0.5 -> miss
    assert G.ray_box(b, 0.9, 0.0, 5.0, 0.0, 0.0, -1.0) == math.inf
    # on the axis at 0.9 m along it -> hit
    assert G.ray_box(b, 0.9 / math.sqrt(2), 0.9 / math.sqrt(2), 5.0, 0.0, 0.0, -1.0) == \
        pytest.approx(4.0)
    # horizontal ray along +x at y = 0 enters where |along| <= 1 and |across| <= 0.5
    d = G.ray_box(b, -5.0, 0.0, 0.5, 1.0, 0.0, 0.0)
    assert d == pytest.approx(5.0 - 0.5 * math.sqrt(2), abs=1e-9)


def test_ray_rolled_box_is_a_slope():
    # a thin plate rolled by 45 deg about its length (x) axis: its surface rises with y
    b = box(center=(0.0, 0.0, 0.0), size=(2.0, 1.0, 0.01), roll=math.radians(45.0))
    d1 = G.ray_box(b, 0.0, 0.2, 5.0, 0.0, 0.0, -1.0)
    d2 = G.ray_box(b, 0.0, -0.2, 5.0, 0.0, 0.0, -1.0)
    assert 5.0 - d1 == pytest.approx(0.2, abs=0.01)
    assert 5.0 - d2 == pytest.approx(-0.2, abs=0.01)


def test_ray_obb_matches_ray_box_and_tilts():
    b = box(heading=0.3)
    axes = ((b.c, b.s, 0.0), (-b.s, b.c, 0.0), (0.0, 0.0, 1.0))
    for o, d in (((0.2, 0.1, 5.0), (0.0, 0.0, -1.0)), ((-4.0, 0.3, 0.4), (1.0, 0.0, 0.0))):
        assert G.ray_obb(b.center, axes, (b.hx, b.hy, b.hz), *o, *d) == \
            pytest.approx(G.ray_box(b, *o, *d))
    # tilted by 90 deg about x: the 1 m high box becomes 1 m along y and 1 m high... use a flat
    # plate 2 x 1 x 0.1 pitched 90 deg: a vertical ray at x = 0.5 now misses it
    axes = ((0.0, 0.0, 1.0), (0.0, 1.0, 0.0), (-1.0, 0.0, 0.0))
    assert G.ray_obb((0.0, 0.0, 0.0), axes, (1.0, 0.5, 0.05), 0.5, 0.0, 5.0, 0.0, 0.0, -1.0) == \
        math.inf
    assert G.ray_obb((0.0, 0.0, 0.0), axes, (1.0, 0.5, 0.05), 0.0, 0.0, 5.0, 0.0, 0.0, -1.0) == \
        pytest.approx(4.0)


def test_ray_ground_and_sphere():
    assert G.ray_ground(2.0, -1.0) == pytest.approx(2.0)
    assert G.ray_ground(2.0, -0.5) == pytest.approx(4.0)
    assert G.ray_ground(2.0, 0.1) == math.inf
    assert G.ray_sphere(0, 0, 0, 1.0, 0, 0, 5.0, 0, 0, -1.0) == pytest.approx(4.0)
    assert G.ray_sphere(0, 0, 0, 1.0, 2.0, 0, 5.0, 0, 0, -1.0) == math.inf


def test_penetration_depth_and_normal():
    b = box()                                   # top at z = 1
    d, nx, ny, nz = G.penetration(b, 0.2, 0.1, 0.97)
    assert d == pytest.approx(0.03) and (nx, ny, nz) == (0.0, 0.0, 1.0)
    d, nx, ny, nz = G.penetration(b, 0.98, 0.0, 0.5)
    assert d == pytest.approx(0.02) and (nx, ny, nz) == pytest.approx((1.0, 0.0, 0.0))
    d, nx, ny, nz = G.penetration(b, 0.0, -0.49, 0.5)
    assert d == pytest.approx(0.01) and (nx, ny, nz) == pytest.approx((0.0, -1.0, 0.0))
    assert G.penetration(b, 0.0, 0.0, 1.01) is None
    assert G.penetration(b, 1.01, 0.0, 0.5) is None


def test_penetration_rotated_box_normal_is_rotated():
    b = box(heading=math.pi / 2)               # length along y; +x face is a former +y face
    d, nx, ny, nz = G.penetration(b, 0.48, 0.0, 0.5)
    assert d == pytest.approx(0.02)
    assert (nx, ny, nz) == pytest.approx((1.0, 0.0, 0.0), abs=1e-12)


def test_footprint_overlap_and_mtv():
    a = box(size=(1.0, 1.0, 1.0))
    b = box(center=(0.9, 0.0, 0.5), size=(1.0, 1.0, 1.0))
    mx, my = G.footprint_mtv(a, b)
    assert (mx, my) == pytest.approx((-0.1, 0.0))
    assert G.footprints_overlap(a, b)
    b.set_pose((1.1, 0.0, 0.5), 0.0)
    assert G.footprint_mtv(a, b) is None
    b.set_pose((1.1, 0.0, 0.5), math.radians(45.0))   # rotated: its corner reaches x = 0.39
    assert G.footprints_overlap(a, b)
    assert 0.0 < G.footprint_overlap_area(a, b) < 0.05
    b.set_pose((0.0, 0.0, 0.5), 0.0)
    assert G.footprint_overlap_area(a, b) == pytest.approx(1.0)


def test_point_in_convex_polygon():
    e = G.convex_edges([(0, 0), (0, 10), (10, 10), (10, 0)])      # clockwise is accepted too
    assert G.point_in_convex(5, 5, e)
    assert not G.point_in_convex(11, 5, e)


def test_quaternions():
    q = G.quat_from_yaw(math.pi / 2)
    assert q == pytest.approx((0.0, 0.0, math.sqrt(0.5), math.sqrt(0.5)))
    r = [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]
    assert G.quat_from_matrix(r) == pytest.approx(q)
    assert G.yaw_of(r) == pytest.approx(math.pi / 2)


def test_grid_lists_items_within_margin_and_tracks_top():
    g = G.Grid(cell=2.0, margin=1.0)
    a = box(center=(0.5, 0.5, 0.5), size=(0.4, 0.4, 1.0), name='a')
    tall = box(center=(10.5, 0.5, 2.0), size=(0.4, 0.4, 4.0), name='tall')
    g.insert(a)
    g.insert(tall)
    assert a in g.at(0.1, 0.1) and tall not in g.at(0.1, 0.1)
    assert a in g.at(-1.0, 0.1)                     # 1.3 m away but within the margin's cells
    assert g.top_at(0.1, 0.1) == pytest.approx(1.0)
    assert g.top_at(50.0, 50.0) == -math.inf
    assert g.max_top(-1.0, 11.0, 0.0, 1.0) == pytest.approx(4.0)
    got = g.query(-1.0, 11.0, 0.0, 1.0)
    assert sorted(i.name for i in got) == ['a', 'tall']
    g.remove(tall)
    assert g.max_top(-1.0, 11.0, 0.0, 1.0) == pytest.approx(1.0)
    assert [i.name for i in g.along_ray(-5.0, 0.5, 1.0, 0.0, 20.0)] == ['a']
    assert list(g.along_ray(-5.0, 30.0, 1.0, 0.0, 20.0)) == []
