"""Wall part of the topological mapper (paper Sec. 5.5) on constructed wall hypotheses: each
step, the numbering rule, and clear failures instead of a wrong W."""
import math

import numpy as np
import pytest

from wall_building.arena.geometry import wrap_angle
from wall_building.arena.w_shape import WSegment, canonical_w
from wall_building.mapping import WALL, MapObject, MappingError, load_mapping_params, with_changes
from wall_building.mapping.kalman import axial_diff
from wall_building.mapping.walls_topology import (WallDiagnostics, chain_w, cluster_walls,
                                                  intersections, map_walls, Intersection)

PARAMS = load_mapping_params()
P = PARAMS.walls


def piece(seg, a, b, corrections=5, lateral=0.0, dh=0.0, z=1.7, flip=False):
    """Wall hypothesis covering the fraction [a, b] of a segment (from its start), shifted lateral
    [m] to its left and turned by dh [rad]; flip reverses the heading (detections are mod pi)."""
    u = np.array([math.cos(seg.heading), math.sin(seg.heading)])
    n = np.array([-u[1], u[0]])
    c = seg.start + 0.5 * (a + b) * seg.length * u + lateral * n
    h = seg.heading + dh + (math.pi if flip else 0.0)
    return MapObject(0, WALL, np.array([c[0], c[1], z]), h, (b - a) * seg.length, corrections)


def w_objects(segs, rng, pieces=((0.0, 0.5), (0.3, 0.8), (0.5, 1.0), (0.1, 0.9)), skip=(),
              lateral=0.05, heading=0.01):
    out = []
    for i, s in enumerate(segs):
        if i in skip:
            continue
        for a, b in pieces:
            out.append(piece(s, a, b, int(rng.integers(1, 12)), rng.normal(0, lateral),
                             rng.normal(0, heading), flip=bool(rng.random() < 0.5)))
    rng.shuffle(out)
    return out


def random_w(rng):
    return canonical_w(rng.uniform(10, 30, 2), rng.uniform(-math.pi, math.pi))


def assert_matches(mapped, truth, pos=0.15, ang=math.radians(2)):
    for m, t in zip(mapped, truth):
        assert np.hypot(*(m.center - t.center)) < pos, (m, t)
        assert abs(wrap_angle(m.heading - t.heading)) < ang, (m, t)
        assert abs(m.length - t.length) < 2 * pos


def test_end_channels_are_4_m_from_their_intersection():
    """Inner channels measured 4.3 m long between their intersections (evaluate_mapping seed 5:
    3.75-3.85 m): the end channels, with one intersection each, keep the known 4 m (Sec. 1.2)
    instead of the inner channels' length, which put seed 5's channel 0 0.1 m further off."""
    rng = np.random.default_rng(3)
    st = canonical_w((20.0, 20.0), 0.4, length=4.3)
    truth = []
    for k, s in enumerate(st):
        u = np.array([math.cos(s.heading), math.sin(s.heading)])
        if k == 0:
            truth.append(WSegment(s.end - 2.0 * u, s.heading, 4.0))
        elif k == 3:
            truth.append(WSegment(s.start + 2.0 * u, s.heading, 4.0))
        else:
            truth.append(s)
    objs = w_objects(truth, rng, lateral=0.0, heading=0.0)
    mapped = map_walls(objs, P)
    assert [round(m.length, 2) for m in mapped] == [4.0, 4.3, 4.3, 4.0]
    for m, t in zip(mapped, truth):
        assert np.hypot(*(m.center - t.center)) < 0.03, (m, t)


def test_a_channel_seen_once_is_used_only_if_the_w_holds():
    """evaluate_mapping seeds 4 and 7: one channel's only hypothesis has no correction (seen in a
    single frame; Sec. 5.5 drops those).  The retry with fallback_min_corrections keeps it because
    the W checks pass, with a warning; a stray uncorrected wall that makes no W changes nothing."""
    rng = np.random.default_rng(4)
    segs = canonical_w((15.0, 25.0), -0.7)
    objs = w_objects(segs, rng, skip=(2,))
    objs.append(piece(segs[2], 0.1, 0.6, corrections=0, lateral=0.05))
    diag = WallDiagnostics()
    assert_matches(map_walls(objs, P, diag), segs, pos=0.3)
    assert any('only 3 wall clusters found' in w and 'the W checks pass' in w for w in diag.warnings)
    stray = w_objects(segs, rng, skip=(2,))
    far = WSegment(segs[2].center + [15.0, 0.0], segs[2].heading + 0.3, 4.0)
    stray.append(piece(far, 0.0, 1.0, corrections=0))
    with pytest.raises(MappingError, match='only 3 wall clusters found'):
        map_walls(stray, P)
    off = with_changes(PARAMS, walls={'fallback_min_corrections': 1}).walls     # = min: disabled
    with pytest.raises(MappingError, match='only 3 wall clusters found'):
        map_walls(objs, off)


def test_cluster_walls_groups_pieces_and_separates_channels():
    segs = canonical_w((0.0, 0.0), 0.3)
    objs = w_objects(segs, np.random.default_rng(0))
    clusters = cluster_walls(objs, P.cluster_distance, P.cluster_heading)
    assert len(clusters) == 4
    for c in clusters:
        truth = min(segs, key=lambda s: np.hypot(*(s.center - c.center)))
        assert all(np.hypot(*(objs[k].position[:2] - truth.center)) < 2.5 for k in c.members)
        assert axial_diff(c.heading, truth.heading) < 0.05
    # parallel channels 0 and 2 are 5.7 m apart: separate; 3 m / 0.5 rad limits are inclusive
    a = MapObject(0, WALL, np.array([0.0, 0.0, 1.7]), 0.0, 2.0, 3)
    b = MapObject(1, WALL, np.array([3.0, 0.0, 1.7]), 0.49, 2.0, 1)
    assert len(cluster_walls([a, b], 3.0, 0.5)) == 1
    assert len(cluster_walls([a, b], 2.9, 0.5)) == 2


def test_intersections_limits():
    segs = canonical_w((0.0, 0.0), 0.0)
    clusters = cluster_walls(w_objects(segs, np.random.default_rng(1), pieces=((0, 1),),
                                       lateral=0, heading=0), 3.0, 0.5)
    edges = intersections(clusters, P.intersection_max_distance, P.intersection_min_angle)
    pairs = {frozenset((e.i, e.j)) for e in edges}
    assert len(pairs) in (3, 4)          # the 0-3 intersection lies at ~6.0 m: at the limit
    assert all(e.cost == pytest.approx(4.0, abs=1e-6) for e in edges if e.cost < 8)
    assert intersections(clusters, 1.9, 0.7) == []
    assert intersections(clusters, 6.0, 1.6) == []             # 90 deg < 1.6 rad


def test_chain_w_removes_costliest_intersection_of_a_cycle():
    pts = np.zeros(2)
    edges = [Intersection(0, 1, pts, 4.0), Intersection(1, 2, pts, 4.0), Intersection(2, 3, pts, 4.1),
             Intersection(0, 3, pts, 12.0)]
    removed = []
    chain = chain_w(4, edges, removed)
    assert [e.cost for e in removed] == [12.0]
    assert chain in ([0, 1, 2, 3], [3, 2, 1, 0])
    # a branch: 1 touches 0, 2 and 3; the chain cannot hold all four
    with pytest.raises(MappingError, match='W chain broken'):
        chain_w(4, [Intersection(0, 1, pts, 4.0), Intersection(1, 2, pts, 4.0), Intersection(1, 3, pts, 4.0)])
    with pytest.raises(MappingError, match=r'cluster\(s\) \[3\] have no intersection'):
        chain_w(4, [Intersection(0, 1, pts, 4.0), Intersection(1, 2, pts, 4.0)])


def test_map_walls_numbering_matches_the_arena_rule_for_any_pose_and_order():
    rng = np.random.default_rng(2)
    for trial in range(40):
        truth = random_w(rng)
        mapped = map_walls(w_objects(truth, rng), P)
        assert [c.index for c in mapped] == [0, 1, 2, 3]
        assert_matches(mapped, truth)


def test_partial_end_channels_and_noisy_pieces_still_give_4_m_channels():
    rng = np.random.default_rng(3)
    truth = random_w(rng)
    objs = w_objects(truth, rng, pieces=((0.0, 0.4), (0.2, 0.6)), lateral=0.1, heading=0.02)
    mapped = map_walls(objs, P)
    assert_matches(mapped, truth, pos=0.4, ang=math.radians(4))


def test_one_channel_without_detections_fails_clearly():
    rng = np.random.default_rng(4)
    truth = random_w(rng)
    for skip in range(4):
        with pytest.raises(MappingError, match='only 3 wall clusters found'):
            map_walls(w_objects(truth, rng, skip=(skip,)), P)


def test_three_channels_and_isolated_clusters_fail_clearly():
    """A channel missing plus two strong isolated false walls: five clusters, three intersecting
    (seen in the simulator with noisy wall detections) -> a clear failure, not an IndexError."""
    rng = np.random.default_rng(8)
    truth = random_w(rng)
    objs = w_objects(truth, rng, skip=(3,))
    mid = np.mean([s.center for s in truth], axis=0)
    ax = (truth[3].center - truth[0].center) / np.linalg.norm(truth[3].center - truth[0].center)
    for off in (7.5, -7.5):
        c = mid + off * np.array([-ax[1], ax[0]])
        objs += [MapObject(0, WALL, np.array([c[0], c[1], 1.7]), math.atan2(ax[1], ax[0]), 3.0, 20)
                 for _ in range(3)]
    with pytest.raises(MappingError, match='only 3 of 5 wall clusters intersect another one'):
        map_walls(objs, P)


def test_uncorrected_hypotheses_and_far_outliers_are_ignored():
    rng = np.random.default_rng(5)
    truth = random_w(rng)
    objs = w_objects(truth, rng)
    c = truth[1].center
    objs += [MapObject(0, WALL, np.array([c[0] + 3, c[1] - 3, 1.7]), 0.3, 2.0, 0) for _ in range(30)]
    objs += [MapObject(0, WALL, np.array([c[0] + 25, c[1], 1.7]), h, 3.0, 20) for h in (0.0, 1.57)]
    diag = WallDiagnostics()
    mapped = map_walls(objs, P, diag)
    assert_matches(mapped, truth)
    assert len(diag.used) == 16                # 30 uncorrected and 2 outliers > 10 m gone


def test_weak_extra_cluster_dropped_strong_one_is_ambiguous():
    rng = np.random.default_rng(6)
    truth = random_w(rng)
    objs = w_objects(truth, rng)
    # a false wall crossing channel 1 at 60 deg (parallel to no channel: a cluster of its own)
    s = truth[1]
    ctr = s.center + 1.5 * np.array([-math.sin(s.heading), math.cos(s.heading)])
    fake = MapObject(0, WALL, np.array([ctr[0], ctr[1], 1.7]), s.heading + math.pi / 3, 2.0, 1)
    diag = WallDiagnostics()
    assert_matches(map_walls(objs + [fake], P, diag), truth)
    assert any('weak wall cluster' in w for w in diag.warnings)
    strong = [MapObject(0, WALL, fake.position, fake.heading, 2.0, 40) for _ in range(3)]
    with pytest.raises(MappingError, match='W chain ambiguous'):
        map_walls(objs + strong, P)


def test_not_a_w_fails_clearly():
    rng = np.random.default_rng(7)
    # a square of four 4 m walls: chained, but every turn goes the same way
    sq = [type(s)(np.array(c, float), h, 4.0) for s, (c, h) in
          zip(canonical_w((0, 0), 0.0), [((2, 0), 0.0), ((4, 2), math.pi / 2), ((2, 4), math.pi),
                                         ((0, 2), -math.pi / 2)])]
    with pytest.raises(MappingError, match='mapped W invalid|W chain|wrong side for a W'):
        map_walls(w_objects(sq, rng), P)
    # a zigzag of 4 walls whose inner channels are 6 m long
    long_w = canonical_w((0, 0), 0.0, length=6.0)
    with pytest.raises(MappingError, match=r'spans 6\.\d+ m between its intersections'):
        map_walls(w_objects(long_w, rng), P)


def test_shadow_of_the_wall_on_both_sides_is_averaged_out():
    """Wall detections projected to the ground move away from the UAV (Sec. 8.1): with passes on
    both sides of the wall they form two parallel groups up to 0.6 m off; the map stays centred."""
    rng = np.random.default_rng(8)
    truth = random_w(rng)
    objs = []
    for side in (-0.6, 0.6):
        for _ in range(2):
            objs += w_objects(truth, rng, pieces=((0.0, 0.6), (0.4, 1.0)), lateral=0.05)
        for o in objs[-16:]:
            o.position[:2] += side * np.array([-math.sin(o.heading), math.cos(o.heading)]) * \
                np.sign(math.cos(o.heading - truth[0].heading) + 1e-9)
    assert_matches(map_walls(objs, P), truth, pos=0.35, ang=math.radians(4))
