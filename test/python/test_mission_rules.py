"""ROS-free rules of the mission: parameter validation, area locks, finished channels."""
import math
import os

import pytest

from wall_building.arena import load_arena
from wall_building.mission.coordination import (Team, above_blockers, clear_point, column_blockers,
                                                deferring, finished_channels, in_the_way,
                                                level_leg, lock_blockers, path_blockers, seg_dist,
                                                transfer_legs)
from wall_building.planning.task_split import map_from_arena
from wall_building.mission.params import load_mission_params
from wall_building.mission.port import Peer

ALTS = {'uav1': (0, 3.0), 'uav2': (1, 4.0), 'uav3': (2, 5.0)}
ARENA = os.path.join(os.path.dirname(__file__), '..', '..', 'config', 'arenas', 'default.yaml')


@pytest.fixture(scope='module')
def arena_map():
    return map_from_arena(load_arena(ARENA))


def test_the_package_parameters_load_with_the_paper_values():
    p = load_mission_params()
    assert p.grasp.align_tolerance == 0.2 and p.grasp.descend_height == 0.8    # Sec. 6.4
    assert p.grasp.brick_align_tolerance == 0.03 and p.grasp.descend_speed == 0.25
    assert p.grasp.max_alignment_failures == 2
    assert p.strategy.uav2_waits is False


@pytest.mark.parametrize('override, key', [
    ({'grasp': {'align_tolerance': -0.1}}, 'grasp.align_tolerance'),
    ({'grasp': {'max_grasp_attempts': 0}}, 'grasp.max_grasp_attempts'),
    ({'place': {'release_gap': float('nan')}}, 'place.release_gap'),
    ({'strategy': {'uav2_waits': 'yes'}}, 'strategy.uav2_waits'),
    ({'team': {'lock_radus': 3.0}}, 'team.lock_radus'),
    ({'team': {'vertical_clearance': 0.0}}, 'team.vertical_clearance'),
    ({'bogus': {}}, 'bogus'),
    ({'grasp': {'break_distance': 0.1}}, 'break_distance'),
    ({'place': {'spot_lateral_min_height': 1.5}}, 'spot_lateral_min_height'),
])
def test_bad_parameters_are_refused_naming_the_key(override, key):
    with pytest.raises(ValueError, match=key):
        load_mission_params(overrides=override)


TEAM = Team(ALTS, radius=3.0, clearance=1.0, margin=0.25, hold=1.0, work_top=3.5)
PLACING = 'S12_PLACING/ALIGN'


def test_a_peer_working_nearby_blocks_whatever_its_index():
    peers = {'uav3': Peer('uav3', True, position=(10.5, 20.0, 1.0), target=(10.5, 20.0, 0.0),
                          state='S10_GRASPING/DESCEND_GPS')}
    assert lock_blockers(0, (10.0, 20.0), peers, TEAM, (0.0, 3.5)) == ['uav3']
    assert lock_blockers(0, (14.0, 20.0), peers, TEAM, (0.0, 3.5)) == []      # farther than 3 m


def test_a_peer_placing_above_its_own_layer_is_working():
    # uav1 places at 3.5 m, 0.5 m above its 3 m layer: the old rule ("more than 0.5 m below its
    # layer") did not see it, so uav2 could hover at 4 m over it (trial_short seed 5, t = 162 s)
    peers = {'uav1': Peer('uav1', True, position=(20.0, 30.0, 3.5), target=(20.0, 30.0, 1.8),
                          state=PLACING)}
    assert lock_blockers(1, (21.0, 30.5), peers, TEAM, (0.0, 4.0)) == ['uav1']
    # and its claim covers [0, 3.5]: a level leg at 4 m over it holds, one at 5 m does not
    assert path_blockers((10.0, 30.0), (30.0, 30.0), 4.0, peers, TEAM) == ['uav1']
    assert path_blockers((10.0, 30.0), (30.0, 30.0), 5.0, peers, TEAM) == []


def test_a_grasping_peer_claims_its_column_up_to_its_own_layer_only():
    # a grasp never rises above the grasper's layer: uav2 (4 m) may pass over uav1 grasping, uav1
    # (3 m) may not pass over uav2 grasping (uav2 climbs back through 3 m)
    g1 = {'uav1': Peer('uav1', True, position=(20.0, 30.0, 1.5), target=(20.0, 30.0, 0.0),
                       state='S10_GRASPING/ALIGN_GPS')}
    assert path_blockers((10.0, 30.0), (30.0, 30.0), 4.0, g1, TEAM) == []
    g2 = {'uav2': Peer('uav2', True, position=(20.0, 30.0, 1.5), target=(20.0, 30.0, 0.0),
                       state='S10_GRASPING/ALIGN_GPS')}
    assert path_blockers((10.0, 30.0), (30.0, 30.0), 3.0, g2, TEAM) == ['uav2']
    assert path_blockers((10.0, 30.0), (30.0, 30.0), 5.0, g2, TEAM) == []


def test_a_lower_index_peer_waiting_for_the_area_wins_the_tie():
    peers = {'uav1': Peer('uav1', True, position=(10.0, 17.0, 3.0), target=(10.5, 20.0, 0.0),
                          state='S10_GRASPING/AREA_LOCK')}
    assert lock_blockers(1, (10.0, 20.0), peers, TEAM, (0.0, 4.0)) == ['uav1']
    hi = {'uav2': Peer('uav2', True, position=(10.0, 17.0, 4.0), target=(10.5, 20.0, 0.0),
                       state='S10_GRASPING/AREA_LOCK')}
    assert lock_blockers(0, (10.0, 20.0), hi, TEAM, (0.0, 3.5)) == []          # uav1 goes first


def test_a_lower_index_peer_still_on_its_way_does_not_hold_the_area():
    # seed 31 (1500 s): uav3 waited in AREA_LOCK at the stack whenever uav2 had a target in the
    # neighbouring stack part, also while uav2 was still flying (or held) on its way there
    peers = {'uav2': Peer('uav2', True, position=(24.0, 31.0, 4.0), target=(15.0, 20.5, 0.0),
                          state='S10_GRASPING/FLY_TO_GRASP')}
    assert lock_blockers(2, (13.0, 19.5), peers, TEAM, (0.0, 5.0)) == []
    # once it is there, working, it holds the area whatever its index
    peers['uav2'] = Peer('uav2', True, position=(15.0, 20.5, 2.0), target=(15.0, 20.5, 0.0),
                         state='S10_GRASPING/DESCEND_GPS')
    assert lock_blockers(2, (13.0, 19.5), peers, TEAM, (0.0, 5.0)) == ['uav2']


def test_a_peer_hovering_on_its_layer_over_the_place_blocks_the_descent():
    # uav2 waiting at 4 m right above where uav1 would place at 3.5 m
    peers = {'uav2': Peer('uav2', True, position=(20.5, 30.0, 4.0), target=(22.0, 33.0, 1.8),
                          state='S12_PLACING/AREA_LOCK')}
    assert lock_blockers(0, (20.0, 30.0), peers, TEAM, (0.0, 3.5)) == ['uav2']
    # uav3 on its 5 m layer there is 1.5 m above the place height: no conflict
    top = {'uav3': Peer('uav3', True, position=(20.5, 30.0, 5.0), target=(40.0, 30.0, 1.8))}
    assert lock_blockers(0, (20.0, 30.0), top, TEAM, (0.0, 3.5)) == []
    # and uav2 sees that it stands in uav1's column: it must step aside (rule 7)
    me = {'uav1': Peer('uav1', True, position=(17.0, 30.0, 3.0), target=(20.0, 30.0, 1.8))}
    assert in_the_way((20.5, 30.0), 4.0, ['uav1'], me, TEAM) == ['uav1']
    assert in_the_way((20.5, 30.0), 5.0, ['uav1'], me, TEAM) == []


def test_a_climb_waits_while_a_peer_is_in_the_swept_column():
    # uav3 climbing from 3.5 m at channel 2 to its 5 m layer while uav2 passes at 4 m (seed 31)
    peers = {'uav2': Peer('uav2', True, position=(31.0, 30.0, 4.0), target=(10.0, 20.0, 0.0),
                          state='S10_GRASPING/FLY_TO_GRASP')}
    assert column_blockers((30.0, 30.0), 3.5, 5.0, peers, TEAM) == ['uav2']
    assert column_blockers((35.0, 30.0), 3.5, 5.0, peers, TEAM) == []        # 4 m away
    # the climber (off its layer) holds uav2's level leg toward the column, not one leading away
    climber = {'uav3': Peer('uav3', True, position=(30.0, 30.0, 4.3))}
    assert path_blockers((20.0, 30.0), (40.0, 30.0), 4.0, climber, TEAM) == ['uav3']
    assert path_blockers((28.0, 30.0), (10.0, 30.0), 4.0, climber, TEAM) == []
    assert path_blockers((20.0, 30.0), (40.0, 30.0), 3.0, {'uav3': Peer(
        'uav3', True, position=(30.0, 30.0, 4.6))}, TEAM) == []          # 1.6 m above layer 3


def test_transfers_change_altitude_only_vertically():
    assert transfer_legs((0, 0, 3.5), (10, 0, 5.0), 0.25, 0.3) == [(0, 0, 5.0), (10, 0, 5.0)]
    assert transfer_legs((0, 0, 5.0), (10, 0, 3.5), 0.25, 0.3) == [(10, 0, 5.0), (10, 0, 3.5)]
    assert transfer_legs((0, 0, 3.0), (10, 0, 3.1), 0.25, 0.3) == [(10, 0, 3.1)]
    assert transfer_legs((0, 0, 3.0), (0.1, 0, 5.0), 0.25, 0.3) == [(0.1, 0, 5.0)]
    # on the layer: uav1 leaving the 3.5 m place height descends to its 3 m layer first (seed 31:
    # it flew level at 3.5 m, claiming the 4 m layer, and uav2 and uav1 held for each other)
    assert transfer_legs((0, 0, 3.5), (10, 0, 3.0), 0.25, 0.3, 3.0) == [(0, 0, 3.0), (10, 0, 3.0)]
    assert transfer_legs((0, 0, 3.5), (10, 0, 5.0), 0.25, 0.3, 5.0) == [(0, 0, 5.0), (10, 0, 5.0)]
    assert transfer_legs((0, 0, 5.0), (10, 0, 3.5), 0.25, 0.3, 5.0) == [(10, 0, 5.0), (10, 0, 3.5)]
    assert transfer_legs((0, 0, 3.1), (10, 0, 3.0), 0.25, 0.3, 3.0) == [(10, 0, 3.0)]


def test_the_wait_position_at_the_w_joint_is_not_above_the_neighbouring_channel(arena_map):
    ch0, ch1 = arena_map.channels[0], arena_map.channels[1]
    seg0 = (tuple(ch0.point(-2.0)), tuple(ch0.point(2.0)))
    place = tuple(ch1.point(-2.0 + 0.3))                           # slot 0 of channel 1
    n = (-math.sin(ch1.heading), math.cos(ch1.heading))
    over_ch0 = (place[0] + 3.0 * n[0], place[1] + 3.0 * n[1])      # the UAV's own side
    assert seg_dist(over_ch0, *seg0) < 0.5                          # right above channel 0
    w = clear_point(place, ch1.heading, over_ch0, 3.0, [seg0], (), 3.0)
    assert seg_dist(w, *seg0) >= 3.0 and math.hypot(w[0] - place[0], w[1] - place[1]) >= 3.0


def test_the_team_parameters_are_checked_together():
    with pytest.raises(ValueError, match='team.layer_margin'):
        load_mission_params(overrides={'team': {'layer_margin': 0.6}})


def test_dead_and_landed_peers_do_not_block():
    peers = {'uav2': Peer('uav2', False, position=(10.0, 20.0, 1.0), target=(10.0, 20.0, 0.0)),
             'uav3': Peer('uav3', True, position=(10.0, 20.0, 0.4), landed=True)}
    assert lock_blockers(0, (10.0, 20.0), peers, TEAM, (0.0, 3.5)) == []
    assert column_blockers((10.0, 20.0), 0.0, 5.0, peers, TEAM) == []


def test_finished_channels_include_those_of_gone_peers():
    class Plan:
        def __init__(self, ch):
            self.channel = ch

    class Team:
        uavs = {'uav1': Plan(0), 'uav2': Plan(1), 'uav3': Plan(2)}
    peers = {'uav1': Peer('uav1', True, finished_channels=(0,)), 'uav3': Peer('uav3', False)}
    assert finished_channels(peers, Team()) == {0, 2}


def test_two_uavs_waiting_in_each_others_columns_resolve_without_deadlock():
    # the W joint: uav1 wants to place at a, uav2 at b 0.4 m away; each waits on its layer within
    # R of the other's place: both locks refused (a cycle), both stand in the other's column
    a, b = (20.0, 30.0, 1.8), (20.3, 30.3, 1.8)
    p1 = Peer('uav1', True, position=(18.0, 28.0, 3.0), target=a, state='S12_PLACING/AREA_LOCK')
    p2 = Peer('uav2', True, position=(22.0, 31.5, 4.0), target=b, state='S12_PLACING/AREA_LOCK')
    band1, band2 = (0.0, 3.5), (0.0, 4.0)
    assert lock_blockers(0, a, {'uav2': p2}, TEAM, band1) == ['uav2']
    assert lock_blockers(1, b, {'uav1': p1}, TEAM, band2) == ['uav1']
    assert in_the_way(p1.position, 3.0, ['uav2'], {'uav2': p2}, TEAM) == ['uav2']
    assert in_the_way(p2.position, 4.0, ['uav1'], {'uav1': p1}, TEAM) == ['uav1']
    # rule 7: both step aside, R + H clear of the other's position and target
    clear = TEAM.radius + TEAM.hold
    w1 = clear_point(a, 0.0, p1.position, 3.0, [], [p2.position, p2.target], clear)
    w2 = clear_point(b, 0.0, p2.position, 3.0, [], [p1.position, p1.target], clear)
    p1 = Peer('uav1', True, position=(w1[0], w1[1], 3.0), target=a, state=p1.state)
    p2 = Peer('uav2', True, position=(w2[0], w2[1], 4.0), target=b, state=p2.state)
    # the cycle is gone: uav1 (lower index) may work, uav2 waits for it only (rule 6 b)
    assert lock_blockers(0, a, {'uav2': p2}, TEAM, band1) == []
    assert lock_blockers(1, b, {'uav1': p1}, TEAM, band2) == ['uav1']
    # and uav1 working does not wait for uav2 standing aside: its column is free
    assert column_blockers(a, 1.8, 3.5, {'uav2': p2}, TEAM) == []


def test_the_climb_out_of_a_grasp_waits_for_a_peer_above_only():
    """Rule 4b (trial_short seed 5: uav3 climbed from the stack into uav2 holding at 4 m)."""
    q = (20.0, 14.0)
    above = {'uav2': Peer('uav2', True, (20.5, 14.3, 4.0), state='S12_PLACING/FLY_TO_WAIT')}
    assert above_blockers(q, 1.0, 5.0, above, TEAM) == ['uav2']
    # beside it but outside R, below it, or far above the goal: no wait
    assert above_blockers(q, 1.0, 5.0, {'uav2': Peer('uav2', True, (23.5, 14.0, 4.0))}, TEAM) == []
    assert above_blockers(q, 2.0, 5.0, {'uav1': Peer('uav1', True, (20.5, 14.0, 1.0),
                                                     state='S10_GRASPING/DESCEND_MAGNET')}, TEAM) == []
    assert above_blockers(q, 1.0, 3.0, {'uav3': Peer('uav3', True, (20.0, 14.0, 5.0))}, TEAM) == []
    # within the clearance above the goal layer still blocks; dead and landed peers never do
    assert above_blockers(q, 1.0, 3.0, {'uav2': Peer('uav2', True, (20.0, 14.0, 3.9))}, TEAM) == ['uav2']
    assert above_blockers(q, 1.0, 5.0, {'uav2': Peer('uav2', False, (20.0, 14.0, 4.0))}, TEAM) == []
    assert above_blockers(q, 1.0, 5.0, {'uav2': Peer('uav2', True, (20.0, 14.0, 4.0),
                                                     landed=True)}, TEAM) == []


def test_landed_peers_mark_where_they_came_down():
    from wall_building.mission.coordination import landed_points
    peers = {'uav1': Peer('uav1', True, position=(3.0, 4.0, 0.1), landed=True),
             'uav2': Peer('uav2', True, position=(8.0, 9.0, 3.0)),                   # flying
             'uav3': Peer('uav3', False, position=(5.0, 6.0, 0.2))}                 # silent, low
    assert landed_points(peers) == [(3.0, 4.0), (5.0, 6.0)]
    assert landed_points({'uav3': Peer('uav3', False, position=(5.0, 6.0, 4.0))}) == []
    assert landed_points({'uav1': Peer('uav1', True, landed=True)}) == []           # no position


def test_a_peer_on_its_layer_claims_its_layer_not_its_hover_error():
    # seed 31: uav2 hovering at 3.95 m on its 4 m layer held uav1's level legs at 3 m for minutes
    low = {'uav2': Peer('uav2', True, position=(20.0, 30.5, 3.95), state='S12_PLACING/FLY_TO_WAIT')}
    assert path_blockers((10.0, 30.0), (30.0, 30.0), 3.0, low, TEAM) == []
    assert path_blockers((10.0, 30.0), (30.0, 30.0), 5.0, low, TEAM) == []
    # a climb through its layer still waits for it
    assert column_blockers((20.5, 30.0), 3.5, 5.0, low, TEAM) == ['uav2']
    # a grasper overshooting its layer at the end of the climb out claims [0, layer] only
    up = {'uav1': Peer('uav1', True, position=(20.0, 30.5, 3.05), target=(20.0, 30.5, 0.0),
                       state='S10_GRASPING/ASCEND')}
    assert path_blockers((10.0, 30.0), (30.0, 30.0), 4.0, up, TEAM) == []
    assert path_blockers((10.0, 30.0), (30.0, 30.0), 3.0, up, TEAM) == ['uav1']


def test_a_level_leg_flies_on_to_the_edge_of_a_claim_far_ahead():
    # seed 31: uav1 grasped at the stack (18.6, 23.1) and hovered there for minutes while uav2
    # worked at the wall 15 m away: it flies on to R + H short of uav2's claim and holds there
    from wall_building.mission.coordination import level_leg
    peers = {'uav2': Peer('uav2', True, position=(30.0, 30.0, 2.5), target=(30.0, 30.0, 1.8),
                          state=PLACING)}
    who, p = level_leg((10.0, 30.0), (32.0, 30.0), 3.0, peers, TEAM)
    assert who == ['uav2'] and abs(p[0] - 26.0) < 1e-6 and abs(p[1] - 30.0) < 1e-6
    # there it holds (hovers where it is)
    who, p = level_leg((26.0, 30.0), (32.0, 30.0), 3.0, peers, TEAM)
    assert who == ['uav2'] and math.hypot(p[0] - 26.0, p[1] - 30.0) < 1e-6
    # a leg that only passes by, outside R + H, is free
    assert level_leg((10.0, 35.0), (40.0, 35.0), 3.0, peers, TEAM) == ([], (40.0, 35.0))


def test_a_level_uav_in_the_column_of_a_waiting_climb_backs_away():
    # seed 31, t = 173-356 s: uav3 at 3.5 m after placing waited to climb to 5 m for uav2 hovering
    # at 4 m 2.8 m away, and uav2 held its level leg past uav3's column for uav3: 180 s, both
    from wall_building.mission.coordination import level_leg
    u3 = Peer('uav3', True, position=(24.0, 31.5, 3.6), state='S10_GRASPING/FLY_TO_GRASP')
    u2 = Peer('uav2', True, position=(26.3, 33.3, 4.0), state='S10_GRASPING/FLY_TO_GRASP')
    assert column_blockers(u3.position, 3.6, 5.0, {'uav2': u2}, TEAM) == ['uav2']
    who, p = level_leg(u2.position, (15.7, 20.9, 4.0), 4.0, {'uav3': u3}, TEAM)
    assert who == ['uav3']
    d0 = math.hypot(u2.position[0] - 24.0, u2.position[1] - 31.5)
    d1 = math.hypot(p[0] - 24.0, p[1] - 31.5)
    assert d0 < TEAM.radius and abs(d1 - (TEAM.radius + TEAM.hold)) < 1e-6
    # from there the climb is free
    back = Peer('uav2', True, position=(p[0], p[1], 4.0), state=u2.state)
    assert column_blockers(u3.position, 3.6, 5.0, {'uav2': back}, TEAM) == []


def test_backing_away_never_runs_toward_another_claim():
    from wall_building.mission.coordination import level_leg
    peers = {'uav3': Peer('uav3', True, position=(24.0, 31.5, 3.6), state='S10_GRASPING/FLY_TO_GRASP'),
             'uav1': Peer('uav1', True, position=(28.5, 33.0, 2.0), target=(28.5, 33.0, 1.8),
                          state='S12_PLACING/DESCEND')}
    here = (26.3, 32.9, 4.0)
    who, p = level_leg(here, (15.7, 20.9), 4.0, peers, TEAM)
    assert who == ['uav3'] and math.hypot(p[0] - here[0], p[1] - here[1]) < 1e-6     # hovers


def test_a_peer_discarding_claims_what_a_transfer_claims():
    # S12 DISCARD flies back to the wait position by the transfer rules: on its 5 m layer it no
    # longer claims [0, 5] over its place (seed 31: uav2 at 4 m held 100 s for uav3 discarding)
    on = {'uav3': Peer('uav3', True, position=(22.0, 30.0, 5.0), target=(23.0, 32.0, 1.8),
                       state='S12_PLACING/DISCARD')}
    assert path_blockers((10.0, 30.0), (30.0, 30.0), 4.0, on, TEAM) == []
    low = {'uav3': Peer('uav3', True, position=(22.0, 30.0, 3.5), target=(23.0, 32.0, 1.8),
                        state='S12_PLACING/DISCARD')}
    assert path_blockers((10.0, 30.0), (30.0, 30.0), 4.0, low, TEAM) == ['uav3']   # climbing


def test_a_leg_across_a_working_column_flies_round_it():
    # seed 31: uav2's leg from channel 1 to the stack crossed channel 2, where uav3 placed: it held
    # ~30 s a cycle; a via point R + H + 0.5 m from the claim's centres frees both legs
    from wall_building.mission.coordination import detour, level_leg
    u3 = Peer('uav3', True, position=(23.0, 32.0, 2.5), target=(23.5, 32.3, 1.8), state=PLACING)
    peers = {'uav3': u3}
    here, goal = (27.5, 33.5), (15.5, 22.2)          # held R + H from the claim
    who, _ = level_leg(here, goal, 4.0, peers, TEAM)
    assert who == ['uav3']
    via = detour(here, goal, 4.0, who, peers, TEAM)
    assert via is not None
    # the first leg keeps R + H/2 clear (the UAV was held at R + H), the second R + H
    assert path_blockers(here, via, 4.0, peers, TEAM, TEAM.radius + 0.5 * TEAM.hold) == []
    assert path_blockers(via, goal, 4.0, peers, TEAM) == []
    extra = (math.hypot(via[0] - here[0], via[1] - here[1]) +
             math.hypot(goal[0] - via[0], goal[1] - via[1]) - math.hypot(goal[0] - here[0],
                                                                       goal[1] - here[1]))
    assert 0.0 < extra < 15.0
    # a goal inside the claim cannot be flown round
    assert detour(here, (23.5, 31.0), 4.0, who, peers, TEAM) is None


def test_a_grasping_peer_seen_in_the_brick_frame_claims_the_whole_search_disc():
    # ROS trial seed 31: uav1 ascending from its grasp was on the BRICK estimator: its heartbeat
    # said (0.0, 0.0, 1.5); uav2 took its lock 2.7 m from it (3.8 m from uav1's target), collided
    team = Team(ALTS, radius=3.0, clearance=1.0, margin=0.25, hold=1.0, work_top=3.5,
                excursion=2.5)
    u1 = Peer('uav1', True, position=(0.01, 0.02, 1.49), target=(18.9, 23.12, 0.0),
              state='S10_GRASPING/ASCEND')
    assert lock_blockers(1, (15.2, 22.13), {'uav1': u1}, team, (0.0, 4.0)) == ['uav1']
    # with a believable position, the discs of R around it and its target
    gps = Peer('uav1', True, position=(19.5, 23.3, 1.49), target=(18.9, 23.12, 0.0),
               state='S10_GRASPING/ASCEND')
    assert lock_blockers(1, (15.2, 22.13), {'uav1': gps}, team, (0.0, 4.0)) == []
    # a target 5.7 m away: outside R + s
    assert lock_blockers(1, (13.2, 23.12), {'uav1': u1}, team, (0.0, 4.0)) == []


def test_a_peer_waiting_in_an_area_lock_claims_its_working_band_for_level_legs():
    # rule 3b (full trial seed 33): uav3 waits at 5 m to grasp at (20, 30); a level leg at 4 m
    # toward a brick 1.6 m from there stops R + H short, before uav3 takes the lock
    wait = {'uav3': Peer('uav3', True, (20.0, 30.0, 5.0), target=(20.0, 30.0, 0.0),
                         state='S10_GRASPING/AREA_LOCK')}
    assert path_blockers((26.0, 30.0), (21.0, 28.8), 4.0, wait, TEAM) == ['uav3']
    who, xy = level_leg((26.0, 30.0), (21.0, 28.8), 4.0, wait, TEAM)
    assert who == ['uav3'] and math.hypot(xy[0] - 20.0, xy[1] - 30.0) == pytest.approx(4.0, abs=0.05)
    assert path_blockers((26.0, 30.0), (21.0, 28.8), 4.0, wait, TEAM, ignore={'uav3'}) == []
    assert path_blockers((20.0, 36.0), (20.0, 50.0), 4.0, wait, TEAM) == []     # leads away
    # the same peer on its way (not yet waiting) claims its layer only
    fly = {'uav3': Peer('uav3', True, (20.0, 30.0, 5.0), target=(20.0, 30.0, 0.0),
                        state='S10_GRASPING/FLY_TO_GRASP')}
    assert path_blockers((26.0, 30.0), (21.0, 28.8), 4.0, fly, TEAM) == []
    # a grasp's band is [0, its layer]: uav1 waiting to grasp from 3 m holds no 4 m leg
    low = {'uav1': Peer('uav1', True, (20.0, 30.0, 3.0), target=(20.0, 30.0, 0.0),
                        state='S10_GRASPING/AREA_LOCK')}
    assert path_blockers((26.0, 30.0), (21.0, 28.8), 4.0, low, TEAM) == []
    assert path_blockers((26.0, 30.0), (21.0, 28.8), 3.0, {'uav2': Peer(
        'uav2', True, (20.0, 30.0, 4.0), target=(20.0, 30.0, 0.0),
        state='S12_PLACING/AREA_LOCK')}, TEAM) == ['uav2']
    # vertical moves do not anticipate (the waiter may wait for that very move: rule 4)
    assert column_blockers((21.0, 30.0), 3.0, 4.0, wait, TEAM) == []


def test_a_waiter_that_gives_way_by_the_tie_does_not_hold_the_uav_it_gives_way_to():
    # rule 6 (b): uav2 (index 1) and uav3 (index 2) wait for targets 2.5 m apart; uav3 gives way,
    # so uav2 (stepped aside) must be able to fly back to its target past uav3's
    wait3 = Peer('uav3', True, (20.0, 30.0, 5.0), target=(20.0, 30.0, 0.0),
                 state='S10_GRASPING/AREA_LOCK')
    mine = (22.5, 30.0, 0.0)
    assert deferring(1, 'S10_GRASPING/AREA_LOCK', mine, {'uav3': wait3}, TEAM) == {'uav3'}
    # ... by every level-leg rule (full trial seed 33, session 10: level_leg did not pass the
    # ignored peers on; uav1 and uav2 held for each other's anticipated claims for 180 s)
    back, aside = (22.5, 30.0, 4.0), (22.5, 33.5)
    assert path_blockers(aside, back, 4.0, {'uav3': wait3}, TEAM) == ['uav3']
    assert level_leg(aside, back, 4.0, {'uav3': wait3}, TEAM)[0] == ['uav3']
    assert path_blockers(aside, back, 4.0, {'uav3': wait3}, TEAM, ignore={'uav3'}) == []
    assert level_leg(aside, back, 4.0, {'uav3': wait3}, TEAM, ignore={'uav3'}) == ([], back[:2])
    assert deferring(1, 'S10_GRASPING/FLY_TO_GRASP', mine, {'uav3': wait3}, TEAM) == set()
    assert deferring(1, 'S10_GRASPING/AREA_LOCK', (26.0, 30.0, 0.0), {'uav3': wait3}, TEAM) == set()
    wait1 = Peer('uav1', True, (20.0, 30.0, 3.0), target=(20.0, 30.0, 0.0),
                 state='S12_PLACING/AREA_LOCK')
    assert deferring(1, 'S12_PLACING/AREA_LOCK', mine, {'uav1': wait1}, TEAM) == set()


def test_a_working_uav_is_not_held_by_a_waiter_whose_lock_its_own_target_holds():
    # full trial seed 1 (session 11): uav1 waited at its wait position (19.8, 13.4) to place at
    # (22.3, 11.8); uav2 held its lock (ABOVE_CHANNEL) for a place 3.2 m from there, and its level
    # leg to above it held R + H short of uav1's anticipated claim, while uav1's lock waited for
    # uav2's target (rule 6 d): 180 s, both bricks let go beside the wall
    wait1 = Peer('uav1', True, (19.8, 13.4, 3.0), target=(22.3, 11.8, 1.8),
                 state='S12_PLACING/AREA_LOCK')
    mine, here, above = (23.74, 14.61, 1.8), (24.6, 14.5, 4.0), (23.74, 14.61, 4.0)
    u2 = Peer('uav2', True, here, target=mine, state='S12_PLACING/ABOVE_CHANNEL')
    assert path_blockers(wait1.position, wait1.target, 3.0, {'uav2': u2}, TEAM) == ['uav2']
    assert path_blockers(here, above, 4.0, {'uav1': wait1}, TEAM) == ['uav1']     # the cycle
    ign = deferring(1, 'S12_PLACING/ABOVE_CHANNEL', mine, {'uav1': wait1}, TEAM)
    assert ign == {'uav1'}
    assert level_leg(here, above, 4.0, {'uav1': wait1}, TEAM, ignore=ign) == ([], above[:2])
    # not while uav2 is still on its way (it holds no lock: uav1 may take its own)
    assert deferring(1, 'S12_PLACING/FLY_TO_WAIT', mine, {'uav1': wait1}, TEAM) == set()
    # nor when uav2's target is too far to keep uav1 out (4.5 m: uav1 may take its lock)
    far = (22.3 + 4.5, 11.8, 1.8)
    assert deferring(1, 'S12_PLACING/ABOVE_CHANNEL', far, {'uav1': wait1}, TEAM) == set()
    # nor when uav1 stands nearer to uav2's target than its own target is (its leg leads away)
    near = Peer('uav1', True, (23.4, 13.8, 3.0), target=(22.3, 11.8, 1.8),
                state='S12_PLACING/AREA_LOCK')
    assert deferring(1, 'S12_PLACING/ABOVE_CHANNEL', mine, {'uav1': near}, TEAM) == set()


def test_busy_near_names_working_or_off_layer_peers_within_r_of_a_point():
    from wall_building.mission.coordination import busy_near
    peers = {'uav2': Peer('uav2', True, (20.0, 30.0, 1.5), target=(20.0, 30.0, 0.0),
                          state='S10_GRASPING/DESCEND_GPS'),
             'uav3': Peer('uav3', True, (24.0, 30.0, 5.0), target=(24.0, 30.0, 0.0),
                          state='S10_GRASPING/FLY_TO_GRASP')}
    assert busy_near((22.5, 30.0), peers, TEAM) == ['uav2']          # uav3 only flies its layer
    assert busy_near((23.5, 30.0), peers, TEAM) == []
    # a grasping peer's heartbeat in the BRICK frame (near the origin): its target counts
    brick = {'uav2': Peer('uav2', True, (0.1, 0.0, 0.5), target=(20.0, 30.0, 0.0),
                          state='S10_GRASPING/DESCEND_MAGNET')}
    assert busy_near((22.0, 30.0), brick, TEAM) == ['uav2']
    assert busy_near((1.0, 0.0), brick, TEAM) == []
    # a climbing peer (off its layer) is busy too; a landed one is rule 8's
    climb = {'uav3': Peer('uav3', True, (24.0, 30.0, 4.0), state='S12_PLACING/FLY_TO_WAIT')}
    assert busy_near((22.0, 30.0), climb, TEAM) == ['uav3']
    down = {'uav3': Peer('uav3', True, (24.0, 30.0, 0.1), landed=True)}
    assert busy_near((22.0, 30.0), down, TEAM) == []


def test_a_vertical_leg_yields_only_to_a_working_peer_whose_column_holds_it():
    from wall_building.mission.coordination import yield_point
    here = (10.0, 13.1, 3.5)
    work = {'uav3': Peer('uav3', True, (10.4, 11.0, 5.0), target=(10.4, 11.0, 1.9),
                         state='S12_PLACING/ABOVE_CHANNEL')}
    back = yield_point(here, 3.5, ['uav3'], work, TEAM)
    assert back is not None
    assert math.hypot(back[0] - 10.4, back[1] - 11.0) == pytest.approx(TEAM.radius + TEAM.hold)
    assert back[1] > here[1]                                   # straight away from it
    # a peer only transferring on its layer: no yield (it does not wait for this UAV's column)
    fly = {'uav3': Peer('uav3', True, (10.4, 11.0, 5.0), target=(30.0, 11.0, 0.0),
                        state='S10_GRASPING/FLY_TO_GRASP')}
    assert yield_point(here, 3.5, ['uav3'], fly, TEAM) is None
    # outside R of the working column: nothing to yield
    assert yield_point((10.0, 15.0, 3.5), 3.5, ['uav3'], work, TEAM) is None
    # the way back would lead toward another claim: stay
    other = dict(work, uav1=Peer('uav1', True, (10.0, 16.5, 3.5), target=None,
                                 state='S10_GRASPING/FLY_TO_GRASP'))
    assert yield_point(here, 3.5, ['uav3'], other, TEAM) is None


def test_a_uav_standing_in_a_waiters_area_is_not_held_by_its_anticipated_claim():
    # full trial seed 2 (session 15): uav2 placed 2.4 m from uav1's place and, on its 4 m layer,
    # held its leg to the stack for uav1's anticipated claim (rule 3b) while uav1's lock waited
    # for uav2 standing in its area (rule 6 c): 160 s, uav1's brick let go beside the wall, twice
    wait1 = Peer('uav1', True, (20.0, 34.5, 3.0), target=(20.6, 31.1, 1.8),
                 state='S12_PLACING/AREA_LOCK')
    here, stack = (18.3, 31.8, 4.0), (27.8, 19.3, 4.0)
    u2 = Peer('uav2', True, here, target=(27.8, 19.3, 0.0), state='S10_GRASPING/FLY_TO_GRASP')
    assert lock_blockers(0, wait1.target, {'uav2': u2}, TEAM, (0.0, 3.5)) == ['uav2']
    assert path_blockers(here, stack, 4.0, {'uav1': wait1}, TEAM) == ['uav1']      # the cycle
    ign = deferring(1, 'S10_GRASPING/FLY_TO_GRASP', u2.target, {'uav1': wait1}, TEAM, here)
    assert ign == {'uav1'}
    assert level_leg(here, stack, 4.0, {'uav1': wait1}, TEAM, ignore=ign) == ([], stack[:2])
    # not outside R of uav1's target: there uav1's lock does not wait for uav2 (6 c), and its
    # descent may begin any tick
    out = (18.3, 34.8, 4.0)
    assert math.hypot(out[0] - 20.6, out[1] - 31.1) > TEAM.radius
    assert deferring(1, 'S10_GRASPING/FLY_TO_GRASP', u2.target, {'uav1': wait1}, TEAM, out) == set()
    # nor above the waiter's band + c (uav3 on the 5 m layer claims [5, 5]: uav1's band [0, 3.5]
    # is more than c below, uav1's lock does not wait for it)
    assert deferring(2, 'S10_GRASPING/FLY_TO_GRASP', u2.target, {'uav1': wait1}, TEAM,
                     (18.3, 31.8, 5.0)) == set()
