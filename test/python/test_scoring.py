"""Scoring of the UAV wall against the pattern (project approximation, see scoring.py)."""
import math
import os

import numpy as np
import pytest

from wall_building.arena import BrickPose, load_arena
from wall_building.scoring import score

DEFAULT = os.path.join(os.path.dirname(__file__), '..', '..', 'config', 'arenas', 'default.yaml')


@pytest.fixture(scope='module')
def arena():
    return load_arena(DEFAULT)


def full_wall(arena):
    return [BrickPose('b%d_%d_%d' % (s.channel, s.layer, s.index), s.colour, s.center.copy(), s.heading)
            for s in arena.slots()]


def test_perfect_wall_is_380_points(arena):
    r = score(arena, full_wall(arena))
    assert r.points == 380 == 2 * (3 * (4 * 6 + 2 * 8 + 10) + 2 * 20)
    assert r.max_points == 380
    assert r.mistakes == []
    assert r.placed == {'RED': {1: 12, 2: 12}, 'GREEN': {1: 6, 2: 6}, 'BLUE': {1: 3, 2: 3},
                        'ORANGE': {1: 2, 2: 2}}
    assert all(s.status == 'correct' for s in r.slots) and len(r.slots) == 2 * (3 * 7 + 2)
    assert 'score 380 / 380' in r.summary()


def test_empty_and_ground_bricks(arena):
    r = score(arena, [])
    assert r.points == 0 and r.mistakes == [] and all(s.status == 'empty' for s in r.slots)
    r = score(arena, arena.uav_bricks() + arena.ugv_bricks())
    assert r.points == 0 and r.mistakes == [] and r.ignored == 46 + 28


def test_one_wrong_colour(arena):
    bricks = full_wall(arena)
    # channel 0 layer 1 slot 3 is BLUE (pattern RRGBRGR): put a GREEN brick there
    i = next(k for k, b in enumerate(bricks) if b.id == 'b0_1_3')
    assert bricks[i].colour == 'BLUE'
    bricks[i].colour = 'GREEN'
    r = score(arena, bricks)
    assert r.points == 380 - 10
    assert len(r.mistakes) == 1 and 'wrong colour' in r.mistakes[0] and 'b0_1_3' in r.mistakes[0]
    row = next(s for s in r.slots if (s.channel, s.layer, s.index) == (0, 1, 3))
    assert row.status == 'wrong_colour' and row.brick_colour == 'GREEN' and row.points == 0
    assert r.placed['BLUE'][1] == 2 and r.placed['GREEN'][1] == 6


def test_small_offsets_count_and_off_slot_is_a_mistake(arena):
    s = arena.channels[2].slots(1)[0]
    d = arena.channels[2].direction
    lat = arena.channels[2].lateral
    near = BrickPose('near', s.colour, s.center + np.r_[0.12 * d + 0.08 * lat, 0.04], s.heading + math.pi + 0.3)
    r = score(arena, [near])
    assert r.points == 6 and r.mistakes == []
    # 0.2 m along: between slot 0 (0.20 m) and slot 1 (0.55 m), farther than 0.15 m from both
    off = BrickPose('off', s.colour, s.center + np.r_[0.175 * d, 0.0], s.heading)
    r = score(arena, [off])
    assert r.points == 0 and len(r.mistakes) == 1 and 'off the pattern positions' in r.mistakes[0]
    # across the channel (90 deg) at layer height: on the wall, not resting in a position
    cross = BrickPose('cross', s.colour, s.center.copy(), s.heading + math.pi / 2)
    r = score(arena, [cross])
    assert r.points == 0 and 'not resting at a layer position' in r.mistakes[0]
    # between layers
    mid = BrickPose('mid', s.colour, s.center + np.r_[0, 0, 0.1], s.heading)
    assert 'not resting' in score(arena, [mid]).mistakes[0]


def test_double_occupied_slot(arena):
    s = arena.channels[3].slots(2)[1]                    # ORANGE, layer 2
    a = BrickPose('first', 'ORANGE', s.center.copy(), s.heading)
    b = BrickPose('second', 'ORANGE', s.center + np.r_[0.05 * arena.channels[3].direction, 0], s.heading)
    r = score(arena, [a, b])
    assert r.points == 20 and r.placed['ORANGE'] == {1: 0, 2: 1}
    assert len(r.mistakes) == 1 and 'second' in r.mistakes[0] and 'occupied twice' in r.mistakes[0]
    # the right colour wins the slot even when given after a wrong one
    w = BrickPose('wrong', 'RED', s.center.copy(), s.heading)
    r = score(arena, [w, b])
    assert r.points == 20 and len(r.mistakes) == 1 and r.mistakes[0].startswith('wrong (RED)')


def test_layer2_brick_and_tuple_input(arena):
    s = arena.channels[1].slots(2)[0]
    r = score(arena, [(s.colour[0], tuple(s.center), s.heading)])
    assert r.placed[s.colour] == {1: 0, 2: 1}
    assert r.points == {'RED': 6, 'GREEN': 8, 'BLUE': 10}[s.colour]
    # the same brick at layer-1 height hits layer 1's slot at that position instead
    s1 = arena.channels[1].slots(1)[0]
    low = (s1.colour, s1.center, s1.heading)
    assert score(arena, [low]).placed[s1.colour][1] == 1
    r = score(arena, [{'color': 'r', 'position': [0, 0, 0.1], 'yaw': 0.0, 'id': 'x'}])
    assert r.ignored == 1 and r.points == 0
