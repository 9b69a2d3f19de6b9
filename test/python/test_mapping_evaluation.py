"""mapping.evaluation: the errors of a map against its arena, on maps built here from the truth
with known perturbations (shift, rotation, mirrored W, reversed channel, wrong stack, missing
colour, malformed map), the failure record, the summary over runs and its acceptance check."""
import json
import math

import numpy as np
import pytest

from mapping_synth import map_scan
from wall_building.arena import generate_arena, load_arena
from wall_building.mapping import ArenaMap, BrickLine, MapChannel, StackMap
from wall_building.mapping.evaluation import (ACCEPTANCE, SEEN_RADIUS, evaluate_map,
                                              failed_evaluation, format_evaluation, format_table,
                                              hypothesis_stats, seen_offsets, summarize, truth_lines)


@pytest.fixture(scope='module')
def arena():
    return load_arena(generate_arena(7))


def perfect_map(arena):
    chans = [MapChannel(c.index, c.center.copy(), c.heading, c.length, 1.7, 30.0) for c in arena.channels]
    st = arena.uav_stack
    lines = [BrickLine(colour, xy.copy(), st.heading, 6.0, 6) for colour, xy in truth_lines(arena).items()]
    return ArenaMap(chans, lines, StackMap(st.center.copy(), st.heading, np.array([8.0, 4.0])), 'uav1')


def test_perfect_map_has_zero_errors(arena):
    e = evaluate_map(perfect_map(arena), arena)
    assert e.map_ok and e.failure == ''
    assert e.w_order_correct and e.uav_stack_correct
    assert e.nearest_truth_channel == [0, 1, 2, 3]
    assert e.channel_center_error_m == pytest.approx([0.0] * 4, abs=1e-12)
    assert e.channel_heading_error_rad == pytest.approx([0.0] * 4, abs=1e-12)
    assert sorted(e.brick_line_error_m) == ['BLUE', 'GREEN', 'ORANGE', 'RED']
    assert max(e.brick_line_error_m.values()) < 1e-12 and e.missing_lines == []


def test_truth_lines_are_the_colour_rows(arena):
    st, lines = arena.uav_stack, truth_lines(arena)
    across = {c: float((xy - st.center) @ [-math.sin(st.heading), math.cos(st.heading)])
              for c, xy in lines.items()}
    # rows from the -lateral side: RED RED GREEN GREEN BLUE ORANGE (docs/arena_format.md)
    assert across['RED'] < across['GREEN'] < across['BLUE'] < across['ORANGE']
    assert across['RED'] == pytest.approx(-4.0 / 6 * 2, abs=1e-9)       # mean of rows 0 and 1


def test_shift_and_heading_errors_are_measured(arena):
    amap = perfect_map(arena)
    amap.channels[2].center = amap.channels[2].center + [0.3, -0.4]
    amap.channels[1].heading += 0.05
    v = np.array([-math.sin(arena.uav_stack.heading), math.cos(arena.uav_stack.heading)])
    amap.lines[0].center = amap.lines[0].center + 0.2 * v
    e = evaluate_map(amap, arena)
    assert e.channel_center_error_m[2] == pytest.approx(0.5)
    assert e.channel_heading_error_rad[1] == pytest.approx(0.05)
    assert e.channel_center_error_m[0] == pytest.approx(0.0, abs=1e-12)
    c = amap.lines[0].colour
    assert e.brick_line_error_m[c] == pytest.approx(0.2) and e.brick_line_along_error_m[c] == pytest.approx(0.0, abs=1e-9)
    u = np.array([math.cos(arena.uav_stack.heading), math.sin(arena.uav_stack.heading)])
    amap.lines[1].center = amap.lines[1].center + 1.0 * u      # a missed brick: along the row only
    e = evaluate_map(amap, arena)
    c1 = amap.lines[1].colour
    assert e.brick_line_error_m[c1] == pytest.approx(0.0, abs=1e-9)
    assert e.brick_line_along_error_m[c1] == pytest.approx(1.0) and e.brick_line_center_error_m[c1] == pytest.approx(1.0)
    assert e.w_order_correct                      # small errors keep the order


def test_offset_removes_a_common_shift(arena):
    """A map shifted as a whole (GPS drift of the scanning UAV) is exact once the UAV's mean
    position error is given as the offset; without it every error is the shift."""
    amap = perfect_map(arena)
    shift = np.array([0.6, -0.8])
    for c in amap.channels:
        c.center = c.center + shift
    for ln in amap.lines:
        ln.center = ln.center + shift
    amap.uav_stack.center = amap.uav_stack.center + shift
    raw = evaluate_map(amap, arena)
    assert raw.channel_center_error_m == pytest.approx([1.0] * 4)
    fixed = evaluate_map(amap, arena, offset=shift)
    assert max(fixed.channel_center_error_m) < 1e-9 and max(fixed.brick_line_error_m.values()) < 1e-9
    assert fixed.uav_stack_center_error_m < 1e-9
    assert not evaluate_map(amap, arena, offset=[float('nan'), 0.0]).map_ok


def drifting_track(arena, rate=(0.01, -0.006)):
    """A scan track [t, x, y, dx, dy] over the arena in lanes along x, 1 sample/s at 3 m/s, its
    GPS offset drifting linearly by rate [m/s]."""
    lo, hi = arena.border.min(axis=0) + 2, arena.border.max(axis=0) - 2
    pts = []
    for k, y in enumerate(np.arange(lo[1], hi[1], 4.0)):
        xs = np.arange(lo[0], hi[0], 3.0)
        pts += [(x, y) for x in (xs if k % 2 == 0 else xs[::-1])]
    t = np.arange(len(pts), dtype=float)
    return np.column_stack([t, np.array(pts), np.outer(t, rate)]).tolist()


def test_seen_offsets_follow_the_drift(arena):
    """evaluate_mapping seed 2: the GPS offset drifted 1.3 m during the scan and every channel was
    0.26-0.35 m off in the scan's mean frame although each sat where the drifting frame had seen
    it.  A map built so (each object shifted by the offset while the UAV was near it) is exact in
    the frame each object was seen in, and not in the mean frame."""
    track = drifting_track(arena)
    offs = seen_offsets(track, arena)
    assert offs['unseen'] == [] and len(offs['channels']) == 4
    amap = perfect_map(arena)
    for c, o in zip(amap.channels, offs['channels']):
        c.center = c.center + o
    for ln in amap.lines:
        ln.center = ln.center + offs['stack']
    amap.uav_stack.center = amap.uav_stack.center + offs['stack']
    mean = np.array(track)[:, 3:5].mean(axis=0)
    in_mean = evaluate_map(amap, arena, offset=mean)
    seen = evaluate_map(amap, arena, offset=mean, offsets=offs)
    assert max(seen.channel_center_error_m) < 1e-9 and max(seen.brick_line_error_m.values()) < 1e-9
    assert seen.uav_stack_center_error_m < 1e-9
    assert max(in_mean.channel_center_error_m) > 0.1 or in_mean.uav_stack_center_error_m > 0.1
    # the offsets are those of the samples near each object
    tr = np.array(track)
    c0 = arena.channels[0]
    near = np.array([np.hypot(*(p - (c0.start + np.clip((p - c0.start) @ c0.direction, 0, c0.length)
                                     * c0.direction))) <= SEEN_RADIUS for p in tr[:, 1:3]])
    assert np.allclose(offs['channels'][0], tr[near, 3:5].mean(axis=0))


def test_seen_offsets_unseen_objects_and_bad_tracks(arena):
    far = [[0.0, -100.0, -100.0, 0.5, 0.5], [1.0, -100.0, -100.0, 0.7, 0.5]]
    offs = seen_offsets(far, arena)
    assert offs['unseen'] == ['channel 0', 'channel 1', 'channel 2', 'channel 3', 'UAV stack']
    assert np.allclose(offs['stack'], [0.6, 0.5])
    for bad in ([], [[0.0, 1.0, 2.0]], [[0.0, 1.0, 2.0, float('inf'), 0.0]]):
        with pytest.raises(ValueError, match='track'):
            seen_offsets(bad, arena)
    assert not evaluate_map(perfect_map(arena), arena, offsets={'channels': [[0, 0]] * 3}).map_ok


def test_mirrored_w_is_wrong_order(arena):
    """The W numbered from the wrong end (the paper's open chain direction): channel i sits on
    channel 3 - i and runs backwards."""
    amap = perfect_map(arena)
    amap.channels = [MapChannel(i, c.center.copy(), c.heading + math.pi, c.length)
                     for i, c in enumerate(reversed(amap.channels))]
    e = evaluate_map(amap, arena)
    assert not e.w_order_correct
    assert e.nearest_truth_channel == [3, 2, 1, 0]
    assert min(e.channel_center_error_m) > 1.0


def test_reversed_channel_direction_is_wrong_order(arena):
    amap = perfect_map(arena)
    amap.channels[0].heading += math.pi
    e = evaluate_map(amap, arena)
    assert e.nearest_truth_channel == [0, 1, 2, 3]
    assert not e.w_order_correct
    assert e.channel_heading_error_rad[0] == pytest.approx(math.pi)


def test_ugv_stack_chosen_is_wrong_stack(arena):
    amap = perfect_map(arena)
    amap.uav_stack = StackMap(arena.ugv_stack.center.copy(), arena.ugv_stack.heading, np.array([5.0, 1.5]))
    e = evaluate_map(amap, arena)
    assert not e.uav_stack_correct and e.uav_stack_center_error_m > 4.0
    assert e.w_order_correct                      # the walls are still right


def test_stack_rows_across_is_wrong_stack(arena):
    amap = perfect_map(arena)
    amap.uav_stack = StackMap(arena.uav_stack.center.copy(), arena.uav_stack.heading + math.pi / 2,
                              np.array([8.0, 4.0]))
    e = evaluate_map(amap, arena)
    assert not e.uav_stack_correct
    assert e.uav_stack_axis_error_rad == pytest.approx(math.pi / 2)
    amap.uav_stack.heading = arena.uav_stack.heading + math.pi      # reversed rows: same axis
    assert evaluate_map(amap, arena).uav_stack_correct


def test_missing_colour_is_listed_and_nan(arena):
    amap = perfect_map(arena)
    amap.lines = [ln for ln in amap.lines if ln.colour != 'BLUE']
    e = evaluate_map(amap, arena)
    assert e.missing_lines == ['BLUE'] and math.isnan(e.brick_line_error_m['BLUE'])
    d = json.loads(e.to_json())
    assert d['brick_line_error_m']['BLUE'] is None
    s = summarize([e])
    assert not s['passed']['brick_line_max_m']     # an incomplete map cannot pass the line criterion


@pytest.mark.parametrize('spoil,reason', [
    (lambda m: m.channels.pop(), 'map has 3 channels'),
    (lambda m: setattr(m.channels[1], 'heading', float('nan')), 'channel 1 is not finite'),
    (lambda m: setattr(m.uav_stack, 'center', np.array([float('inf'), 0.0])), 'UAV stack is not finite'),
])
def test_malformed_map_is_a_failure_not_a_crash(arena, spoil, reason):
    amap = perfect_map(arena)
    spoil(amap)
    e = evaluate_map(amap, arena)
    assert not e.map_ok and reason in e.failure
    assert not e.w_order_correct and not e.uav_stack_correct


def test_failed_run_record_and_json(arena):
    e = failed_evaluation(arena, 'walls: only 3 wall clusters found')
    d = json.loads(e.to_json(seed=7))
    assert d['seed'] == 7 and d['map_ok'] is False
    assert d['failure'] == 'walls: only 3 wall clusters found'
    assert d['w_order_correct'] is False and d['uav_stack_correct'] is False
    assert d['channel_center_error_m'] == [None] * 4 and len(d['channel_heading_error_rad']) == 4
    assert set(d['brick_line_error_m']) == {'RED', 'GREEN', 'BLUE', 'ORANGE'}
    assert 'NO MAP: walls: only 3' in '\n'.join(format_evaluation(e))


def test_summary_and_acceptance(arena):
    good = evaluate_map(perfect_map(arena), arena)
    amap = perfect_map(arena)
    amap.channels[0].center = amap.channels[0].center + [0.5, 0.0]      # beyond the 0.40 m max
    off = evaluate_map(amap, arena)
    s = summarize([good, good])
    assert s['all_passed'] and s['values']['w_order_rate'] == 1.0
    s = summarize([good, off])
    assert s['values']['channel_center_max_m'] == pytest.approx(0.5)
    assert s['values']['channel_center_median_m'] == pytest.approx(0.0, abs=1e-12)
    assert not s['passed']['channel_center_max_m'] and s['passed']['channel_center_median_m']
    assert not s['all_passed']
    s = summarize([good, failed_evaluation(arena, 'no detection map')])
    assert s['runs'] == 2 and s['maps'] == 1 and s['failures'] == ['no detection map']
    assert s['values']['w_order_rate'] == 0.5 and not s['passed']['w_order_rate']
    rows = format_table(['seed 1', 'seed 2'], [good, failed_evaluation(arena, 'no map')], s)
    assert len(rows) == 3 + 1 + len(ACCEPTANCE)
    assert 'w_order_rate' in rows[-len(ACCEPTANCE)] and 'FAIL' in rows[-len(ACCEPTANCE)]
    with pytest.raises(ValueError):
        summarize([])


def test_synthetic_scan_map_meets_the_acceptance():
    """End to end on the ROS-free synthetic scan (mapping_synth): the clean scan of two arenas
    passes every criterion of issue 5 (the simulator's figures come from evaluate_mapping)."""
    evals = []
    for seed in (0, 1):
        truth, amap = map_scan(seed)
        evals.append(evaluate_map(amap, truth))
    s = summarize(evals)
    assert s['all_passed'], s


def test_hypothesis_stats_count_true_and_false_objects(arena):
    ch = arena.channels[1]
    brick = arena.uav_bricks()[5]
    hyps = [(10, ch.start + 0.3 * (ch.end - ch.start), 12),          # on channel 1: true
            (10, ch.center + 0.5 * ch.lateral, 3),                      # 0.5 m beside it: true
            (10, arena.takeoff_area.center, 4),                         # a wall where there is none
            (10, ch.center, 0),                                         # never corrected: not counted
            (1, brick.center[:2] + [0.1, 0.0], 9),                      # a real brick
            (2, arena.takeoff_area.center, 7),                          # a false brick
            (3, brick.center[:2], 2)]                                   # too few corrections
    s = hypothesis_stats(hyps, arena)
    assert s == {'walls': 3, 'walls_true': 2, 'wall_max_corrections_true': 12, 'bricks': 2, 'bricks_true': 1}
    shifted = [(t, np.asarray(xy) + [2.0, 0.0], c) for t, xy, c in hyps]
    assert hypothesis_stats(shifted, arena, offset=[2.0, 0.0]) == s
    assert hypothesis_stats([], arena)['walls'] == 0


# --- evaluate_mapping's result-file handling (ros/mapping_evaluation_cli, no rospy in it) -------
def result_of(amap, offset=(0.0, 0.0)):
    return {'ok': True, 'gps_offset': list(offset), 'map': {
        'source_uav': 'uav1', 'stamp': 1.0,
        'channels': [{'index': c.index, 'center': [*c.center[:2], 1.7], 'heading': c.heading,
                      'length': c.length} for c in amap.channels],
        'lines': [{'colour': ln.colour, 'center': list(ln.center), 'heading': ln.heading,
                   'length': ln.length, 'count': ln.count} for ln in amap.lines],
        'uav_stack': {'center': list(amap.uav_stack.center), 'heading': amap.uav_stack.heading,
                      'polygon': amap.uav_stack.polygon().tolist()}}}


def test_cli_evaluates_result_files_and_survives_bad_ones(arena):
    from wall_building.ros.mapping_evaluation_cli import evaluate_result, map_from_result
    amap = perfect_map(arena)
    back = map_from_result(result_of(amap)['map'])
    assert np.allclose(back.uav_stack.size, [8.0, 4.0])
    ev, mean, raw = evaluate_result(result_of(amap, offset=(0.0, 0.0)), arena)
    assert ev.map_ok and ev.w_order_correct and max(ev.channel_center_error_m) < 1e-9
    ev, mean, raw = evaluate_result(result_of(amap, offset=(1.0, 0.0)), arena)   # a UAV 1 m east of its estimate
    assert ev.channel_center_error_m == pytest.approx([1.0] * 4) and max(raw.channel_center_error_m) < 1e-9
    assert mean.channel_center_error_m == ev.channel_center_error_m          # no track: the mean frame
    res = result_of(amap, offset=(1.0, 0.0))
    res['track'] = drifting_track(arena)
    ev, mean, _ = evaluate_result(res, arena)
    assert ev.channel_center_error_m != mean.channel_center_error_m
    res['track'] = [[0.0, 1.0, float('nan'), 0.0, 0.0]]
    ev, mean, _ = evaluate_result(res, arena)
    assert not ev.map_ok and 'bad track' in ev.failure and mean.map_ok
    ev, _, _ = evaluate_result({'ok': False, 'failure': 'no map: walls: only 1 wall clusters found'}, arena)
    assert not ev.map_ok and 'only 1 wall clusters' in ev.failure
    broken = result_of(amap)
    del broken['map']['channels'][2]['heading']
    ev, _, _ = evaluate_result(broken, arena)
    assert not ev.map_ok and 'malformed map' in ev.failure
    ev, _, _ = evaluate_result({}, arena)
    assert not ev.map_ok and ev.failure == 'no map'
