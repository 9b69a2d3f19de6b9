"""World(wall_bricks=...): a restarted trial starts with the bricks already placed in the wall."""
import os

import pytest

from wall_building.arena import load_arena
from wall_building.scoring import score
from wall_building.sim.world import World

ARENA = os.path.join(os.path.dirname(__file__), '..', '..', 'config', 'arenas', 'default.yaml')


@pytest.fixture(scope='module')
def arena():
    return load_arena(ARENA)


def _placements(arena, channel=0, slots1=(0, 1, 2), slots2=(1,)):
    """One stack brick of the right colour per listed slot of layers 1 and 2 of a channel (the
    layer-2 slot 1 of the default arena's channel 0 lies over its layer-1 slot 2)."""
    free = {}
    for b in arena.uav_bricks():
        free.setdefault(b.colour, []).append(b.id)
    out = []
    for layer in (2, 1):                  # deliberately layer 2 first: the world sorts them
        for s in arena.channels[channel].slots(layer):
            if s.index in (slots1 if layer == 1 else slots2):
                out.append({'id': free[s.colour].pop(), 'channel': channel, 'layer': layer,
                            'along': s.along, 'colour': s.colour})
    return out


def test_bricks_start_in_the_wall_and_stay(arena):
    wall = _placements(arena)
    w = World(arena, ['uav1'], seed=3, wall_bricks=wall)
    w.run_until(1.0)
    poses = w.env.brick_poses()
    by_id = {p[0]: p for p in poses}
    for b in wall:
        assert by_id[b['id']][4] == 'ON_WALL'
        assert w.env.brick(b['id']).layer == b['layer']
    res = score(arena, [(i, c, p, h) for i, c, p, h, st in poses])
    assert res.n_placed == len(wall) and res.n_mistakes == 0
    assert not any(e.kind.startswith('BRICK') for e in w.events)   # nothing fell


def test_invalid_wall_bricks_are_refused(arena):
    wall = _placements(arena, slots1=(0,), slots2=(0,))
    with pytest.raises(ValueError, match='unknown brick'):
        World(arena, ['uav1'], seed=3, wall_bricks=[dict(wall[0], id='nope')])
    twice = [wall[1], dict(wall[1], id=next(b.id for b in arena.uav_bricks()
                                             if b.id != wall[1]['id'] and b.colour == 'RED'))]
    with pytest.raises(ValueError, match='no free position'):
        World(arena, ['uav1'], seed=3, wall_bricks=twice)
    layer2_alone = [b for b in wall if b['layer'] == 2]
    with pytest.raises(ValueError, match='no free position'):
        World(arena, ['uav1'], seed=3, wall_bricks=layer2_alone)
