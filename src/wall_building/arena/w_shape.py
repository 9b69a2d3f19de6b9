"""The 'W' rule: how the four UAV wall channels are ordered and oriented.

All in the world xy plane [m], headings [rad] counter-clockwise from +x.

A channel (segment) with centre c, heading h and length L runs from ``start = c - L/2 dir(h)`` to
``end = c + L/2 dir(h)``.  Four channels form a W when, in order 0..3, the end of channel i is
within ``W_CONTINUITY_TOL`` (0.35 m) of the start of channel i+1 and adjacent channels are at
90 +- 15 deg, turning alternately (a zigzag).  The joint ("vertex") v_i,i+1 is the midpoint of
end_i and start_i+1.

Numbering rule (a property of the shape only, so a mapper can recover it from detections):

* front direction ``f = unit(midpoint(v01, v23) - v12)``: the side the two lower vertices point
  to, seen from the middle vertex;
* an observer standing in front looks in direction ``-f``; their right-hand direction is
  ``r = (-f)`` rotated by -90 deg (clockwise), i.e. ``r = (-f_y, f_x)``;
* channels are numbered 0..3 by increasing projection of their centres on ``r`` ("left to right
  seen from the front"), and each heading runs along the chain (end_i meets start_i+1).

For the canonical W with axis +x (headings -45, +45, -45, +45 deg, channel 0 starting at the
top left), f = -y and r = +x.  Equivalently, a correctly numbered W turns left, right, left
(+90, -90, +90 deg) at v01, v12, v23.
"""
from dataclasses import dataclass
import itertools
import math

import numpy as np

from .constants import CHANNEL_LENGTH, W_ANGLE_TOL, W_CONTINUITY_TOL
from .geometry import direction, wrap_angle


@dataclass
class WSegment:
    """One straight channel: centre (2,) [m], heading [rad], length [m].

    source_index: position of this segment in the list given to order_w (-1 if unknown)."""
    center: np.ndarray
    heading: float
    length: float = CHANNEL_LENGTH
    source_index: int = -1

    @property
    def start(self):
        return self.center - 0.5 * self.length * direction(self.heading)

    @property
    def end(self):
        return self.center + 0.5 * self.length * direction(self.heading)

    def flipped(self):
        """Same segment with the heading reversed (start and end swapped)."""
        return WSegment(self.center.copy(), wrap_angle(self.heading + math.pi), self.length,
                        self.source_index)


@dataclass(frozen=True)
class WProblem:
    """A violation of the W rule.  channel: index in the given list (-1: the list as a whole);
    field: 'center', 'heading' or '' (the key a file should fix); message: human-readable."""
    channel: int
    field: str
    message: str

    def __str__(self):
        return self.message


def as_segment(obj, index=-1, length=None):
    """WSegment from a WSegment / Channel-like object (.center, .heading, optional .length), a dict
    with keys center/heading/length, a tuple (center, heading[, length]) or (x, y, heading)."""
    if isinstance(obj, WSegment):
        return WSegment(np.asarray(obj.center, float)[:2].copy(), float(obj.heading),
                        float(obj.length if length is None else length), index)
    if isinstance(obj, dict):
        c, h, ln = obj['center'], obj['heading'], obj.get('length')
    elif hasattr(obj, 'center') and hasattr(obj, 'heading'):
        c, h, ln = obj.center, obj.heading, getattr(obj, 'length', None)
    else:
        t = tuple(obj)
        if len(t) in (2, 3) and np.size(t[0]) >= 2:
            c, h, ln = t[0], t[1], (t[2] if len(t) == 3 else None)
        elif len(t) == 3:
            c, h, ln = t[:2], t[2], None
        else:
            raise ValueError('cannot read a segment from %r' % (obj,))
    if length is not None:
        ln = length
    return WSegment(np.asarray(c, dtype=float)[:2].copy(), float(h),
                    float(CHANNEL_LENGTH if ln is None else ln), index)


def vertices(chain):
    """Joints (v01, v12, v23) [m] of an ordered chain of 4 segments: midpoints of end_i, start_i+1."""
    return tuple(0.5 * (chain[i].end + chain[i + 1].start) for i in range(3))


def front_and_right(chain):
    """(f, r): unit front and right-hand directions (2,) of an ordered chain of 4 segments.

    Raises ValueError when the front is undefined (v12 at the midpoint of v01 and v23)."""
    v01, v12, v23 = vertices(chain)
    f = 0.5 * (v01 + v23) - v12
    n = float(np.hypot(f[0], f[1]))
    if n < 1e-6:
        raise ValueError('W front undefined: the middle vertex lies between the outer ones')
    f = f / n
    return f, np.array([-f[1], f[0]])


def _chain_cost(ends, perm, orient):
    cost = 0.0
    for k in range(3):
        i, j = perm[k], perm[k + 1]
        cost += ends[(i, 1 - orient[k], j, orient[k + 1])]
    return cost


def order_w(segments, length=None):
    """Recover the W numbering from four unordered segments.

    segments: 4 items accepted by ``as_segment`` (heading sign arbitrary: taken mod pi).
    length: override every segment's length [m] (default: each segment's own, else 4.0 m).
    Returns a list of 4 WSegment in channel order 0..3 with headings oriented along the chain
    (wrapped to (-pi, pi]) and ``source_index`` = position in ``segments``.  The chain is the
    ordering/orientation minimising the summed end_i -> start_i+1 distances; this does not
    validate the shape (use check_w).  Raises ValueError if not exactly 4 segments.
    """
    segs = [as_segment(s, i, length) for i, s in enumerate(segments)]
    if len(segs) != 4:
        raise ValueError('order_w needs 4 segments, got %d' % len(segs))
    pts = [(s.start, s.end) for s in segs]     # orient 0: as given, 1: flipped
    ends = {}
    for i, j in itertools.permutations(range(4), 2):
        for a in (0, 1):
            for b in (0, 1):
                ends[(i, a, j, b)] = float(np.linalg.norm(pts[i][a] - pts[j][b]))
    best = None
    for perm in itertools.permutations(range(4)):
        if perm[0] > perm[3]:
            continue                       # a chain and its reverse cost the same
        for orient in itertools.product((0, 1), repeat=4):
            # orient[k] == 0: segment perm[k] used as given (start = pts[..][0])
            cost = _chain_cost(ends, perm, orient)
            if best is None or cost < best[0] - 1e-12:
                best = (cost, perm, orient)
    _, perm, orient = best
    chain = [segs[i] if o == 0 else segs[i].flipped() for i, o in zip(perm, orient)]
    chain = [WSegment(s.center, wrap_angle(s.heading), s.length, s.source_index) for s in chain]
    _, r = front_and_right(chain)
    if float(np.dot(chain[0].center, r)) > float(np.dot(chain[3].center, r)):
        chain = [s.flipped() for s in reversed(chain)]
    return chain


def check_w(channels, continuity_tol=W_CONTINUITY_TOL, angle_tol=W_ANGLE_TOL):
    """Problems (list of WProblem, empty if none) of an ordered list of 4 channels against the W rule:
    continuity (end_i within continuity_tol [m] of start_i+1), 90 deg +- angle_tol [rad] between
    adjacent channels, alternating turns, and numbering/direction per the module's rule."""
    try:
        segs = [as_segment(c, i) for i, c in enumerate(channels)]
    except (KeyError, TypeError, ValueError) as e:
        return [WProblem(-1, '', 'cannot read channels: %s' % e)]
    if len(segs) != 4:
        return [WProblem(-1, '', 'expected 4 channels, got %d' % len(segs))]
    problems = []
    turns = []
    for i in range(3):
        a, b = segs[i], segs[i + 1]
        gap = float(np.linalg.norm(a.end - b.start))
        if gap > continuity_tol:
            near = lambda p, q: float(np.linalg.norm(p - q)) <= continuity_tol  # noqa: E731
            if near(a.end, b.end):
                problems.append(WProblem(i + 1, 'heading',
                                         'channel %d points backwards along the W: its end, not its '
                                         'start, meets the end of channel %d (flip the heading by '
                                         '180 deg)' % (i + 1, i)))
                b = segs[i + 1] = b.flipped()      # check the rest as if fixed
            elif i == 0 and near(a.start, b.start):
                problems.append(WProblem(0, 'heading',
                                         'channel 0 points backwards along the W: its start, not its '
                                         'end, meets channel 1 (flip the heading by 180 deg)'))
                a = segs[0] = a.flipped()
            elif near(a.start, b.end):
                problems.append(WProblem(i + 1, 'center',
                                         'channel %d ends where channel %d starts: the channels are '
                                         'listed in reverse order (list them in W order, headings '
                                         'along the chain)' % (i + 1, i)))
                return problems
            else:
                problems.append(WProblem(i + 1, 'center',
                                         'channel %d starts %.2f m from the end of channel %d (max '
                                         '%.2f m): the W is not continuous'
                                         % (i + 1, gap, i, continuity_tol)))
        d = wrap_angle(b.heading - a.heading)
        turns.append(d)
        if abs(abs(d) - 0.5 * math.pi) > angle_tol:
            problems.append(WProblem(i + 1, 'heading',
                                     'channel %d is not at ~90 deg to channel %d (%.1f deg)'
                                     % (i + 1, i, math.degrees(abs(d)))))
    if problems:
        return problems
    for i in range(2):
        if (turns[i] > 0) == (turns[i + 1] > 0):
            problems.append(WProblem(i + 2, 'heading',
                                     'channels %d, %d and %d turn the same way: the chain is not a '
                                     'W zigzag' % (i, i + 1, i + 2)))
    if problems:
        return problems
    try:
        _, r = front_and_right(segs)
    except ValueError as e:
        return [WProblem(-1, '', str(e))]
    if float(np.dot(segs[0].center, r)) > float(np.dot(segs[3].center, r)):
        problems.append(WProblem(0, 'center',
                                 'numbering reversed: seen from the front (the side the vertices '
                                 'v01 and v23 point to) channel 0 must be the leftmost; list the '
                                 'channels in the opposite order with headings flipped by 180 deg'))
    return problems


def canonical_w(center=(0.0, 0.0), axis=0.0, length=CHANNEL_LENGTH, gap=0.0):
    """Four correctly numbered WSegments of a W with its axis (the direction from channel 0 toward
    channel 3) at heading axis [rad]; gap [m] between end_i and start_i+1 along the axis.  The W
    centre (halfway between v12 and midpoint(v01, v23)) is placed at center [m].  Channel headings
    are axis - 45, + 45, - 45, + 45 deg; the front is at axis - 90 deg."""
    center = np.asarray(center, dtype=float)[:2]
    hs = [axis - math.pi / 4, axis + math.pi / 4, axis - math.pi / 4, axis + math.pi / 4]
    ax = direction(axis)
    p = np.zeros(2)
    starts = []
    for h in hs:
        starts.append(p.copy())
        p = p + length * direction(h) + gap * ax
    segs = [WSegment(starts[i] + 0.5 * length * direction(hs[i]), wrap_angle(hs[i]), length, i)
            for i in range(4)]
    v01, v12, v23 = vertices(segs)
    offset = center - 0.5 * (v12 + 0.5 * (v01 + v23))     # W centre: halfway between the rows
    for s in segs:
        s.center = s.center + offset
    return segs
