"""The W ordering rule: order_w recovers the numbering from unordered detections; check_w flags
violations."""
import math

import numpy as np
import pytest

from wall_building.arena.w_shape import (WSegment, canonical_w, check_w, front_and_right, order_w,
                                         vertices)
from wall_building.arena.geometry import wrap_angle


def same_heading(a, b, tol=1e-6):
    return abs(wrap_angle(a - b)) < tol


def transform(segs, angle, shift, mirror=None):
    """Rigid transform (and optional mirror 'x' or 'y' before it) of segments as (center, heading)."""
    out = []
    R = np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])
    for s in segs:
        c, h = s.center.copy(), s.heading
        if mirror == 'x':
            c, h = np.array([-c[0], c[1]]), math.pi - h
        elif mirror == 'y':
            c, h = np.array([c[0], -c[1]]), -h
        out.append(WSegment(R @ c + shift, wrap_angle(h + angle), s.length))
    return out


def test_canonical_w_front_right_and_headings():
    w = canonical_w((0.0, 0.0), 0.0)
    f, r = front_and_right(w)
    assert np.allclose(f, [0, -1]) and np.allclose(r, [1, 0])
    assert [round(math.degrees(s.heading)) for s in w] == [-45, 45, -45, 45]
    assert [s.center[0] for s in w] == sorted(s.center[0] for s in w)
    for i in range(3):
        assert np.linalg.norm(w[i].end - w[i + 1].start) < 1e-9
    assert check_w(w) == []


def test_order_w_recovers_rotated_translated_shuffled_flipped():
    rng = np.random.default_rng(1)
    base = canonical_w((0.0, 0.0), 0.0)
    for trial in range(200):
        angle = rng.uniform(-math.pi, math.pi)
        truth = transform(base, angle, rng.uniform(-30, 30, size=2))
        perm = rng.permutation(4)
        given = []
        for k in perm:
            s = truth[k]
            h = s.heading + (math.pi if rng.random() < 0.5 else 0.0)   # detections: heading mod pi
            given.append((s.center.tolist(), h))
        got = order_w(given)
        for i in range(4):
            assert got[i].source_index == list(perm).index(i)
            assert np.allclose(got[i].center, truth[i].center)
            assert same_heading(got[i].heading, truth[i].heading), (trial, i)
        assert check_w(got) == []


def test_order_w_with_noise_and_vertex_gaps():
    rng = np.random.default_rng(2)
    for trial in range(100):
        truth = canonical_w(rng.uniform(0, 40, size=2), rng.uniform(-math.pi, math.pi), gap=0.15)
        given = [WSegment(s.center + rng.normal(0, 0.05, 2), s.heading + math.radians(rng.normal(0, 2)))
                 for s in truth]
        order = rng.permutation(4)
        got = order_w([given[k] for k in order])
        assert [order[g.source_index] for g in got] == [0, 1, 2, 3]
        for g, t in zip(got, truth):
            assert abs(wrap_angle(g.heading - t.heading)) < math.radians(10)


@pytest.mark.parametrize('mirror', ['x', 'y'])
def test_mirrored_w_is_numbered_by_its_own_front(mirror):
    """A mirror image is numbered by the rule, not by the original labels: mirroring across the
    axis' normal (x) or the axis (y) swaps left and right, so the old channel 3 becomes channel 0."""
    truth = canonical_w((5.0, 7.0), 0.3)
    mirrored = transform(truth, 0.0, np.zeros(2), mirror)
    got = order_w(list(reversed(mirrored)))
    assert check_w(got) == []
    for i in range(4):
        assert np.allclose(got[i].center, mirrored[3 - i].center)
    # and the original labelling of the mirrored shape violates the rule
    probs = check_w(mirrored)
    assert probs and any('reverse' in p.message or 'backwards' in p.message for p in probs)


def test_correct_numbering_turns_left_right_left():
    rng = np.random.default_rng(3)
    for _ in range(50):
        w = order_w(transform(canonical_w(), rng.uniform(-4, 4), rng.uniform(-9, 9, 2)))
        turns = [wrap_angle(w[i + 1].heading - w[i].heading) for i in range(3)]
        assert turns[0] > 0 and turns[1] < 0 and turns[2] > 0


def test_check_w_reports_wrong_angle_with_value():
    w = canonical_w()
    # rotate channel 2 about its start so it is at 31 deg to channel 1 but still continuous
    s2 = w[2]
    h = w[1].heading - math.radians(31.0)
    w[2] = WSegment(s2.start + 2.0 * np.array([math.cos(h), math.sin(h)]), h)
    probs = check_w(w)
    msgs = [(p.channel, p.field, p.message) for p in probs]
    assert (2, 'heading', 'channel 2 is not at ~90 deg to channel 1 (31.0 deg)') in msgs


def test_check_w_reports_gap_reversed_list_and_flipped_heading():
    w = canonical_w()
    gapped = list(w)
    gapped[3] = WSegment(w[3].center + 0.5 * np.array([1.0, 0.0]), w[3].heading)
    probs = check_w(gapped)
    assert [(p.channel, p.field) for p in probs] == [(3, 'center')]
    assert 'not continuous' in probs[0].message and '0.50 m' in probs[0].message
    # small gap within the 0.35 m tolerance is fine
    ok = list(w)
    ok[3] = WSegment(w[3].center + np.array([0.25, 0.0]), w[3].heading)
    assert check_w(ok) == []
    # listed backwards, headings unchanged
    probs = check_w(list(reversed(w)))
    assert len(probs) == 1 and 'reverse order' in probs[0].message
    # whole chain reversed (order and headings): a chain, but numbered right to left
    probs = check_w([s.flipped() for s in reversed(w)])
    assert len(probs) == 1 and probs[0].channel == 0 and 'numbering reversed' in probs[0].message
    # one heading flipped
    fl = list(w)
    fl[2] = w[2].flipped()
    probs = check_w(fl)
    assert [(p.channel, p.field) for p in probs] == [(2, 'heading')]
    assert 'backwards' in probs[0].message


def test_check_w_rejects_non_zigzag_chain():
    # four 4 m channels each turning left by 90 deg: a continuous square, not a W
    hs = [0.0, math.pi / 2, math.pi, -math.pi / 2]
    p = np.zeros(2)
    segs = []
    for h in hs:
        d = np.array([math.cos(h), math.sin(h)])
        segs.append(WSegment(p + 2 * d, h))
        p = p + 4 * d
    probs = check_w(segs)
    assert probs and all('turn the same way' in p.message for p in probs)


def test_check_w_wrong_count():
    assert 'expected 4 channels' in check_w(canonical_w()[:3])[0].message
    with pytest.raises(ValueError):
        order_w(canonical_w()[:3])


def test_vertices_of_canonical_w():
    v01, v12, v23 = vertices(canonical_w((0.0, 0.0), 0.0))
    assert abs(v01[1] - v23[1]) < 1e-9 and v12[1] > v01[1]
    assert abs(v12[1] - v01[1] - 4 / math.sqrt(2)) < 1e-9
