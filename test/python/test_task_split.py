"""Task split (paper Sec. 4, 4.2) and plan execution state: determinism, swap rule, every pattern
position planned once, grasp positions, failure handling, persistence."""
import copy
import math
import os

import numpy as np
import pytest
import yaml

from wall_building.arena import generate_arena, load_arena, parse_arena
from wall_building.planning import (MapLine, MissionMap, PlanState, SplitParams, map_from_arena,
                                    split_tasks)

DEFAULT = os.path.join(os.path.dirname(__file__), '..', '..', 'config', 'arenas', 'default.yaml')


@pytest.fixture(scope='module')
def arena():
    return load_arena(DEFAULT)


@pytest.fixture(scope='module')
def team(arena):
    return split_tasks(map_from_arena(arena))


def arenas(n=6):
    out = [load_arena(DEFAULT)]
    for seed in range(1, n):
        a, problems = parse_arena(generate_arena(seed))
        assert not problems
        out.append(a)
    return out


def axis_coord(team, xy):
    return float((np.asarray(xy) - np.asarray(team.stack_center)) @ np.asarray(team.axis))


def test_same_split_on_every_uav(arena):
    """Each UAV gets the map over the relay (a YAML/dict round trip) and computes the split."""
    m = map_from_arena(arena)
    sent = yaml.safe_dump(m.to_dict())
    results = [split_tasks(MissionMap.from_dict(yaml.safe_load(sent))) for _ in range(3)]
    assert results[0] == results[1] == results[2]
    assert results[0] == split_tasks(m)
    assert results[0].map_fingerprint == m.fingerprint()
    # the same stack polygon listed from another vertex, in the other orientation
    m2 = copy.deepcopy(m)
    m2.stack = np.roll(m.stack, 2, axis=0)[::-1]
    t2 = split_tasks(m2)
    for name, u in results[0].uavs.items():
        assert t2.uavs[name].part == u.part
        assert np.allclose(t2.uavs[name].candidates['RED'], u.candidates['RED'])


def test_channels_altitudes_order(team):
    names = ('uav1', 'uav2', 'uav3')
    assert [team.uavs[n].channel for n in names] == [0, 1, 2]
    assert [team.uavs[n].altitude for n in names] == [3.0, 4.0, 5.0]
    for n in names:
        own = [it for it in team.uavs[n].items if it.channel < 3]
        assert [(it.layer, it.slot) for it in own] == sorted((it.layer, it.slot) for it in own)
        assert {it.channel for it in own} == {team.uavs[n].channel}


def test_every_pattern_position_planned_once():
    for a in arenas():
        t = split_tasks(map_from_arena(a))
        items = t.items()
        ids = [it.id for it in items]
        assert len(ids) == len(set(ids))
        truth = {'c%d_l%d_s%d' % (s.channel, s.layer, s.index): s for s in a.slots()}
        assert set(ids) == set(truth)
        for it in items:
            s = truth[it.id]
            assert it.colour == s.colour and it.length == pytest.approx(s.length)
            assert np.allclose(it.place, s.center, atol=1e-6)
            assert it.place_heading == pytest.approx(s.heading)


def test_swap_rule():
    n_swapped = 0
    for a in arenas(10):
        t = split_tasks(map_from_arena(a))
        assert t.swapped == (t.distance_swapped < t.distance_default - 1e-6)
        n_swapped += t.swapped
        u1, u3 = t.uavs['uav1'], t.uavs['uav3']
        assert {u1.part, u3.part} == {'low', 'high'} and t.uavs['uav2'].part == 'middle'
        assert (u1.part == 'high') == t.swapped
        # the chosen assignment is the shorter one
        ch = [np.asarray(c.center) for c in map_from_arena(a).channels]
        d = np.hypot(*(np.asarray(u1.part_center) - ch[0])) + np.hypot(*(np.asarray(u3.part_center) - ch[2]))
        d_other = np.hypot(*(np.asarray(u3.part_center) - ch[0])) + np.hypot(*(np.asarray(u1.part_center) - ch[2]))
        assert d <= d_other + 1e-6
    assert 0 < n_swapped < 10                 # both cases occur among these arenas
    t = split_tasks(map_from_arena(arenas(3)[2]), SplitParams(swap_parts=False))
    assert not t.swapped


def test_swap_when_the_wall_is_mirrored(arena):
    m = map_from_arena(arena)
    assert not split_tasks(m).swapped
    cx = float(np.mean([c.center[0] for c in m.channels]))
    m.channels = [MapLine((2 * cx - c.center[0] + 20.0, c.center[1]), math.pi - c.heading, c.length)
                  for c in m.channels]
    t = split_tasks(m)
    assert t.swapped and t.uavs['uav1'].part == 'high'


def test_grasp_positions_on_the_lines_in_the_parts(team, arena):
    m = map_from_arena(arena)
    for name, u in team.uavs.items():
        lo, hi = u.part_range
        for colour, pts in u.candidates.items():
            line = m.brick_lines[colour]
            n = sum(1 for it in u.items if it.colour == colour)
            assert len(pts) == n
            for p in pts:
                d = np.asarray(p) - np.asarray(line.center)
                assert abs(d @ np.array([-math.sin(line.heading), math.cos(line.heading)])) < 1e-9
                if colour != 'ORANGE':
                    assert lo - 1e-9 <= axis_coord(team, p) <= hi + 1e-9
            a = [axis_coord(team, p) for p in pts]
            if colour == 'ORANGE':
                continue
            if u.part == 'low':
                assert a == sorted(a) and a[0] < lo + 1.5 * (hi - lo) / n   # from the outer end inwards
            elif u.part == 'high':
                assert a == sorted(a, reverse=True) and a[0] > hi - 1.5 * (hi - lo) / n
            else:
                mid = 0.5 * (lo + hi)
                dist = [abs(x - mid) for x in a]
                assert dist == sorted(dist) and dist[0] <= (hi - lo) / n


def test_orange_channel(team):
    u2 = team.uavs['uav2']
    orange = [it for it in u2.items if it.channel == 3]
    assert [it.id for it in orange] == ['c3_l1_s0', 'c3_l1_s1', 'c3_l2_s0', 'c3_l2_s1']
    assert all(it.length == 1.8 and it.mass == 2.0 and it.after_channels == (0, 1, 2) for it in orange)
    assert not any(it.channel == 3 for n in ('uav1', 'uav3') for it in team.uavs[n].items)
    st = PlanState(u2)
    for it in u2.items[:14]:
        st.report_place(it.id, True)
    assert st.next_item(0.0) is None and len(st.blocked()) == 4
    assert st.next_item(0.0, finished_channels={0}) is None
    assert st.next_item(0.0, finished_channels={0, 2}).id == 'c3_l1_s0'


def test_failed_grasp_next_brick_and_ban(team):
    u1 = team.uavs['uav1']
    st = PlanState(u1, ban_time=10.0)
    first = st.next_item(0.0)
    g = st.grasp_target(first, 0.0)
    assert first.id == 'c0_l1_s0' and (g.x, g.y) == u1.candidates[first.colour][0]
    st.report_grasp(first.id, False, 0.0, g.index)
    # the same brick again, from another candidate: a row is filled in order (the place detector
    # puts any brick into the leftmost free slot, so the next brick would take this one's slot)
    nxt = st.next_item(1.0)
    assert nxt.id == first.id
    g2 = st.grasp_target(nxt, 1.0)
    assert g2.index != g.index and not g2.banned
    st.report_grasp(nxt.id, True, 1.0, g2.index)
    st.report_place(nxt.id, True)
    second = st.next_item(2.0)
    assert second.id == 'c0_l1_s1'                   # then the next brick of the plan
    assert second.colour == first.colour and st.grasp_target(second, 2.0).index not in (g.index, g2.index)
    assert st.grasp_target(second, 10.5).index == g.index     # the ban is over


def test_dropped_brick_same_again(team):
    st = PlanState(team.uavs['uav3'])
    it = st.next_item(0.0)
    g = st.grasp_target(it, 0.0)
    st.report_grasp(it.id, True, 0.0, g.index)
    st.report_place(it.id, False)                     # dropped / badly placed
    assert st.next_item(1.0).id == it.id
    assert st.grasp_target(it, 1.0).index != g.index  # that brick was taken from the stack


def test_layer_rule_and_abandon(team):
    st = PlanState(team.uavs['uav1'], max_attempts=2)
    layer1 = [it for it in st.plan.items if it.layer == 1]
    for it in layer1[:-1]:
        st.report_place(it.id, True)
    last = layer1[-1]
    g = st.grasp_target(last, 0.0)
    st.report_grasp(last.id, False, 0.0, g.index)
    assert st.next_item(1.0).id == last.id           # deferred, but nothing else is eligible
    st.report_grasp(last.id, False, 1.0, st.grasp_target(last, 1.0).index)
    assert st.status[last.id] == 'abandoned'
    assert st.next_item(2.0).layer == 2


def test_persistence_resume(team, tmp_path):
    path = str(tmp_path / 'plan_uav1.yaml')
    u1 = team.uavs['uav1']
    st = PlanState(u1, path=path)
    for it in u1.items[:5]:
        g = st.grasp_target(it, 0.0)
        st.report_grasp(it.id, True, 0.0, g.index)
        st.report_place(it.id, True)
    bad = st.next_item(0.0)
    st.report_grasp(bad.id, False, 5.0, st.grasp_target(bad, 5.0).index)
    again = PlanState.resume(u1, path)
    assert again.progress() == st.progress()
    # the failed brick again (its row is filled in order), in both
    assert again.next_item(6.0).id == st.next_item(6.0).id == u1.items[5].id == bad.id
    assert again.deferred == st.deferred == {bad.id}
    assert again.bans == st.bans and again.used == st.used and not again.warnings
    # a new map (the UAV restarted and the map was shared again, slightly different)
    m = MissionMap.from_dict(yaml.safe_load(yaml.safe_dump(map_from_arena(load_arena(DEFAULT)).to_dict())))
    m.brick_lines['RED'] = MapLine((12.1, 20.7), 0.01, 7.6)
    u1b = split_tasks(m).uavs['uav1']
    third = PlanState.resume(u1b, path)
    assert third.progress()['placed'] == st.progress()['placed']
    assert not third.bans and third.warnings
    with pytest.raises(ValueError, match='not of'):
        PlanState.resume(team.uavs['uav2'], path)


def test_map_validation(arena):
    d = map_from_arena(arena).to_dict()
    bad = copy.deepcopy(d)
    del bad['brick_lines']['BLUE']
    with pytest.raises(ValueError, match='BLUE'):
        MissionMap.from_dict(bad)
    bad = copy.deepcopy(d)
    bad['pattern']['layer1'][3] = 'OR'
    with pytest.raises(ValueError, match='layer1'):
        MissionMap.from_dict(bad)
    with pytest.raises(ValueError, match='altitudes'):
        SplitParams(altitudes=(3.0, 3.0, 5.0))
    with pytest.raises(ValueError, match='unknown split'):
        SplitParams.from_dict({'altitude': [3, 4, 5]})


def test_no_grasp_target_next_to_where_a_uav_came_down(team):
    # team rule 8 (mission/coordination.py): candidates within the radius of a landed UAV are
    # never offered; none left -> None (the grasp fails softly instead of descending next to it)
    u1 = team.uavs['uav1']
    st = PlanState(u1)
    first = st.next_item(0.0)
    cands = u1.candidates[first.colour]
    down = [cands[0]]
    g = st.grasp_target(first, 0.0, down, 1.0)
    assert g is not None and math.hypot(g.x - down[0][0], g.y - down[0][1]) >= 1.0
    assert st.grasp_target(first, 0.0, down, 1e3) is None
    assert (st.grasp_target(first, 0.0).x, st.grasp_target(first, 0.0).y) == cands[0]


def test_abandoned_slots_leave_their_length_before_the_next_brick(team):
    # Full trial seed 31 (session 8): a BLUE brick (slot 0 of a layer) was abandoned and the next
    # RED brick was let go at the row's leftmost free spot, 0.38 m before its own slot.
    st = PlanState(team.uavs['uav1'], max_attempts=1)
    row = sorted((it for it in st.plan.items if it.layer == 1), key=lambda it: it.slot)
    u = (math.cos(row[0].place_heading), math.sin(row[0].place_heading))

    def start(it):
        return it.place[0] * u[0] + it.place[1] * u[1] - 0.5 * it.length
    assert st.skipped_before(row[0]) == 0.0                   # nothing before the row's start
    st.report_place(row[0].id, True)
    assert st.skipped_before(row[1]) == 0.0                   # the slot before is placed
    st.report_grasp(row[1].id, False, 0.0, 0)                 # abandoned (max_attempts 1)
    assert st.status[row[1].id] == 'abandoned'
    assert st.next_item(1.0).id == row[2].id
    assert st.skipped_before(row[2]) == pytest.approx(start(row[2]) - start(row[1]))
    st.report_place(row[2].id, False)                         # two abandoned in a row
    assert st.skipped_before(row[3]) == pytest.approx(start(row[3]) - start(row[1]))
    assert st.skipped_before(row[3]) > row[1].length + row[2].length   # the gaps between them too
    st.report_place(row[3].id, True)
    # a brick placed after the gap ends it: the place detector's spot is after the last brick run
    # in view (detection.yaml place.after_last_run), so the brick after a placed one is aimed at
    # no skip (full trial seed 3, session 12: skipped past the gap from a spot seen after the
    # placed RED, uav1's next RED was let go 1.4 m beyond its slot)
    assert st.skipped_before(row[4]) == 0.0
    fresh = PlanState(team.uavs['uav1'], max_attempts=1)
    for it in row[:3]:
        fresh.report_place(it.id, True)
    assert fresh.skipped_before(row[3]) == 0.0                # placed slots alone leave no gap
    fresh.report_grasp(row[3].id, False, 0.0, 0)
    assert fresh.skipped_before(row[4]) == pytest.approx(start(row[4]) - start(row[3]))
    fresh.report_place(row[4].id, True)
    assert fresh.skipped_before(row[5]) == 0.0
