"""Random arena generator: every seed valid, deterministic, varied (its speed: scripts/bench)."""
import math

import numpy as np
import pytest
import yaml

from wall_building.arena import GenerationError, generate_arena, load_arena
from wall_building.arena.loader import dump_arena_yaml
from wall_building.arena.geometry import edge_normals, inside_depth
from wall_building.arena.w_shape import check_w, order_w


def test_1000_seeds_are_valid():
    for seed in range(1000):
        d = generate_arena(seed, verify=False)
        a = load_arena(d)                      # raises ArenaError listing the problems
        assert a.extra['seed'] == seed


def test_deterministic_per_seed_and_seeds_differ():
    assert generate_arena(5) == generate_arena(5)
    a, b = generate_arena(5), generate_arena(6)
    assert a['uav_wall'] != b['uav_wall'] and a['uav_stack'] != b['uav_stack']


def test_yaml_text_round_trips_exactly():
    d = generate_arena(11)
    assert yaml.safe_load(dump_arena_yaml(d, 'seed 11')) == d


def test_layouts_are_varied_and_patterns_random():
    axes, edges, patterns = [], set(), set()
    for seed in range(200):
        a = load_arena(generate_arena(seed, verify=False))
        w = a.channels
        axes.append(math.atan2(*(w[3].end - w[0].start)[::-1]))
        # take-off area lies along the border: its nearest corners are ~1 m (inset) from the net
        depth = inside_depth(a.border, a.takeoff_polygon())
        assert 0.9 <= float(np.min(depth)) <= 1.1
        pts, normals = edge_normals(a.border)
        edges.add(int(np.argmin([np.min((a.takeoff_polygon() - p) @ n) for p, n in zip(pts, normals)])))
        for layer in ('layer1', 'layer2'):
            for c in range(3):
                p = a.pattern[layer][c]
                assert sorted(p) == sorted('RRRRGGB')
                patterns.add(p)
            assert a.pattern[layer][3] == 'OO'
        # W order is recoverable from the unordered channels
        got = order_w([(c.center, c.heading + math.pi) for c in reversed(w)])
        assert [g.source_index for g in got] == [3, 2, 1, 0]
        assert check_w(got) == []
        # UAV starts spread in the take-off area
        assert all(a.takeoff_area.contains(np.array(s[:2]), 0.5) for s in a.uav_start)
    hist, _ = np.histogram(axes, bins=8, range=(-math.pi, math.pi))
    assert np.all(hist > 0), hist
    assert edges == {0, 1, 2, 3}
    assert len(patterns) == 105          # all 7! / (4! 2! 1!) arrangements of RRRRGGB occur


def test_custom_convex_border():
    hexagon = [[30 * math.cos(k * math.pi / 3), 30 * math.sin(k * math.pi / 3)] for k in range(6)]
    for seed in range(20):
        a = load_arena(generate_arena(seed, border=hexagon))
        assert len(a.border) == 6


def test_too_small_border_raises_clear_error():
    with pytest.raises(GenerationError) as e:
        generate_arena(1, size=(22.0, 14.0), max_attempts=50, max_restarts=3)
    assert 'no arena layout found' in str(e.value)
