"""mission/plan_view.py: the plan markers and the mission's diagnostic status."""
import math
import os

import pytest

from wall_building.arena import load_arena
from wall_building.mission.base import MissionStatus
from wall_building.mission.plan_view import ERROR, OK, WARN, mission_diagnostic, plan_markers
from wall_building.mission.port import Peer
from wall_building.planning import PlanState, map_from_arena, split_tasks

DEFAULT = os.path.join(os.path.dirname(__file__), '..', '..', 'config', 'arenas', 'default.yaml')


@pytest.fixture()
def plan():
    return split_tasks(map_from_arena(load_arena(DEFAULT))).uavs['uav2']


def by_ns(specs, ns):
    return [s for s in specs if s['ns'] == ns]


def test_one_box_per_planned_brick_at_its_place(plan):
    state = PlanState(plan)
    first, second = plan.items[0], plan.items[1]
    state.mark_placed(first.id)
    state.current = second.id
    specs = plan_markers('uav2', plan, state)
    boxes = by_ns(specs, 'plan_bricks')
    assert len(boxes) == len(plan.items)
    assert [b['id'] for b in boxes] == list(range(len(plan.items)))
    for b, it in zip(boxes, plan.items):
        assert b['center'] == pytest.approx(it.place)
        assert b['heading'] == pytest.approx(it.place_heading)
        assert b['size'][0] == pytest.approx(it.length)
    assert boxes[0]['rgba'][3] == 1.0 and 'placed' in boxes[0]['text']
    assert boxes[1]['rgba'][3] == 0.9                      # the current brick
    assert all(b['rgba'][3] == 0.25 for b in boxes[2:])  # pending
    # grasp candidates of the current brick's colour
    discs = by_ns(specs, 'plan_grasp')
    assert len(discs) == len(plan.candidates[second.colour])
    assert all(d['text'] == second.colour for d in discs)


def test_abandoned_grey_banned_and_used_candidates_grey(plan):
    from wall_building.planning.plan_state import ABANDONED
    state = PlanState(plan)
    state.status[plan.items[0].id] = ABANDONED
    it = plan.items[1]
    state.current = it.id
    state.bans[(it.colour, 0)] = 100.0
    state.used[it.colour].add(1)
    specs = plan_markers('uav2', plan, state)
    assert by_ns(specs, 'plan_bricks')[0]['rgba'][:3] == (0.5, 0.5, 0.5)
    assert by_ns(specs, 'plan_bricks')[1]['rgba'][:3] != (0.5, 0.5, 0.5)
    discs = {d['id']: d for d in by_ns(specs, 'plan_grasp')}
    assert len(discs) >= 3
    assert discs[0]['rgba'][:3] == (0.5, 0.5, 0.5) and discs[1]['rgba'][:3] == (0.5, 0.5, 0.5)
    assert discs[2]['rgba'][:3] != (0.5, 0.5, 0.5)


def test_target_only_when_finite_and_label_always():
    st = MissionStatus()
    st.enter('S10_GRASPING/ALIGN_GPS', 1.0)
    st.count('grasped', 2)
    specs = plan_markers('uav1', None, None, target=(math.nan, 0.0, 0.0), status=st)
    assert by_ns(specs, 'plan_target') == []
    label = by_ns(specs, 'plan_label')
    assert len(label) == 1 and 'S10_GRASPING/ALIGN_GPS' in label[0]['text']
    assert 'grasped 2' in label[0]['text']
    specs = plan_markers('uav1', None, None, target=(1.0, 2.0, 3.0))
    assert by_ns(specs, 'plan_target')[0]['center'] == (1.0, 2.0, 3.0)
    assert by_ns(specs, 'plan_path') == []


def test_predicted_path_as_a_line_without_non_finite_points():
    path = (0.2, [((0.0, 0.0, 3.0), 0.0), ((1.0, 0.0, 3.0), 0.0), ((math.inf, 0.0, 3.0), 0.0),
                  ((2.0, 1.0, 3.0), 0.5)])
    line = by_ns(plan_markers('uav1', None, None, predicted=path), 'plan_path')
    assert len(line) == 1 and line[0]['shape'] == 'line'
    assert line[0]['points'] == [(0.0, 0.0, 3.0), (1.0, 0.0, 3.0), (2.0, 1.0, 3.0)]
    one = (0.2, [((0.0, 0.0, 3.0), 0.0)])
    assert by_ns(plan_markers('uav1', None, None, predicted=one), 'plan_path') == []


def test_diagnostic_levels(plan):
    st = MissionStatus()
    st.enter('S7_ASSIGN_NEXT', 3.0)
    peers = {'uav1': Peer('uav1', True), 'uav3': Peer('uav3', True)}
    level, msg, values = mission_diagnostic('uav2', st, PlanState(plan), peers)
    assert level == OK and msg == 'S7_ASSIGN_NEXT'
    assert ('state', 'S7_ASSIGN_NEXT') in values and ('peer uav3', 'alive') in values
    assert ('remaining (plan)', str(len(plan.items))) in values
    peers['uav3'] = Peer('uav3', False)
    level, msg, _ = mission_diagnostic('uav2', st, None, peers)
    assert level == WARN and 'uav3' in msg
    peers['uav3'] = Peer('uav3', False, landed=True)      # landed peers are not an alarm
    assert mission_diagnostic('uav2', st, None, peers)[0] == OK
    st.enter('landed', 9.0)
    level, msg, _ = mission_diagnostic('uav2', st, PlanState(plan), peers)
    assert level == WARN and 'left' in msg
    st.enter('ELAND', 10.0)
    assert mission_diagnostic('uav2', st, None, peers)[0] == ERROR
    st.enter('S12_PLACING/DESCEND', 11.0)
    level, msg, _ = mission_diagnostic('uav2', st, None, peers, hard_failure='no odometry')
    assert level == ERROR and 'no odometry' in msg
