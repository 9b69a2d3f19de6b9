"""Arena file loading/validation, the model derived from it, and the arena_tool CLI."""
import copy
import math
import os
import subprocess
import sys

import numpy as np
import pytest
import yaml

from wall_building.arena import (ArenaError, BRICK_TYPES, load_arena, save_arena, validate_arena,
                                 slot_layout)
from wall_building.arena import constants as K
from wall_building.arena.cli import main as arena_tool
from wall_building.arena.geometry import inside_depth, polygons_overlap, rect_corners
from wall_building.arena.model import brick_plates

REPO = os.path.join(os.path.dirname(__file__), '..', '..')
DEFAULT = os.path.join(REPO, 'config', 'arenas', 'default.yaml')


@pytest.fixture
def base():
    with open(DEFAULT) as f:
        return yaml.safe_load(f)


def problems_of(d):
    with pytest.raises(ArenaError) as e:
        load_arena(d)
    return e.value.problems


def test_default_arena_loads_and_has_competition_layout():
    a = load_arena(DEFAULT)
    assert a.frame == 'world' and a.name == 'default'
    assert np.allclose(sorted(map(tuple, a.border)), [(0, 0), (0, 50), (40, 0), (40, 50)])
    assert len(a.channels) == 4 and [c.index for c in a.channels] == [0, 1, 2, 3]
    assert a.pattern['layer1'][3] == 'OO'
    for c in a.channels:
        assert c.length == 4.0 and c.floor_z == 1.7
        assert np.allclose(c.end - c.start, 4.0 * np.array([math.cos(c.heading), math.sin(c.heading)]))
    assert a.contains([20.0, 25.0]) and not a.contains([41.0, 25.0])
    assert list(a.contains(np.array([[1.0, 1.0], [0.5, 0.5]]), margin=0.75)) == [True, False]
    assert a.takeoff_polygon().shape == (4, 2)


def test_slot_layout_equal_gaps():
    lay = slot_layout('RRGBRGR')
    assert len(lay) == 7
    ends = [(s - ln / 2, s + ln / 2) for s, ln in lay]
    gaps = [ends[0][0]] + [ends[i + 1][0] - ends[i][1] for i in range(6)] + [4.0 - ends[-1][1]]
    assert np.allclose(gaps, 0.05)
    lay = slot_layout('OO')
    assert np.allclose([s for s, _ in lay], [0.4 / 3 + 0.9, 2 * 0.4 / 3 + 2.7])


def test_channel_slots_follow_pattern_from_start():
    a = load_arena(DEFAULT)
    c = a.channels[1]
    for layer in (1, 2):
        slots = c.slots(layer)
        assert ''.join(BRICK_TYPES[s.colour].letter for s in slots) == a.pattern['layer%d' % layer][1]
        assert [s.colour for s in slots] == a.pattern_colours(layer, 1)
        for s in slots:
            rel = s.center[:2] - c.start
            assert abs(rel @ c.lateral) < 1e-9
            assert abs(rel @ c.direction - s.along) < 1e-9
            assert abs(s.center[2] - (1.7 + 0.1 + 0.2 * (layer - 1))) < 1e-9
            assert s.length == BRICK_TYPES[s.colour].length
        alongs = [s.along for s in slots]
        assert alongs == sorted(alongs)


def test_uav_and_ugv_bricks():
    a = load_arena(DEFAULT)
    ub = a.uav_bricks()
    counts = {c: sum(b.colour == c for b in ub) for c in K.COLOURS}
    assert counts == {'RED': 24, 'GREEN': 12, 'BLUE': 6, 'ORANGE': 4}
    assert len({b.id for b in ub}) == 46 and 'uav_R_23' in {b.id for b in ub}
    st = a.uav_stack
    for b in ub:
        assert b.center[2] == pytest.approx(0.1)
        t = BRICK_TYPES[b.colour]
        corners = rect_corners(b.center, b.heading, t.length, t.width)
        assert np.all(st.contains(corners, margin=-1e-9))
    # rows: RED at the -lateral side, ORANGE at the +lateral side
    lat = {c: np.mean([st.to_local(b.center[:2])[1] for b in ub if b.colour == c]) for c in K.COLOURS}
    assert lat['RED'] < lat['GREEN'] < lat['BLUE'] < lat['ORANGE']
    # bricks do not overlap each other
    rects = [rect_corners(b.center, b.heading, BRICK_TYPES[b.colour].length, 0.2) for b in ub]
    assert not any(polygons_overlap(rects[i], rects[j]) for i in range(46) for j in range(i + 1, 46))
    gb = a.ugv_bricks()
    zs = sorted({round(float(b.center[2]), 6) for b in gb})
    assert zs == [0.1, 0.3, 0.5, 0.7]
    assert len(gb) == 4 * 4 + 4 * 3
    assert all(a.ugv_stack.contains(b.center[:2]) for b in gb)
    plates = brick_plates([b for b in ub if b.colour == 'ORANGE'][0])
    assert len(plates) == 3 and plates[0].center[2] == pytest.approx(0.2 + 0.003)


def test_static_boxes():
    a = load_arena(DEFAULT)
    boxes = a.static_boxes()
    kinds = [b.kind for b in boxes]
    assert kinds.count('uav_wall_block') == 4 and kinds.count('uav_wall_wing') == 8
    assert kinds.count('ugv_wall') == 2
    blk = boxes[0]
    assert np.allclose(blk.size, [4.0, 0.3, 1.7]) and blk.center[2] == pytest.approx(0.85)
    wings = [b for b in boxes if b.kind == 'uav_wall_wing' and b.name.startswith('uav_wall_0_')]
    for w in wings:
        # wing spans from the floor edge (0.12 m, z 1.7) to the mouth edge (0.195 m, z 1.8)
        half = 0.5 * w.size[1]
        lat = (w.center[:2] - a.channels[0].center) @ a.channels[0].lateral
        lo = abs(lat) - half * math.cos(w.roll)
        hi = abs(lat) + half * math.cos(w.roll)
        assert lo == pytest.approx(0.12) and hi == pytest.approx(0.195)
        assert w.center[2] + half * abs(math.sin(w.roll)) == pytest.approx(1.8)
        assert w.colour_name == 'TRANSPARENT'
    assert a.ground_markings()[0].kind == 'takeoff_area'


def test_round_trip_dict_and_file(tmp_path, base):
    a = load_arena(base)
    d = a.to_dict()
    assert load_arena(d).to_dict() == d
    p = tmp_path / 'a.yaml'
    save_arena(a, str(p), header='test header\nseed: 1')
    text = p.read_text()
    assert text.startswith('# test header\n# seed: 1\n')
    assert load_arena(str(p)).to_dict() == d
    assert d['name'] == 'default' and 'notes' in d


def mutate(d, path, value):
    node = d
    for k in path[:-1]:
        node = node[k]
    if value is KeyError:
        del node[path[-1]]
    else:
        node[path[-1]] = value


CASES = [
    (('frame',), 'map', "frame: must be 'world'"),
    (('border',), [[0, 0], [40, 0]], 'border: expected at least 3'),
    (('border',), [[0, 0], [40, 0], [20, 10], [40, 50], [0, 50]], 'border: not convex at vertex 2'),
    (('border',), [[0, 0], [40, 0], [80, 0]], 'border: degenerate'),
    (('border', 1), [40, float('nan')], 'border[1][1]: must be finite'),
    (('takeoff_area', 'center'), [20, 1.0], 'takeoff_area: the take-off area must be inside the border'),
    (('takeoff_area', 'sise'), [20, 5], 'takeoff_area.sise: unknown key'),
    (('uav_start', 0), [14.0, 8.0, 0.0], 'uav_start[0]: UAV1 start (14.00, 8.00) must be inside the take-off area'),
    (('uav_start', 1), [15.0, 4.0, 0.0], 'uav_start[1]: UAV2 start is 1.00 m from UAV1'),
    (('uav_start',), [[14, 4, 0]], 'uav_start: expected 3 entries'),
    (('uav_wall', 0, 'heading'), 'north', "uav_wall[0].heading: expected a number, got 'north'"),
    (('uav_wall', 2), {'center': [21.4142, 38.0]}, "uav_wall[2]: missing key 'heading'"),
    (('ugv_wall', 0, 'length'), 0, 'ugv_wall[0].length: must be > 0'),
    (('ugv_wall', 0, 'center'), [39.0, 32.0], 'ugv_wall[0].center: UGV wall segment 0 must be inside the border with a 1.0 m margin'),
    (('uav_stack', 'center'), [20.0, 38.0], 'uav_stack.center: the UAV brick stack overlaps UAV wall channel'),
    (('ugv_stack', 'center'), [20.0, 5.0], 'ugv_stack.center: the UGV brick stack overlaps the take-off area'),
    (('ugv_stack',), KeyError, 'ugv_stack: missing key'),
    (('pattern', 'layer1', 0), 'RRGBRG', "pattern.layer1[0]: 'RRGBRG' has 6 bricks, expected 7 (4 R, 2 G, 1 B)"),
    (('pattern', 'layer2', 1), 'RRRRGGG', "pattern.layer2[1]: 'RRRRGGG' has 3 G, 4 R, expected 4 R, 2 G, 1 B"),
    (('pattern', 'layer2', 3), 'OB', "pattern.layer2[3]: 'OB' has 1 B, 1 O, expected 2 O"),
    (('pattern', 'layer1', 2), 'RRRRGGX', "pattern.layer1[2]: unknown brick colour 'X'"),
]


@pytest.mark.parametrize('path,value,expected', CASES)
def test_each_problem_names_its_key(base, path, value, expected):
    mutate(base, path, value)
    probs = problems_of(base)
    assert any(p.startswith(expected) for p in probs), probs


def test_w_problems_map_to_uav_wall_keys(base):
    # rotate channel 2 about its start to 31 deg from channel 1
    c1 = base['uav_wall'][1]
    h1 = c1['heading']
    start2 = np.array(c1['center']) + 2.0 * np.array([math.cos(h1), math.sin(h1)])
    h2 = h1 - math.radians(31.0)
    base['uav_wall'][2] = {'center': (start2 + 2.0 * np.array([math.cos(h2), math.sin(h2)])).tolist(),
                           'heading': h2}
    probs = problems_of(base)
    assert 'uav_wall[2].heading: channel 2 is not at ~90 deg to channel 1 (31.0 deg)' in probs


def test_w_listed_in_wrong_order_is_rejected(base):
    base['uav_wall'] = [dict(c, heading=c['heading'] + math.pi) for c in reversed(base['uav_wall'])]
    probs = problems_of(base)
    assert len(probs) == 1 and probs[0].startswith('uav_wall[0].center: numbering reversed')


def test_adjacent_w_blocks_may_touch_but_not_overlap_elsewhere(base):
    load_arena(base)       # default: adjacent blocks share exact vertices -> no overlap error
    # move channel 3 0.2 m back along channel 2 (still continuous, still only touching at the vertex)
    d = copy.deepcopy(base)
    d['uav_wall'][3]['center'] = [24.2426 - 0.2 * math.cos(-0.785398), 38.0 - 0.2 * math.sin(-0.785398)]
    load_arena(d)
    # a non-adjacent overlap: UGV wall through channel 1
    d = copy.deepcopy(base)
    d['ugv_wall'][0] = {'center': [18.5858, 38.0], 'heading': 2.3, 'length': 3.0}
    assert any(p.startswith('ugv_wall[0].center: UGV wall segment 0 overlaps UAV wall channel 1')
               for p in problems_of(d))


def test_all_problems_collected_one_line_each(base):
    base['frame'] = 'map'
    base['pattern']['layer1'][0] = 'RRGBRG'
    base['uav_start'][2] = [14.5, 4.0, 0.0]
    base['ugv_stack']['center'] = [39.5, 22.0]
    with pytest.raises(ArenaError) as e:
        load_arena(base)
    lines = str(e.value).splitlines()
    assert len(lines) == len(e.value.problems) >= 4
    keys = {ln.split(':')[0] for ln in lines}
    assert {'frame', 'pattern.layer1[0]', 'uav_start[2]', 'ugv_stack.center'} <= keys
    assert validate_arena(base) == e.value.problems


def test_missing_file_and_yaml_error(tmp_path):
    missing = str(tmp_path / 'nope.yaml')
    with pytest.raises(ArenaError) as e:
        load_arena(missing)
    assert str(e.value).startswith(missing + ': cannot read file')
    bad = tmp_path / 'bad.yaml'
    bad.write_text('frame: world\nborder: [[0, 0], [1, 0]\nuav_wall: x\n')
    with pytest.raises(ArenaError) as e:
        load_arena(str(bad))
    assert 'YAML syntax error at line' in str(e.value) and len(e.value.problems) == 1
    empty = tmp_path / 'empty.yaml'
    empty.write_text('')
    assert problems_of(str(empty))[0].startswith('top level: expected a mapping')


def test_cli_check_generate_show(tmp_path, capsys):
    assert arena_tool(['check', DEFAULT]) == 0
    assert capsys.readouterr().out.strip() == 'OK: %s' % DEFAULT
    out = str(tmp_path / 'g.yaml')
    assert arena_tool(['generate', '--seed', '42', '--output', out]) == 0
    assert capsys.readouterr().out.strip() == out
    text = open(out).read()
    assert text.startswith('#') and 'seed: 42' in text.split('\n', 3)[1]
    assert load_arena(out).extra['seed'] == 42
    assert arena_tool(['show', out]) == 0
    shown = capsys.readouterr().out
    assert 'channel 3' in shown and 'UAV stack' in shown
    bad = yaml.safe_load(open(DEFAULT))
    bad['frame'] = 'map'
    bad['pattern']['layer1'][3] = 'O'
    bp = str(tmp_path / 'bad.yaml')
    save_arena(bad, bp)
    assert arena_tool(['check', bp]) == 2
    err = capsys.readouterr().err.splitlines()
    assert "%s: frame: must be 'world', got 'map'" % bp in err
    assert any(ln.startswith('%s: pattern.layer1[3]:' % bp) for ln in err)
    assert arena_tool(['check', str(tmp_path / 'missing.yaml')]) == 2
    assert 'cannot read file' in capsys.readouterr().err
    (tmp_path / 'syn.yaml').write_text('a: [1,\n')
    assert arena_tool(['check', str(tmp_path / 'syn.yaml')]) == 2
    assert 'YAML syntax error' in capsys.readouterr().err


def test_arena_tool_node_runs_without_ros():
    node = os.path.join(REPO, 'nodes', 'arena_tool')
    env = dict(os.environ)
    env.pop('PYTHONPATH', None)
    r = subprocess.run([sys.executable, node, 'check', DEFAULT], capture_output=True, text=True,
                       env=env, timeout=60)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == 'OK: %s' % DEFAULT


def test_structures_inside_border_with_margin():
    a = load_arena(DEFAULT)
    for c in a.channels:
        assert np.min(inside_depth(a.border, c.footprint())) >= K.STRUCTURE_BORDER_MARGIN
