"""The map file (arena format keys uav_wall / uav_stack + extra keys): round trip, validation with
key paths, and reloading into an arena file that the arena loader accepts (W rule included)."""
import math

import numpy as np
import pytest
import yaml

from wall_building.arena import generate_arena, load_arena
from wall_building.arena.loader import read_arena_file
from wall_building.mapping import (ArenaMap, ArenaMapError, BrickLine, MapChannel, StackMap, load_map,
                                   map_from_dict, map_to_dict, merge_into_arena, save_map)


def truth_map(seed=0):
    arena = load_arena(generate_arena(seed))
    chans = [MapChannel(c.index, c.center + 0.01, c.heading, 4.0, 1.71, 50.0) for c in arena.channels]
    st = arena.uav_stack
    lines = [BrickLine('RED', st.center + 0.1, st.heading, 7.3, 24),
             BrickLine('GREEN', st.center - 0.1, st.heading, 6.7, 12)]
    return arena, ArenaMap(chans, lines, StackMap(st.center.copy(), st.heading, np.array([8.1, 4.1])),
                           'uav1', 412.5, ['a warning'])


def same(a, b):
    assert a.source_uav == b.source_uav and a.stamp == pytest.approx(b.stamp)
    for x, y in zip(a.channels, b.channels):
        assert x.index == y.index and np.allclose(x.center, y.center, atol=1e-4)
        assert x.heading == pytest.approx(y.heading, abs=1e-6) and x.length == pytest.approx(y.length)
        assert x.z == pytest.approx(y.z, abs=1e-3)
    assert [ln.colour for ln in a.lines] == [ln.colour for ln in b.lines]
    for x, y in zip(a.lines, b.lines):
        assert np.allclose(x.center, y.center, atol=1e-4) and x.count == y.count
    assert np.allclose(a.uav_stack.center, b.uav_stack.center, atol=1e-4)
    assert np.allclose(a.uav_stack.size, b.uav_stack.size)
    assert a.warnings == b.warnings


def test_round_trip_dict_and_file(tmp_path):
    _, amap = truth_map()
    same(map_from_dict(map_to_dict(amap)), amap)
    path = save_map(amap, str(tmp_path / 'maps' / 'uav1_map.yaml'))
    same(load_map(path), amap)
    d = yaml.safe_load(open(path))
    assert d['uav_wall'][0].keys() == {'center', 'heading'}      # exactly the arena format entry
    assert not list(tmp_path.joinpath('maps').glob('.map_*'))      # no temporary file left


def test_map_file_reloads_into_a_valid_arena(tmp_path):
    arena, amap = truth_map(3)
    path = save_map(amap, str(tmp_path / 'map.yaml'))
    base = generate_arena(3)
    merged = merge_into_arena(base, load_map(path))
    back = load_arena(merged)                      # runs the arena's W rule and overlap checks
    for c, t in zip(back.channels, arena.channels):
        assert np.allclose(c.center, t.center, atol=0.02) and c.heading == pytest.approx(t.heading, abs=1e-5)
    # the map's own keys are not arena keys, but an arena file may carry them as extras
    full = dict(base, **{k: v for k, v in read_arena_file(path).items() if k not in base})
    load_arena(full)


def test_mirrored_map_is_rejected_by_the_arena_loader():
    arena, amap = truth_map(4)
    rev = [MapChannel(3 - c.index, c.center, c.heading + math.pi, c.length)
           for c in reversed(amap.channels)]
    bad = ArenaMap(rev, amap.lines, amap.uav_stack)
    with pytest.raises(Exception, match='numbering reversed'):
        load_arena(merge_into_arena(generate_arena(4), bad))


@pytest.mark.parametrize('edit,match', [
    (lambda d: d['uav_wall'].pop(), r'uav_wall: expected a list of 4'),
    (lambda d: d['uav_wall'][2].update(heading='x'), r'uav_wall\[2\].heading: expected a finite number'),
    (lambda d: d['uav_wall'][1].update(length=4.0), r'uav_wall\[1\].length: unknown key'),
    (lambda d: d.update(channel_lengths=[4, 4, -1, 4]), r'channel_lengths: every value must be > 0'),
    (lambda d: d['brick_lines'].update(PINK={}), r'brick_lines.PINK: unknown colour'),
    (lambda d: d['brick_lines']['RED'].update(count=0), r'brick_lines.RED.count: expected a positive'),
    (lambda d: d.pop('uav_stack_size'), r'uav_stack_size: missing key'),
    (lambda d: d.update(frame='map'), r"frame: must be 'world'"),
    (lambda d: d.update(uav_wal=[]), r'uav_wal: unknown key'),
])
def test_invalid_maps_name_the_key(edit, match):
    _, amap = truth_map()
    d = map_to_dict(amap)
    edit(d)
    with pytest.raises(ArenaMapError, match=match):
        map_from_dict(d)


def test_load_map_names_the_file(tmp_path):
    p = tmp_path / 'broken.yaml'
    p.write_text('uav_wall: [\n')
    with pytest.raises(ArenaMapError, match='broken.yaml: cannot read'):
        load_map(str(p))
    with pytest.raises(ArenaMapError, match='missing.yaml: cannot read'):
        load_map(str(tmp_path / 'missing.yaml'))
