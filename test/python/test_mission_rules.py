"""ROS-free rules of the mission: parameter validation, area locks, finished channels."""
import pytest

from wall_building.mission.coordination import finished_channels, lock_blockers
from wall_building.mission.params import load_mission_params
from wall_building.mission.port import Peer

ALTS = {'uav1': (0, 3.0), 'uav2': (1, 4.0), 'uav3': (2, 5.0)}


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
    ({'bogus': {}}, 'bogus'),
    ({'grasp': {'break_distance': 0.1}}, 'break_distance'),
])
def test_bad_parameters_are_refused_naming_the_key(override, key):
    with pytest.raises(ValueError, match=key):
        load_mission_params(overrides=override)


def test_a_peer_working_low_nearby_blocks_whatever_its_index():
    peers = {'uav3': Peer('uav3', True, position=(10.5, 20.0, 1.0), target=(10.5, 20.0, 0.0))}
    assert lock_blockers(0, (10.0, 20.0), peers, ALTS, 3.0, 0.5) == ['uav3']
    assert lock_blockers(0, (14.0, 20.0), peers, ALTS, 3.0, 0.5) == []      # farther than 3 m


def test_a_lower_index_peer_with_a_target_nearby_wins_the_tie():
    peers = {'uav1': Peer('uav1', True, position=(8.0, 20.0, 3.0), target=(10.5, 20.0, 0.0))}
    assert lock_blockers(1, (10.0, 20.0), peers, ALTS, 3.0, 0.5) == ['uav1']
    hi = {'uav2': Peer('uav2', True, position=(8.0, 20.0, 4.0), target=(10.5, 20.0, 0.0))}
    assert lock_blockers(0, (10.0, 20.0), hi, ALTS, 3.0, 0.5) == []          # uav1 goes first


def test_a_peer_passing_below_at_its_own_transit_altitude_blocks_the_descent():
    # the trial_short collision: uav2 (4 m) released by the lock descended onto uav1 flying at 3 m
    peers = {'uav1': Peer('uav1', True, position=(23.6, 13.5, 3.0), target=(30.0, 32.0, 0.0))}
    assert lock_blockers(1, (22.7, 14.5), peers, ALTS, 3.0, 0.5) == []                 # old rule
    assert lock_blockers(1, (22.7, 14.5), peers, ALTS, 3.0, 0.5, my_altitude=4.0) == ['uav1']
    assert lock_blockers(1, (27.0, 14.5), peers, ALTS, 3.0, 0.5, my_altitude=4.0) == []  # > 3 m away
    above = {'uav3': Peer('uav3', True, position=(23.0, 14.5, 5.0), target=(40.0, 32.0, 0.0))}
    assert lock_blockers(1, (22.7, 14.5), above, ALTS, 3.0, 0.5, my_altitude=4.0) == []  # only below


def test_dead_and_landed_peers_do_not_block():
    peers = {'uav2': Peer('uav2', False, position=(10.0, 20.0, 1.0), target=(10.0, 20.0, 0.0)),
             'uav3': Peer('uav3', True, position=(10.0, 20.0, 0.4), landed=True)}
    assert lock_blockers(0, (10.0, 20.0), peers, ALTS, 3.0, 0.5) == []


def test_finished_channels_include_those_of_gone_peers():
    class Plan:
        def __init__(self, ch):
            self.channel = ch

    class Team:
        uavs = {'uav1': Plan(0), 'uav2': Plan(1), 'uav3': Plan(2)}
    peers = {'uav1': Peer('uav1', True, finished_channels=(0,)), 'uav3': Peer('uav3', False)}
    assert finished_channels(peers, Team()) == {0, 2}
