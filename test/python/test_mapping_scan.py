"""End to end on synthetic scanning flights (mapping_synth): detections -> detection map ->
topological map, compared with the generated arena, for each effect the paper met (Sec. 8.1, 8.5)
and with all of them together."""
import math

import numpy as np
import pytest

from mapping_synth import cfg_with, evaluate, map_scan, run_scan, truth_arena
from wall_building.mapping import WALL, MapDiagnostics, MappingError, build_arena_map
from wall_building.mapping.kalman import axial_diff

DEG = math.radians


def check(e, centre=0.25, heading=DEG(3), stack=0.3, lateral=0.2, colours=4):
    assert e['order_ok'], e
    assert max(e['centre_err']) < centre, e['centre_err']
    assert max(e['heading_err']) < heading, e['heading_err']
    assert e['stack_err'] < stack and e['stack_heading_err'] < DEG(5), e
    assert len(e['line_lateral_err']) == colours, e['line_lateral_err']
    assert max(e['line_lateral_err'].values()) < lateral, e['line_lateral_err']


@pytest.mark.parametrize('seed', range(6))
def test_clean_scan(seed):
    arena, amap = map_scan(seed)
    check(evaluate(amap, arena))
    assert amap.warnings == []
    assert all(abs(c.length - 4.0) < 0.3 for c in amap.channels)
    assert all(abs(c.z - 1.7) < 0.1 for c in amap.channels)


@pytest.mark.parametrize('name,kw,seed', [
    ('shadow of the 1.7 m wall', dict(shadow_gain=0.3), 10),
    ('false positives at the take-off area', dict(takeoff_fp_rate=1.0), 11),
    ('false positives under the waiting UAV', dict(waiting_uav_fp=0.8), 12),
    ('bricks on the wall (projected)', dict(wall_bricks=12), 13),
    ('bricks on the wall (depth)', dict(wall_bricks=12, wall_bricks_depth=True), 14),
    ('no UGV stack', dict(ugv_stack=False), 15),
    ('wrong brick orientations', dict(p_turned=0.25), 16),
])
def test_robustness(name, kw, seed):
    arena, amap = map_scan(seed, cfg_with(**kw))
    check(evaluate(amap, arena))


def test_blue_read_as_green_mostly():
    """Paper Sec. 8.1: blue bricks labelled green in most detections."""
    for seed in (20, 21):
        arena, amap = map_scan(seed, cfg_with(p_blue_as_green=0.6))
        check(evaluate(amap, arena))
        assert amap.line('BLUE').count >= 4
        assert amap.line('GREEN').count <= 12


def test_gps_drift_shifts_but_keeps_the_map_consistent():
    """A 0.5 m GPS drift moves the whole map (every UAV flies in the same drifting frame); the
    numbering and the relative geometry hold."""
    for seed in (30, 31):
        arena, amap = map_scan(seed, cfg_with(drift=0.5))
        e = evaluate(amap, arena)
        check(e, centre=0.9, stack=0.9, lateral=0.8)
        assert max(e['shape_err']) < 0.6


def test_everything_at_once():
    for seed in (40, 41, 42):
        arena, amap = map_scan(seed, cfg_with(drift=0.3, shadow_gain=0.3, p_blue_as_green=0.6,
                                              takeoff_fp_rate=1.0, waiting_uav_fp=0.7, wall_bricks=10))
        check(evaluate(amap, arena), centre=0.6, stack=0.6, lateral=0.5)


def test_scattered_ugv_pillars_as_wide_as_the_uav_stack():
    """evaluate_mapping seed 1: the UGV pillar tops seen scattered by ~1 m, one displacement per
    pillar and lane; the two GMM clusters are equally wide (the paper's width rule, Sec. 5.5, with
    the old x1.3 margin refused the map); the colour layout and counts pick the UAV stack."""
    arena = truth_arena(43)
    dm, params = run_scan(arena, cfg_with(ugv_spread=1.0), seed=43)
    diag = MapDiagnostics()
    amap = build_arena_map(dm.objects(), params, 'uav1', [arena.takeoff_polygon()], diag)
    w = diag.bricks.widths
    assert len(w) == 2 and max(w) < 1.3 * min(w), w
    assert diag.bricks.stack_choice.votes['layout'] == (1 if diag.bricks.uav_cluster == 0 else -1)
    check(evaluate(amap, arena))


def test_missing_channel_fails_instead_of_guessing():
    arena = truth_arena(50)
    dm, params = run_scan(arena, cfg_with(missing_channel=1), seed=50)
    with pytest.raises(MappingError, match='only 3 wall clusters found') as e:
        build_arena_map(dm.objects(), params, 'uav1', [arena.takeoff_polygon()])
    assert e.value.stage == 'walls'


def test_detection_map_preconditions_during_a_scan():
    """The low UGV wall is dropped by the height precondition; hypotheses count corrections."""
    arena = truth_arena(51)
    dm, _ = run_scan(arena, cfg_with(), seed=51)
    walls = dm.objects(10)
    ugv = np.array([w.center for w in arena.ugv_walls])
    assert all(np.min(np.hypot(*(ugv - w.position[:2]).T)) > 1.0 for w in walls)
    assert max(o.corrections for o in dm.objects()) >= 10


def test_turned_brick_detections_leave_most_hypotheses_aligned():
    """A quarter of the brick detections turned by 90 deg (Fig. 11): the heading gate and the
    second heading mode keep almost every stack hypothesis aligned with its row."""
    arena = truth_arena(52)
    dm, _ = run_scan(arena, cfg_with(p_turned=0.25), seed=52)
    objs = [o for o in dm.objects() if o.type != WALL and arena.uav_stack.contains(o.xy)]
    wrong = [o for o in objs if axial_diff(o.heading, arena.uav_stack.heading) > 0.5]
    assert len(objs) > 40 and len(wrong) <= 0.12 * len(objs), (len(wrong), len(objs))
