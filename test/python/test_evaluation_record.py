"""Trial record downsampling, progress/end detection, map error and the plots."""
import math
import os

import numpy as np
import pytest

from wall_building.arena import load_arena
from wall_building.evaluation import ProgressTracker, TrialRecord, format_progress
from wall_building.evaluation.map_error import map_error
from wall_building.evaluation.plots import carrying_intervals, scan_path, write_plots

ARENA = os.path.join(os.path.dirname(__file__), '..', '..', 'config', 'arenas', 'default.yaml')


@pytest.fixture(scope='module')
def arena():
    return load_arena(ARENA)


def test_downsampling_and_changes():
    rec = TrialRecord(['uav1'], traj_dt=0.5, max_detections=8)
    kept = [rec.add_pose('uav1', 0.1 * k, k, 0, 1) for k in range(21)]
    assert sum(kept) == 5                                  # t = 0, 0.5, 1.0, 1.5, 2.0
    assert not rec.add_pose('uav1', 3.0, math.nan, 0, 1)
    for t, s in ((0, 'LANDED'), (1, 'LANDED'), (2, 'FLYING'), (3, 'FLYING')):
        rec.add_control_state('uav1', t, s)
    assert rec.control_states['uav1'] == [[0, 'LANDED'], [2, 'FLYING']]
    for k in range(40):
        rec.add_detections('uav1', k, [(1, k, 0, 0)])
    assert len(rec.detections['uav1']) < 8                 # thinned, spread over the whole run
    xs = [d[2] for d in rec.detections['uav1']]
    assert xs[0] == 0 and xs[-1] >= 30
    with pytest.raises(KeyError):
        rec.add_pose('uav9', 0, 0, 0, 0)


def test_progress_end_detection():
    p = ProgressTracker(['uav1', 'uav2'], duration=100.0, landed_hold=3.0)
    p.update(1.0, {'uav1': 'LANDED', 'uav2': 'LANDED'})
    assert p.stop_reason() is None                         # never flew: not finished
    p.update(5.0, {'uav1': 'FLYING', 'uav2': 'FLYING'})
    p.update(20.0, {'uav1': 'LANDED', 'uav2': 'FLYING'})
    p.update(22.0, {'uav1': 'LANDED', 'uav2': 'CRASHED'})
    assert p.finished == {'uav1': None, 'uav2': 'crashed'}
    p.update(23.5, {'uav1': 'LANDED', 'uav2': 'CRASHED'})
    assert p.finished['uav1'] == 'landed' and p.stop_reason().startswith('every UAV finished')
    q = ProgressTracker(['uav1'], duration=50.0)
    q.update(10.0, {'uav1': 'LANDED'}, {'uav1': 'MISSION/FINISHED'})
    assert q.finished['uav1'] == 'mission FINISHED'
    q.update(11.0, {'uav1': 'LANDED'}, {'uav1': 'S8_LAND'})          # still landing: not an outcome
    q3 = ProgressTracker(['uav1'], duration=50.0)
    q3.update(11.0, {'uav1': 'LANDED'}, {'uav1': 'S8_LAND'})
    assert q3.finished['uav1'] is None
    q3.update(12.0, {'uav1': 'LANDED'}, {'uav1': 'landed'})          # the state machine's outcome
    assert q3.finished['uav1'] == 'mission LANDED'
    q2 = ProgressTracker(['uav1'], duration=50.0)
    q2.update(50.0, {'uav1': 'FLYING'})
    assert q2.stop_reason().startswith('duration')


def test_format_progress():
    line = format_progress(12.34, 1500, 3.0, [('uav1', 'BUILD/GRASPING'), ('uav2', '')], 2, 3, 14, 1)
    assert 'uav1 GRASPING' in line and 'uav2 -' in line and '12.3/1500' in line
    assert 'placed 2 (3 on wall)' in line and 'score 14 (1 mistake)' in line


def _perfect_map(arena):
    """The arena's truth as a map file dict (mapping.arena_map_io format)."""
    from wall_building.mapping import ArenaMap, BrickLine, MapChannel, StackMap
    from wall_building.mapping.arena_map_io import map_to_dict
    from wall_building.mapping.evaluation import truth_lines
    st = arena.uav_stack
    amap = ArenaMap([MapChannel(c.index, c.center.copy(), c.heading, c.length, 1.7, 30.0) for c in arena.channels],
                    [BrickLine(col, xy.copy(), st.heading, 6.0, 6) for col, xy in truth_lines(arena).items()],
                    StackMap(st.center.copy(), st.heading, np.array([8.0, 4.0])), 'uav1')
    return map_to_dict(amap)


def test_map_error_is_the_mapping_evaluation_of_the_map_file(arena):
    m = _perfect_map(arena)
    e = map_error(m, arena)
    assert e['map_ok'] and e['w_order_correct'] and e['uav_stack_correct'] and e['source_uav'] == 'uav1'
    assert max(e['channel_center_error_m']) < 1e-6 and max(e['channel_heading_error_rad']) < 1e-6
    m['uav_wall'][2]['center'][0] += 0.3
    m['channel_lengths'][3] -= 0.2
    e = map_error(m, arena)
    assert e['channel_center_error_m'][2] == pytest.approx(0.3)
    assert e['channel_length_error_m'][3] == pytest.approx(0.2)
    m['uav_wall'][1]['heading'] += math.pi                             # channel 1 reversed
    e = map_error(m, arena)
    assert not e['w_order_correct'] and e['channel_heading_error_rad'][1] == pytest.approx(math.pi)
    bad = map_error({'uav_wall': []}, arena)
    assert not bad['map_ok'] and 'malformed map' in bad['failure']


def _plot_record(arena):
    rec = TrialRecord(['uav1', 'uav2'])
    for k in range(200):
        t = 0.5 * k
        rec.add_pose('uav1', t, 10 + 0.1 * k, 10 + 5 * np.sin(0.05 * k), 4.5)
        rec.add_pose('uav2', t, 20, 5 + 0.1 * k, 3.0)
    rec.add_mission_state('uav1', 0.0, 'TAKEOFF')
    rec.add_mission_state('uav1', 10.0, 'SCANNING')
    rec.add_mission_state('uav1', 60.0, 'BUILD/GRASPING')
    rec.add_detections('uav1', 20.0, [(1, 12.0, 22.0, 0.1), (10, 18.0, 38.0, 1.7)])
    rec.add_event(30.0, 'BRICK_ATTACHED', 'uav2', 'uav_R_00')
    rec.add_event(50.0, 'BRICK_RELEASED', 'uav2', 'uav_R_00')
    rec.add_event(70.0, 'BRICK_ATTACHED', 'uav2', 'uav_R_01')
    rec.set_map('uav1', 80.0, _perfect_map(arena))
    return rec


def test_scan_path_and_carrying(arena):
    rec = _plot_record(arena)
    u, tr = scan_path(rec)
    assert u == 'uav1' and tr[0, 0] == pytest.approx(10.0) and tr[-1, 0] < 60.0
    assert carrying_intervals(rec, 'uav2') == [(30.0, 50.0), (70.0, None)]


def test_plots_written(arena, tmp_path):
    rec = _plot_record(arena)
    out = write_plots(rec, arena, str(tmp_path))
    assert set(out) == {'scan_path', 'topological_map', 'trajectories'}
    for p in out.values():
        with open(p, 'rb') as f:
            assert f.read(8) == b'\x89PNG\r\n\x1a\n'
        assert os.path.getsize(p) > 10000
    empty = TrialRecord(['uav1'])                          # nothing happened: still drawn
    assert len(write_plots(empty, arena, str(tmp_path / 'empty'))) == 3


def test_a_recorded_map_is_evaluated_despite_its_received_stamp(arena):
    """Full trial seed 2 (session 12): every report's map_error said 'malformed map: received:
    unknown key' (the record stamps the map with when it came, report.py passed that on)."""
    from wall_building.evaluation.record import TrialRecord
    from wall_building.evaluation.report import build_report
    rec = TrialRecord(['uav1'])
    rec.set_map('uav1', 186.0, _perfect_map(arena))
    e = build_report(rec, arena)['map_error']['uav1']
    assert e['map_ok'], e.get('failure')
    assert max(e['channel_center_error_m']) < 1e-6
