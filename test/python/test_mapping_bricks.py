"""Brick part of the topological mapper (paper Sec. 5.5, 8.1) on constructed brick hypotheses:
each step and each robustness case, with clear failures instead of a wrong stack."""
import math
from collections import Counter

import numpy as np
import pytest

from wall_building.arena import generate_arena, load_arena
from wall_building.arena.geometry import line_angle_diff, wrap_angle
from wall_building.mapping import (BRICK_TYPE_IDS, TYPE_OF_COLOUR, MapChannel, MapObject, MappingError,
                                   load_mapping_params, with_changes)
from wall_building.mapping.bricks_topology import (Brick, BrickDiagnostics, filter_bricks,
                                                   group_bricks, map_bricks, split_stacks)
from wall_building.mapping.robust import iterative_median, pca2
from wall_building.arena.constants import UAV_STACK_ROWS
from wall_building.mapping.stack_choice import cluster_cues
from wall_building.mapping.stack_rows import fit_rows, row_offsets

PARAMS = load_mapping_params()
P = PARAMS.bricks


def obj(colour, xy, z=0.1, h=0.0, corrections=8):
    return MapObject(0, TYPE_OF_COLOUR[colour], np.array([xy[0], xy[1], z]), h, 0.3, corrections)


def layout(seed=0):
    return load_arena(generate_arena(seed))


def hyps(bricks, rng, sigma=0.05, corrections=(6, 15), heading_sigma=0.05, top_only=False):
    """One hypothesis per brick (BrickPose list) with noise; top_only keeps the top of each pillar."""
    if top_only:
        tops = {}
        for b in bricks:
            k = (round(b.center[0], 2), round(b.center[1], 2))
            if k not in tops or b.center[2] > tops[k].center[2]:
                tops[k] = b
        bricks = list(tops.values())
    return [obj(b.colour, b.center[:2] + rng.normal(0, sigma, 2), b.center[2],
                b.heading + rng.normal(0, heading_sigma), int(rng.integers(*corrections)))
            for b in bricks]


def scene(seed=0, rng=None, ugv=True):
    arena = layout(seed)
    rng = rng or np.random.default_rng(seed)
    objs = hyps(arena.uav_bricks(), rng)
    if ugv:
        objs += hyps(arena.ugv_bricks(), rng, top_only=True)
    return arena, objs


def check_stack(stack, lines, arena, pos=0.25):
    st = arena.uav_stack
    assert np.hypot(*(stack.center - st.center)) < pos
    assert abs(wrap_angle(stack.heading - st.heading)) < math.radians(3)   # rows on the right side
    u = np.array([math.cos(st.heading), math.sin(st.heading)])
    v = np.array([-u[1], u[0]])
    for ln in lines:
        truth = np.mean([b.center[:2] for b in arena.uav_bricks() if b.colour == ln.colour], axis=0)
        assert abs((ln.center - truth) @ v) < 0.15, ln.colour        # across the rows: its row
        assert line_angle_diff(ln.heading, st.heading) < math.radians(3)


# --- steps -----------------------------------------------------------------------------------

def test_group_bricks_votes_on_colour():
    objs = [obj('GREEN', (0, 0), corrections=9), obj('BLUE', (0.1, 0.05), corrections=4),
            obj('RED', (0.67, 0), corrections=6)]
    g = sorted(group_bricks(objs, P.same_brick_distance), key=lambda b: b.xy[0])
    assert len(g) == 2
    assert g[0].votes == {'GREEN': 10, 'BLUE': 5} and g[0].colour == 'GREEN'
    assert g[0].corrections == 14 and g[0].share == pytest.approx(10 / 15)
    assert np.allclose(g[0].xy, [0.5 / 15, 0.25 / 15])


def test_filter_bricks_reasons():
    ch = MapChannel(0, np.array([10.0, 0.0]), 0.0, 4.0)
    bs = [Brick(np.array([0.0, 0.0]), 0.1, 0.0, {'RED': 6}, [0]),       # 5 corrections
          Brick(np.array([0.0, 5.0]), 1.9, 0.0, {'RED': 9}, [1]),       # on the wall, seen by depth
          Brick(np.array([11.0, 1.4]), 0.1, 0.0, {'RED': 9}, [2]),      # projected from the wall
          Brick(np.array([30.0, 1.0]), 0.1, 0.0, {'RED': 9}, [3]),      # take-off area false positive
          Brick(np.array([0.0, 9.0]), 0.7, 0.0, {'RED': 9}, [4])]       # top of a UGV pillar: kept
    dropped = Counter()
    keep = filter_bricks(bs, P, [ch], [[[29, 0], [31, 0], [31, 2], [29, 2]]], dropped)
    assert [b.members for b in keep] == [[4]]
    assert dropped == {'few corrections': 1, 'too high (on the wall)': 1, 'near a wall channel': 1,
                       'in an exclusion zone': 1}


def test_iterative_median_removes_outliers_and_converges():
    rng = np.random.default_rng(0)
    xy = np.concatenate([rng.normal([10, 10], 1.0, (40, 2)), rng.normal([19, 10], 0.3, (15, 2)),
                         [[40, 40]]])
    r = iterative_median(xy, 8.0, 10, 0.01)
    assert r.converged and 1 < r.iterations <= 10
    assert np.hypot(*(r.median - [10, 10])) < 0.6
    assert not r.keep[-1] and r.keep[:40].all()
    one = iterative_median(xy, 8.0, 1, 1e-9)          # iteration limit reached
    assert not one.converged and one.iterations == 1
    with pytest.raises(ValueError):
        iterative_median(np.zeros((0, 2)), 8.0, 10, 0.01)


def test_split_stacks_picks_the_wider_uav_stack():
    for seed in range(5):
        arena, objs = scene(seed)
        bricks = group_bricks(objs, P.same_brick_distance)
        xy = np.array([b.xy for b in bricks])
        diag = BrickDiagnostics()
        idx = split_stacks(xy, P, diag)
        assert set(idx) == {k for k, b in enumerate(bricks) if arena.uav_stack.contains(b.xy, -0.3)}
        w = diag.widths
        assert w[diag.uav_cluster] > 2 * w[1 - diag.uav_cluster]     # PCA minor std (Fig. 22a)


SCATTERED_SEEDS = [0, 2, 7, 8]      # seeds whose two clusters are within x1.3 in width


def scattered_ugv_scene(seed):
    """The UAV stack and the UGV pillar tops, each top also seen at 5 places scattered by 0.9 m
    (the simulated detector's UGV hypotheses, evaluate_mapping seed 1): the two clusters are
    about equally wide."""
    arena = layout(seed)
    rng = np.random.default_rng(seed)
    tops = hyps(arena.ugv_bricks(), rng, top_only=True)
    ghosts = [obj(BRICK_TYPE_IDS[o.type], o.position[:2] + rng.normal(0, 0.9, 2)) for o in tops
              for _ in range(5)]
    return arena, hyps(arena.uav_bricks(), rng) + tops + ghosts


@pytest.mark.parametrize('seed', SCATTERED_SEEDS)
def test_scattered_ugv_stack_as_wide_as_the_uav_stack(seed):
    """Paper Sec. 5.5 picks the wider cluster; here both are ~1.1 m wide (PCA minor std), the
    old width rule refused the map.  The colour layout (rows along the UAV stack, one pillar per
    colour along the UGV stack) and the colour counts (Sec. 1.2) tell them apart."""
    arena, objs = scattered_ugv_scene(seed)
    bricks = group_bricks(objs, P.same_brick_distance)
    xy = np.array([b.xy for b in bricks])
    diag = BrickDiagnostics()
    idx = split_stacks(xy, P, diag, [b.colour for b in bricks])
    assert max(diag.widths) < 1.3 * min(diag.widths)                # the ambiguous case
    uav = {k for k, b in enumerate(bricks) if arena.uav_stack.contains(b.xy, -0.3)}
    assert uav <= set(idx) and len(set(idx) - uav) <= 2
    ch = diag.stack_choice
    k = diag.uav_cluster
    assert ch.cues[k].layout > 0.5 > -0.3 > ch.cues[1 - k].layout
    assert ch.cues[k].colours > ch.cues[1 - k].colours
    check_stack(*map_bricks(objs, P), arena)


def test_stack_cues_of_the_ideal_layouts():
    """Layout score ~ +1 for the UAV stack's colour rows, ~ -1 for the UGV pillars; the colour
    log-likelihood ratios are the compositions' KL divergences (+0.22 / -0.23 nats)."""
    arena = layout(9)
    uav = [(b.center[:2], b.colour) for b in arena.uav_bricks()]
    tops = {}
    for b in arena.ugv_bricks():
        tops[(round(b.center[0], 2), round(b.center[1], 2))] = b
    ugv = [(b.center[:2], b.colour) for b in tops.values()]
    cu = cluster_cues(np.array([p for p, _ in uav]), [c for _, c in uav])
    cg = cluster_cues(np.array([p for p, _ in ugv]), [c for _, c in ugv])
    assert cu.n == 46 and cg.n == 8
    assert cu.layout > 0.9 and cg.layout < -0.9
    assert cu.colours == pytest.approx(0.218, abs=0.01) and cg.colours == pytest.approx(-0.234, abs=0.01)
    assert cu.size > 3 * cg.size


def _rows_and_red_blob(blob_size):
    """The UAV stack's six colour rows (8 x 4 m) and an all-RED blob of blob_size (x, y) [m]."""
    rng = np.random.default_rng(3)
    rows = [obj(c, (x, y)) for y, c in ((0, 'RED'), (0.67, 'RED'), (1.33, 'GREEN'), (2, 'GREEN'),
                                        (2.67, 'BLUE'), (3.33, 'ORANGE')) for x in np.arange(0, 8, 0.67)]
    blob = [obj('RED', (30 + x + rng.normal(0, 0.02), y + rng.normal(0, 0.02)))
            for x in np.arange(0, blob_size[0], 0.6) for y in np.arange(0, blob_size[1], 0.6)]
    return rows + blob


def test_a_disagreeing_stack_cue_is_reported():
    """Same size; the colour counts (all RED: the UAV stack's majority colour) vote for the blob,
    the colour rows for the stack: the layout counts twice and wins, the disagreement is named."""
    diag = BrickDiagnostics()
    stack, _ = map_bricks(_rows_and_red_blob((8, 4)), P, diag=diag)
    assert diag.stack_choice.votes['size'] == 0 and diag.stack_choice.disagreeing == ('colours',)
    assert stack.center[0] < 10
    assert any('colours disagreed' in w for w in diag.warnings)


def test_layout_against_size_and_colours_refuses_the_map():
    """A larger all-RED blob: size and colours vote for it, the colour rows for the stack: a tie."""
    diag = BrickDiagnostics()
    with pytest.raises(MappingError, match=r'cannot tell the UAV stack from the UGV stack \(the cues disagree'):
        map_bricks(_rows_and_red_blob((9, 5.5)), P, diag=diag)
    v = diag.stack_choice.votes
    assert v['size'] == v['colours'] == -v['layout'] != 0


def test_two_stacks_of_equal_width_fail_clearly():
    rng = np.random.default_rng(1)
    a = [obj('RED', (x, y)) for x in np.arange(0, 8, 0.67) for y in np.arange(0, 4, 0.67)]
    b = [obj('RED', (x, y)) for x in np.arange(20, 26, 0.67) for y in np.arange(0, 4, 0.67)]
    objs = [MapObject(0, o.type, o.position + [*rng.normal(0, 0.03, 2), 0], 0.0, 0.3, 8) for o in a + b]
    with pytest.raises(MappingError, match='cannot tell the UAV stack from the UGV stack'):
        map_bricks(objs, P)


def test_all_bricks_in_one_cluster_is_the_uav_stack():
    arena, objs = scene(2, ugv=False)
    diag = BrickDiagnostics()
    stack, lines = map_bricks(objs, P, diag=diag)
    assert any('one stack' in w for w in diag.warnings)
    check_stack(stack, lines, arena)
    assert {ln.colour for ln in lines} == {'RED', 'GREEN', 'BLUE', 'ORANGE'}


def test_one_cluster_too_big_for_a_stack_fails_clearly():
    # the UGV stack right next to the UAV stack: one blob, larger than 8 x 4 m
    a = [obj('RED', (x, y)) for x in np.arange(0, 8, 0.67) for y in np.arange(0, 4, 0.67)]
    b = [obj('GREEN', (x, y)) for x in np.arange(8.6, 14, 0.67) for y in np.arange(0, 4, 0.67)]
    with pytest.raises(MappingError, match='more than the 8 x 4 m stack'):
        map_bricks(a + b, with_changes(PARAMS, bricks={'stack_size_tolerance': 1.0}).bricks)


def test_too_few_bricks_fail_clearly():
    arena, objs = scene(3)
    with pytest.raises(MappingError, match='only 0 bricks left'):
        map_bricks([MapObject(0, o.type, o.position, o.heading, 0.3, 5) for o in objs], P)


# --- whole brick map and robustness cases ------------------------------------------------------

def test_map_bricks_lines_and_stack_polygon():
    for seed in range(5):
        arena, objs = scene(seed)
        stack, lines = map_bricks(objs, P)
        check_stack(stack, lines, arena)
        counts = {ln.colour: ln.count for ln in lines}
        assert counts == {'RED': 24, 'GREEN': 12, 'BLUE': 6, 'ORANGE': 4}
        red = next(ln for ln in lines if ln.colour == 'RED')
        assert red.length == pytest.approx(8 - 8 / 12, abs=0.2)
        assert np.allclose(stack.size, [8 - 8 / 12 + 0.8, 4 - 4 / 6 + 0.8], atol=0.2)
        poly = stack.polygon()
        assert all(arena.uav_stack.contains(c, -0.6) for c in poly)


def test_wrong_orientations_and_ugv_stack_do_not_turn_the_stack():
    rng = np.random.default_rng(4)
    arena, objs = scene(4, rng)
    for o in objs[::5]:
        o.heading += math.pi / 2                       # Fig. 11: some bricks turned by 90 deg
    check_stack(*map_bricks(objs, P), arena)


def test_blue_read_as_green_is_relabelled():
    rng = np.random.default_rng(5)
    arena = layout(5)
    objs = []
    for b in arena.uav_bricks():
        o = hyps([b], rng)[0]
        if b.colour == 'BLUE':                         # 60 % of the detections said GREEN
            objs.append(obj('GREEN', o.position[:2], corrections=11))
            objs.append(obj('BLUE', o.position[:2] + 0.05, corrections=7))
        else:
            objs.append(o)
    diag = BrickDiagnostics()
    stack, lines = map_bricks(objs, P, diag=diag)
    assert any('6 GREEN-labelled brick(s) lie in a BLUE row: counted as BLUE' in w for w in diag.warnings)
    check_stack(stack, lines, arena)
    assert {ln.colour: ln.count for ln in lines} == {'RED': 24, 'GREEN': 12, 'BLUE': 6, 'ORANGE': 4}


def test_blue_always_read_as_green_is_reported():
    """Every BLUE brick labelled GREEN: the layout still puts the BLUE line on the BLUE row."""
    rng = np.random.default_rng(6)
    arena = layout(6)
    objs = [obj('GREEN' if b.colour == 'BLUE' else b.colour, b.center[:2] + rng.normal(0, 0.05, 2),
                h=b.heading) for b in arena.uav_bricks()]
    diag = BrickDiagnostics()
    stack, lines = map_bricks(objs, P, diag=diag)
    check_stack(stack, lines, arena)
    assert {ln.colour: ln.count for ln in lines} == {'RED': 24, 'GREEN': 12, 'BLUE': 6, 'ORANGE': 4}
    assert any('6 GREEN-labelled brick(s) lie in a BLUE row' in w for w in diag.warnings)


def _stack_local(arena, objs):
    st = arena.uav_stack
    return st.to_local(np.array([o.position[:2] for o in objs]))


def test_row_fit_survives_whole_rows_misread_and_a_displaced_colour():
    """evaluate_mapping seed 2: a GREEN row read RED, the BLUE row mostly GREEN, the ORANGE row
    mostly BLUE and seen 0.6 m outward.  The per-label means of the old mapper were up to 0.8 m
    off across the rows; the fitted layout keeps every line on its row (< 0.15 m)."""
    arena = layout(11)
    rng = np.random.default_rng(11)
    st = arena.uav_stack
    v = np.array([-math.sin(st.heading), math.cos(st.heading)])
    rows = sorted({round(float(x), 2) for x in _stack_local(arena, [obj('RED', b.center[:2]) for b in
                                                                   arena.uav_bricks()])[:, 1]})
    objs = []
    for b in arena.uav_bricks():
        across = float(st.to_local(b.center[:2])[1])
        label, xy = b.colour, b.center[:2] + rng.normal(0, 0.08, 2)
        if b.colour == 'GREEN' and abs(across - rows[3]) < 0.1:
            label = 'RED'                                     # a whole GREEN row read as RED
        elif b.colour == 'BLUE' and rng.random() < 0.7:
            label = 'GREEN'
        elif b.colour == 'ORANGE':
            label = 'BLUE' if rng.random() < 0.6 else 'ORANGE'
            xy = xy + 0.3 * v * np.sign(across)               # seen off its row, outward
        objs.append(obj(label, xy, h=b.heading + rng.normal(0, 0.03)))
    check_stack(*map_bricks(objs, P), arena)


def test_row_fit_orientation_and_outliers():
    """The fitted layout flips with the colours; a brick off every row is in no line."""
    offs = row_offsets()
    assert np.allclose(offs, [-5 / 3, -1, -1 / 3, 1 / 3, 1, 5 / 3])
    cols = [c for c, _ in UAV_STACK_ROWS]
    across = np.concatenate([np.full(4, o) for o in offs]) + 0.4
    votes = [{cols[i // 4]: 10} for i in range(len(across))]
    f = fit_rows(across, votes, P)
    assert f.flip == 1 and f.shift == pytest.approx(0.4, abs=0.02) and list(f.rows) == [i // 4 for i in range(24)]
    r = fit_rows(-across, votes, P)                          # mirrored: the layout flips
    assert r.flip == -1 and r.shift == pytest.approx(-0.4, abs=0.02)
    assert r.colour_across('ORANGE') == pytest.approx(-5 / 3 - 0.4, abs=0.02)
    out = fit_rows(np.append(across, 0.4 + 5 / 3 + 0.5), votes + [{'RED': 5}], P)
    assert out.rows[-1] == -1 and list(out.rows[:-1]) == list(f.rows)


def test_false_positives_at_takeoff_and_under_the_waiting_uav():
    arena, objs = scene(7)
    rng = np.random.default_rng(7)
    take = arena.takeoff_area
    # many one-off detections (few corrections) and a few persistent ones on the white rectangle
    for _ in range(80):
        xy = take.center + rng.uniform(-0.5, 0.5, 2) * take.size[0] * np.array([1, 0.25])
        objs.append(obj(str(rng.choice(['RED', 'GREEN', 'BLUE'])), xy, corrections=int(rng.integers(0, 4))))
    wait = np.array(arena.uav_start[1][:2])
    objs += [obj('RED', wait + rng.normal(0, 0.3, 2), z=0.3, corrections=12) for _ in range(6)]
    diag = BrickDiagnostics()
    check_stack(*map_bricks(objs, P, exclusions=[arena.takeoff_polygon()], diag=diag), arena)
    assert diag.dropped['in an exclusion zone'] >= 1 and diag.dropped['few corrections'] >= 60
    assert not any(take.contains(diag.bricks[k].xy, -1.0) for k in diag.stack)
    # without the take-off zone the persistent false positives form the second GMM cluster or are
    # dropped as outliers; the stack is still right
    check_stack(*map_bricks(objs, P), arena)


def test_bricks_left_on_the_wall_by_an_earlier_restart():
    arena, objs = scene(8)
    chans = [MapChannel(c.index, c.center, c.heading, c.length) for c in arena.channels]
    rng = np.random.default_rng(8)
    on_wall = [s for c in arena.channels[:3] for s in c.slots(1)][:12]
    for s in on_wall:
        objs.append(obj(s.colour, s.center[:2] + rng.normal(0, 0.5, 2), 0.1, s.heading, 10))   # projected
        objs.append(obj(s.colour, s.center[:2], s.center[2], s.heading, 10))                   # depth
    diag = BrickDiagnostics()
    stack, lines = map_bricks(objs, P, chans, diag=diag)
    check_stack(stack, lines, arena)
    assert diag.dropped['near a wall channel'] >= 6 and diag.dropped['too high (on the wall)'] >= 6
    assert {ln.colour: ln.count for ln in lines} == {'RED': 24, 'GREEN': 12, 'BLUE': 6, 'ORANGE': 4}


def test_pca_stds():
    xy = np.array([[x, y] for x in np.linspace(-4, 4, 50) for y in (-1, 1)])
    mean, std, axes = pca2(xy)
    assert np.allclose(mean, 0) and std[0] > std[1] == pytest.approx(1.0)
    assert abs(axes[0][0]) == pytest.approx(1.0)
