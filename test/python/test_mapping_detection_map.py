"""The detection map (paper Sec. 5.4): preconditions, association, correction counts, merging,
closest brick, and the type values shared with the messages."""
import math

import numpy as np
import pytest

from wall_building.mapping import (BRICK_BLUE, BRICK_GREEN, BRICK_RED, WALL, Detection, DetectionMap,
                                   load_mapping_params, with_changes)
from wall_building.mapping.kalman import axial_diff

PARAMS = load_mapping_params()
BORDER = [[0, 0], [40, 0], [40, 50], [0, 50]]
D = math.radians


def dmap(**changes):
    p = with_changes(PARAMS, detection_map=changes) if changes else PARAMS
    return DetectionMap(p.detection_map, BORDER)


def brick(x, y, typ=BRICK_RED, h=0.0, t=0.0, z=0.1, w=1.0):
    return Detection(typ, np.array([x, y, z]), h, 0.0, w, 0, t)


def wall(x, y, h, length, z=1.7, t=0.0):
    return Detection(WALL, np.array([x, y, z]), h, length, 1.0, 1, t)


# --- preconditions ---------------------------------------------------------------------------

def test_other_uav_target_radius_and_timeout():
    m = dmap()
    m.set_other_target('uav2', [10.0, 10.0], stamp=0.0)
    r = m.add([brick(14.9, 10.0, t=1.0), brick(15.1, 10.0, t=1.0)])
    assert r.rejected == {'near other UAV target': 1} and r.created == 1
    r = m.add([brick(12.0, 10.0, t=5.5)])           # target 5.5 s old: timed out
    assert r.created == 1 and not r.rejected
    m.set_other_target('uav2', None, 0.0)
    assert m.other_targets == {}


def test_outside_border_and_border_margin():
    r = dmap().add([brick(-0.1, 10), brick(0.1, 10), wall(20, 50.5, 0.0, 2.0)])
    assert r.rejected == {'outside arena': 2} and r.created == 1
    r = dmap(border_margin=0.5).add([brick(0.4, 10)])
    assert r.rejected == {'outside arena': 1}


def test_banned_location_removes_and_blocks_bricks_only():
    m = dmap()
    m.add([brick(5, 5), brick(5, 5.6), brick(5, 7), wall(5, 5, 0.0, 2.0)])
    assert m.ban([5.0, 5.2]) == 2                    # both bricks within 0.5 m; the wall stays
    assert len(m.objects(BRICK_RED)) == 1 and len(m.objects(WALL)) == 1
    r = m.add([brick(5.1, 5.1), wall(5, 5, 0.0, 2.0)])
    assert r.rejected == {'banned location': 1} and r.corrected == 1
    with pytest.raises(ValueError):
        m.ban([float('nan'), 0.0])


@pytest.mark.parametrize('z,ok', [(0.2, False), (0.99, False), (1.0, True), (1.7, True),
                                  (2.3, True), (2.31, False)])
def test_wall_height_range(z, ok):
    r = dmap().add([wall(10, 10, 0.0, 3.0, z=z)])
    assert (r.created == 1) == ok
    if not ok:
        assert r.rejected == {'wall height': 1}


def test_bad_input_is_rejected_not_fused():
    nan = float('nan')
    m = dmap()
    r = m.add([brick(nan, 1), brick(1, 1, h=nan), brick(1, 1, w=nan),
               Detection(BRICK_RED, np.array([1.0, 1.0]), 0.0), Detection(99, np.array([1.0, 1, 0]), 0.0),
               wall(10, 10, 0.0, 0.0), wall(10, 10, 0.0, float('inf')), wall(10, 10, 0.0, 30.0),
               Detection(WALL, ['a', 'b', 'c'], 0.0, 1.0), Detection(WALL, np.array([1.0, 1, 1.7]), 0.0, None)])
    assert r.rejected == {'not finite': 6, 'unknown type': 1, 'bad wall length': 3}
    assert len(m) == 0


# --- association and corrections -------------------------------------------------------------

def test_repeated_detections_fuse_and_count_corrections():
    rng = np.random.default_rng(0)
    m = dmap()
    for k in range(30):
        xy = np.array([10.0, 20.0]) + rng.normal(0, 0.08, 2)
        m.add([brick(*xy, h=D(30) + rng.normal(0, 0.05), t=k * 0.1)])
    (o,) = m.objects()
    assert o.corrections == 29
    assert np.hypot(o.position[0] - 10, o.position[1] - 20) < 0.05
    assert axial_diff(o.heading, D(30)) < D(2)


def test_neighbouring_bricks_and_colours_stay_apart():
    m = dmap()
    for _ in range(5):
        m.add([brick(10, 10), brick(10.667, 10), brick(10, 10, typ=BRICK_GREEN)])
    assert [o.corrections for o in m.objects()] == [4, 4, 4]
    assert m.counts() == {'RED': 2, 'GREEN': 1}


def test_pi_ambiguous_brick_heading_fuses_across_the_wrap():
    m = dmap()
    for k in range(20):
        m.add([brick(5, 5, h=D(89) if k % 2 else D(-89) + math.pi * (k % 3 == 0))])
    (o,) = m.objects()
    assert axial_diff(o.heading, D(90)) < D(1.5)


def test_turned_brick_detection_corrects_position_only():
    m = dmap()
    for _ in range(10):
        m.add([brick(5, 5, h=D(10))])
    m.add([brick(5.2, 5, h=D(100))])               # 90 deg off (Fig. 11)
    (o,) = m.objects()
    assert o.corrections == 10 and axial_diff(o.heading, D(10)) < 1e-6 and o.position[0] > 5.0


def test_hypothesis_started_by_a_turned_detection_recovers_its_heading():
    m = dmap()
    m.add([brick(5, 5, h=D(100))])                 # the first detection is the turned one
    for k in range(4):
        m.add([brick(5, 5, h=D(10) + D(k))])
    (o,) = m.objects()
    assert o.corrections == 4 and axial_diff(o.heading, D(11.5)) < D(1.5)


def test_wall_association_projects_segments_and_lengths_matter():
    m = dmap()
    m.add([wall(10, 10, 0.0, 4.0)])
    m.add([wall(10.3, 10.1, D(180.0), 3.6)])        # same segment, heading mod pi, partial
    assert len(m) == 1 and m.objects()[0].corrections == 1
    m.add([wall(11.5, 10.0, 0.0, 1.0)])             # 1 m piece at one end: overlap 0.25 < 0.5
    m.add([wall(10, 11.0, 0.0, 4.0)])               # parallel, 1 m beside it
    m.add([wall(10, 10, D(90), 4.0)])               # crossing
    assert len(m) == 4


# --- merging ---------------------------------------------------------------------------------

def test_merge_combines_states_in_ratio_of_corrections():
    m = dmap(brick_gate_xy=0.1)
    for k in range(10):
        m.add([brick(10.0, 10.0, h=0.0, t=k)])      # 10 measurements
    m.add([brick(10.25, 10.0, h=0.0, t=10.0)])       # 1 measurement, outside the 0.1 m gate
    assert len(m) == 2
    assert m.merge() == 1
    (o,) = m.objects()
    assert o.corrections == 10
    assert o.position[0] == pytest.approx(10.0 + 0.25 / 11, abs=1e-9)


def test_merge_walls_and_leaves_distinct_objects():
    m = dmap(wall_min_overlap=0.95)
    m.add([wall(10, 10, 0.0, 4.0), wall(10.4, 10.05, 0.02, 3.5), wall(10, 14, 0.0, 4.0)])
    m.add([brick(20, 20), brick(20.5, 20)])
    assert len(m) == 5
    m.p = PARAMS.detection_map                      # the merge uses the normal gates
    assert m.merge() == 1
    assert m.counts() == {'WALL': 2, 'RED': 2}


def test_gps_drift_is_followed_and_duplicates_merged():
    """A brick whose detections drift by 1 m over 200 s (GPS drift, Sec. 5.4), seen in passes 20 s
    apart, ends as one hypothesis near its last apparent position."""
    rng = np.random.default_rng(1)
    m = dmap()
    for t in np.arange(0.0, 200.0, 0.5):
        if (t // 10) % 2 == 0:                         # in view 10 s of every 20 s
            x = 10.0 + t / 200.0 + rng.normal(0, 0.05)
            m.add([brick(x, 10.0 + rng.normal(0, 0.05), t=t)])
        if t % 2.0 == 0:
            m.merge()
    m.merge()
    objs = m.objects()
    assert len(objs) == 1, [(o.position[:2], o.corrections) for o in objs]
    assert abs(objs[0].position[0] - 10.95) < 0.15


# --- outputs ---------------------------------------------------------------------------------

def test_closest_brick_of_a_colour():
    m = dmap()
    for _ in range(3):
        m.add([brick(1, 1), brick(5, 5), brick(2, 2, typ=BRICK_BLUE)])
    m.add([brick(1.5, 1.0)])                         # a fresh one, nearer, 0 corrections
    o, d = m.closest_brick(BRICK_RED, [1.6, 1.0])
    assert o.corrections == 0 and d == pytest.approx(0.1)
    o, d = m.closest_brick(BRICK_RED, [1.6, 1.0], min_corrections=1)
    assert np.allclose(o.position[:2], [1, 1]) and d == pytest.approx(0.6)
    assert m.closest_brick(BRICK_GREEN, [0, 0]) is None
    with pytest.raises(ValueError):
        m.closest_brick(WALL, [0, 0])


def test_hypothesis_cap_drops_least_corrected():
    m = dmap(max_hypotheses=10)
    for _ in range(3):
        m.add([brick(1, 1)])
    m.add([brick(2 + k, 10) for k in range(20)])
    assert len(m) == 10
    assert any(o.corrections == 2 for o in m.objects())


def test_type_values_match_the_messages():
    msg = pytest.importorskip('wall_building.msg', reason='messages not built (make build)')
    from wall_building import mapping
    for name in ('RED', 'GREEN', 'BLUE', 'ORANGE'):
        assert getattr(msg.Body, 'TYPE_BRICK_' + name) == getattr(msg.Detection, 'BRICK_' + name) \
            == getattr(mapping, 'BRICK_' + name)
    assert msg.Body.TYPE_UAV_WALL == msg.Detection.WALL == mapping.WALL
    assert (msg.Detection.COLOUR, msg.Detection.DEPTH, msg.Detection.FUSED) == \
        (mapping.COLOUR, mapping.DEPTH, mapping.FUSED)
