"""The trial report from a synthetic record: counts, score, per-UAV figures, pattern order."""
import json
import os

import pytest
import yaml

from wall_building.arena import load_arena
from wall_building.evaluation import TrialRecord, build_report, pattern_order_violations, wall_bricks

ARENA = os.path.join(os.path.dirname(__file__), '..', '..', 'config', 'arenas', 'default.yaml')


@pytest.fixture(scope='module')
def arena():
    return load_arena(ARENA)


def _stack_bricks(arena):
    return [{'id': b.id, 'colour': b.colour, 'state': 'RESTING', 'center': list(b.center),
             'heading': float(b.heading)} for b in arena.uav_bricks()]


def _put(bricks, brick_id, center, heading, state='RESTING'):
    for b in bricks:
        if b['id'] == brick_id:
            b.update(center=[float(c) for c in center], heading=float(heading), state=state)
            return b
    raise KeyError(brick_id)


def _fly(rec, uav, t0, t1):
    rec.add_control_state(uav, 0.0, 'LANDED')
    rec.add_control_state(uav, t0, 'TAKING_OFF')
    rec.add_control_state(uav, t0 + 5.0, 'FLYING')
    rec.add_control_state(uav, t1 - 5.0, 'LANDING')
    rec.add_control_state(uav, t1, 'LANDED')


def _trial(arena):
    """uav1 places the first two slots of channel 0 layer 1 (correct colours, in order) and a
    third brick of the wrong colour at slot 2; uav2 grasps one brick, drops it; one bounce."""
    rec = TrialRecord(['uav1', 'uav2', 'uav3'], meta={'seed': 7, 'arena_file': ARENA})
    _fly(rec, 'uav1', 10.0, 210.0)
    _fly(rec, 'uav2', 20.0, 120.0)
    rec.add_control_state('uav3', 0.0, 'LANDED')
    bricks = _stack_bricks(arena)
    slots = arena.channels[0].slots(1)
    by_colour = {}
    for b in bricks:
        by_colour.setdefault(b['colour'], []).append(b['id'])
    t = 30.0
    placed = []
    for k in (0, 1):
        bid = by_colour[slots[k].colour].pop()
        rec.add_magnet('uav1', t, True)
        rec.add_event(t, 'BRICK_ATTACHED', 'uav1', bid, 0.01, 'grasped')
        rec.add_event(t + 20, 'BRICK_RELEASED', 'uav1', bid, 1.9, 'magnet off')
        rec.add_magnet('uav1', t + 20, False)
        rec.add_event(t + 20.3, 'BRICK_ON_WALL', 'uav1', bid, 0.0, 'channel 0 layer 1')
        _put(bricks, bid, slots[k].center, slots[k].heading)
        placed.append(bid)
        t += 40.0
    wrong = next(c for c in ('RED', 'GREEN', 'BLUE') if c != slots[2].colour)
    bid = by_colour[wrong].pop()
    rec.add_magnet('uav1', t, True)
    rec.add_event(t, 'BRICK_ATTACHED', 'uav1', bid, 0.01, 'grasped')
    rec.add_event(t + 20, 'BRICK_RELEASED', 'uav1', bid, 1.9, 'magnet off')
    rec.add_event(t + 20.3, 'BRICK_ON_WALL', 'uav1', bid, 0.0, 'channel 0 layer 1')
    _put(bricks, bid, slots[2].center, slots[2].heading)
    # a bounce (uav1) and a drop in flight (uav2), both RED
    r1, r2 = by_colour['RED'].pop(), by_colour['RED'].pop()
    rec.add_event(160.0, 'BRICK_ATTACHED', 'uav1', r1, 0.0, '')
    rec.add_event(170.0, 'BRICK_RELEASED', 'uav1', r1, 1.9, '')
    rec.add_event(170.2, 'BRICK_BOUNCED', 'uav1', r1, 1.0, 'channel 1')
    _put(bricks, r1, (17.0, 36.0, 0.1), 0.3)
    rec.add_magnet('uav2', 40.0, True)
    rec.add_magnet('uav2', 42.0, False)
    rec.add_magnet('uav2', 45.0, True)
    rec.add_event(46.0, 'BRICK_ATTACHED', 'uav2', r2, 0.0, '')
    rec.add_event(60.0, 'BRICK_DROPPED', 'uav2', r2, 0.9, 'detached in flight')
    _put(bricks, r2, (10.0, 10.0, 0.1), 0.0)
    rec.add_event(80.0, 'UAV_PROXIMITY', 'uav1', 'uav2', 2.5, 'close')
    rec.add_event(90.0, 'BORDER', 'uav2', '', 0.3, 'left')
    rec.set_bricks(220.0, bricks)
    for u in rec.uavs:
        rec.add_pose(u, 0.0, 10.0, 4.0, 0.0)
        rec.add_pose(u, 220.0, 10.0, 4.0, 0.0)
    return rec, placed, slots


def test_counts_and_score(arena):
    rec, placed, slots = _trial(arena)
    rep = build_report(rec, arena, {'wall_time_s': 55.0, 'sim_duration_s': 220.0})
    b = rep['bricks']
    assert (b['grasped'], b['placed'], b['bounced'], b['dropped'], b['released']) == (5, 3, 1, 1, 4)
    assert b['placed_correctly'] == 2
    assert b['grasp_attempts'] == 3 + 2          # magnet switched on: uav1 x3, uav2 x2
    assert b['grasp_attempts_source'].startswith('magnet')
    assert b['by_colour']['RED']['bounced'] == 1 and b['by_colour']['RED']['dropped'] == 1
    assert b['dropped_by_cause'] == {'magnet': 1, 'crash': 0, 'other': 0}
    rec.add_event(215.0, 'BRICK_DROPPED', 'uav1', 'x', 3.2, 'UAV crashed at (1.00, 2.00, 3.20)')
    assert build_report(rec, arena)['bricks']['dropped_by_cause'] == {'magnet': 1, 'crash': 1,
                                                                      'other': 0}
    pts = sum({'RED': 6, 'GREEN': 8, 'BLUE': 10}[slots[k].colour] for k in (0, 1))
    assert rep['score']['points'] == pts
    assert rep['score']['mistakes'] == 1 and 'wrong colour' in rep['score']['mistake_list'][0]
    assert rep['seed'] == 7 and rep['arena_file'] == ARENA
    assert rep['sim_duration_s'] == 220.0 and rep['real_time_factor'] == pytest.approx(4.0)
    json.dumps(rep)                                # serialisable as is


def test_per_uav_and_events(arena):
    rec, _, _ = _trial(arena)
    rep = build_report(rec, arena)
    u = {p['name']: p for p in rep['per_uav']}
    assert u['uav1']['placed'] == 3 and u['uav1']['grasped'] == 4
    assert u['uav2']['grasped'] == 1 and u['uav2']['dropped'] == 1 and u['uav2']['placed'] == 0
    assert u['uav1']['flight_time_s'] == pytest.approx(200.0)
    assert u['uav2']['flight_time_s'] == pytest.approx(100.0)
    assert u['uav1']['landed_reason'] == 'landed'
    assert u['uav3']['landed_reason'] == 'never took off' and u['uav3']['flight_time_s'] == 0.0
    ev = rep['events']
    assert (ev['collisions'], ev['border'], ev['crashes'], ev['proximity']) == (0, 1, 0, 1)
    assert rep['map_error'] is None


def test_collision_crash_and_mission_counters(arena):
    rec, _, _ = _trial(arena)
    rec.add_event(150.0, 'CRASH', 'uav1', 'uav2', 0.5, 'collision with uav2 (0.50 m apart)')
    rec.add_event(150.0, 'CRASH', 'uav2', 'uav1', 0.5, 'collision with uav1 (0.50 m apart)')
    for u, n in (('uav1', 9), ('uav2', 4), ('uav3', 0)):
        rec.set_mission_status(u, 200.0, {'grasps_tried': n, 'placed': 1})
    rep = build_report(rec, arena)
    assert rep['events']['collisions'] == 1 and rep['events']['crashes'] == 2
    assert rep['per_uav'][0]['landed_reason'].startswith('crashed at 150.0 s: collision')
    assert rep['bricks']['grasp_attempts'] == 13
    assert rep['bricks']['grasp_attempts_source'] == 'mission counters'


def test_pattern_order(arena):
    rec, _, _ = _trial(arena)
    rep = build_report(rec, arena)
    seq = rep['placement_sequence']
    assert [p['slot'] for p in seq] == [0, 1, 2]
    assert [p['status'] for p in seq] == ['correct', 'correct', 'wrong_colour']
    v = pattern_order_violations(rep)
    assert len(v) == 1 and 'wrong_colour' in v[0]
    # only the two correct ones: in order
    rep['placement_sequence'] = seq[:2]
    assert pattern_order_violations(rep) == []
    # slot 1 before slot 0 while starting from the start end: out of order
    rep['placement_sequence'] = [seq[1], seq[0]]
    assert len(pattern_order_violations(rep)) == 1


def test_wall_bricks_for_resume(arena):
    rec, placed, slots = _trial(arena)
    w = wall_bricks(rec, arena)
    assert len(w) == 3 and all(x['channel'] == 0 and x['layer'] == 1 for x in w)
    assert [x['id'] for x in w][:2] == placed
    assert w[0]['along'] == pytest.approx(slots[0].along, abs=1e-3)


def test_record_round_trip(arena, tmp_path):
    rec, _, _ = _trial(arena)
    path = rec.save(str(tmp_path / 'record.json'))
    again = TrialRecord.load(path)
    assert build_report(again, arena) == build_report(rec, arena)
    with pytest.raises(ValueError):
        TrialRecord.from_dict({'uavs': []})


def test_wall_bricks_include_the_kept_ones(arena):
    """A resumed trial: bricks that started in the wall (no BRICK_ON_WALL event) are kept again."""
    rec = TrialRecord(['uav1'], meta={'kept_wall_bricks': []})
    bricks = _stack_bricks(arena)
    s = arena.channels[2].slots(1)[0]
    bid = next(b['id'] for b in bricks if b['colour'] == s.colour)
    _put(bricks, bid, s.center, s.heading)
    rec.set_bricks(10.0, bricks)
    assert wall_bricks(rec, arena) == []               # on the wall but never placed: not listed
    rec.meta['kept_wall_bricks'] = [bid]
    w = wall_bricks(rec, arena)
    assert [(x['id'], x['channel'], x['layer']) for x in w] == [(bid, 2, 1)]
    assert yaml.safe_load(yaml.safe_dump({'wall_bricks': w}))['wall_bricks'] == w   # plain types
    assert build_report(rec, arena)['score']['placed_correctly'] == 1


def test_grasp_success_and_the_gps_only_flag(arena):
    rec, _, _ = _trial(arena)
    rep = build_report(rec, arena)
    gs = rep['bricks']['grasp_success']
    # no mission counters: the simulator's attaches (5) over the magnet switch-ons (5)
    assert gs == {'grasped': 5, 'attempts': 5, 'in_progress': 0, 'rate': 1.0,
                  'source': 'BRICK_ATTACHED events (simulator)'}
    assert rep['gps_only'] is False
    for u, tried, ok in (('uav1', 6, 4), ('uav2', 4, 1), ('uav3', 0, 0)):
        rec.set_mission_status(u, 200.0, {'grasps_tried': tried, 'grasped': ok})
    rec.meta['gps_only'] = True
    rec.add_mission_state('uav2', 205.0, 'S10_GRASPING/ALIGN_GPS')    # one attempt not ended
    rep = build_report(rec, arena)
    gs = rep['bricks']['grasp_success']
    assert gs == {'grasped': 5, 'attempts': 10, 'in_progress': 1, 'rate': round(5 / 9, 4),
                  'source': 'mission counters'}
    assert rep['gps_only'] is True
    # a UAV without the grasped counter: back to the attaches
    rec.set_mission_status('uav3', 210.0, {'grasps_tried': 0})
    gs = build_report(rec, arena)['bricks']['grasp_success']
    assert gs['source'].startswith('BRICK_ATTACHED')
