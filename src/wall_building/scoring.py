"""Score a UAV wall: which bricks rest at the pattern positions of the four channels.

**This is the project's approximation, not the official MBZIRC 2020 formula.**  The official
score "was further decreased based on number of mistakes in the given wall pattern using a
rather complicated formula" (paper Sec. 1.2) that is not public.  Here:

* each slot of the pattern (arena.model.Channel.slots) occupied by a brick of the slot's colour
  earns that colour's points (RED 6, GREEN 8, BLUE 10, ORANGE 20; constants.BRICK_TYPES), so a
  perfect wall is 2 layers x (3 x (4*6 + 2*8 + 10) + 2*20) = 380 points;
* mistakes are *reported*, not subtracted: a brick of the wrong colour at a slot, a brick on the
  wall that is not at a pattern position (between slots, across the channel, not at a layer
  height), and every extra brick claiming an occupied slot;
* bricks that are not on the wall (on the ground, in a stack, on the UGV wall) are ignored.

Geometry (world frame, metres, radians).  A brick is *on the wall* of channel c if its centre
projects onto the channel segment (0 <= along <= length from the start, |lateral| <= half the
mouth width 0.195 m) and floor_z <= z <= floor_z + 3 brick heights.  It *rests in layer L* if in
addition |lateral| <= ``lateral_tol`` (0.10 m), |z - (floor_z + 0.1 + 0.2 (L - 1))| <= ``z_tol``
(0.06 m) and its heading is within ``heading_tol`` (20 deg) of the channel's, mod pi.  It is *at
slot k* of that layer when |along - along_k| <= min(``slot_tol``, length_k / 2) with
``slot_tol`` = 0.15 m (half a RED brick, the shortest); slot k is the nearest slot centre.
When several bricks claim one slot, the occupant is the one of the right colour if any, then the
closest to the slot centre, then the first given; the others are mistakes ("occupied twice").
Pass only resting bricks (not ones carried by a UAV).
"""
from collections import OrderedDict
from dataclasses import dataclass
import math
from typing import List, Optional

import numpy as np

from wall_building.arena import constants as K
from wall_building.arena.geometry import line_angle_diff

LATERAL_TOL = 0.10            # [m]
Z_TOL = 0.06                  # [m]
HEADING_TOL = math.radians(20.0)   # [rad]
SLOT_TOL = 0.15               # [m]


@dataclass
class SlotScore:
    """One pattern position and what occupies it.  status: 'correct', 'wrong_colour' or 'empty'."""
    channel: int
    layer: int
    index: int
    colour: str                   # expected colour name
    along: float                  # [m] slot centre from the channel start
    status: str = 'empty'
    brick: Optional[str] = None   # id (or '#i', the position in the input) of the occupant
    brick_colour: Optional[str] = None
    points: int = 0


@dataclass
class ScoreResult:
    """points: total; placed: colour -> layer (1, 2) -> number of correctly placed bricks;
    mistakes: human-readable strings; slots: per-slot table (channel, layer, index order);
    max_points: the score of a perfect wall."""
    points: int
    placed: dict
    mistakes: List[str]
    slots: List[SlotScore]
    max_points: int
    ignored: int = 0              # bricks not on the wall

    @property
    def n_mistakes(self):
        return len(self.mistakes)

    @property
    def n_placed(self):
        return sum(n for per in self.placed.values() for n in per.values())

    def summary(self):
        lines = ['score %d / %d points, %d bricks placed, %d mistakes'
                 % (self.points, self.max_points, self.n_placed, self.n_mistakes)]
        for ch in sorted({s.channel for s in self.slots}):
            for L in sorted({s.layer for s in self.slots}):
                row = [s for s in self.slots if s.channel == ch and s.layer == L]
                cells = ''.join(K.BRICK_TYPES[s.colour].letter if s.status == 'correct' else
                                ('x' if s.status == 'wrong_colour' else '.') for s in row)
                want = ''.join(K.BRICK_TYPES[s.colour].letter for s in row)
                lines.append('  channel %d layer %d: %s (pattern %s)' % (ch, L, cells, want))
        lines.extend('  mistake: ' + m for m in self.mistakes)
        return '\n'.join(lines)


def _read_brick(b, i):
    """(id, colour name, center (3,), heading) from an object, a mapping or a tuple."""
    if isinstance(b, dict):
        get = b.get
    elif isinstance(b, (tuple, list)):
        if len(b) == 3:
            return '#%d' % i, K.colour_name(b[0]), np.asarray(b[1], float)[:3], float(b[2])
        if len(b) == 4:
            return str(b[0]), K.colour_name(b[1]), np.asarray(b[2], float)[:3], float(b[3])
        raise ValueError('brick #%d: expected (colour, center, heading), got %r' % (i, b))
    else:
        def get(k, default=None):
            return getattr(b, k, default)
    colour = get('colour') if get('colour') is not None else get('color')
    center = get('center') if get('center') is not None else get('position')
    heading = get('heading') if get('heading') is not None else get('yaw')
    if colour is None or center is None or heading is None:
        raise ValueError('brick #%d: needs colour, center and heading, got %r' % (i, b))
    bid = get('id') if get('id') is not None else get('name')
    return (str(bid) if bid is not None else '#%d' % i), K.colour_name(colour), \
        np.asarray(center, float)[:3], float(heading)


def score(arena, bricks, lateral_tol=LATERAL_TOL, z_tol=Z_TOL, heading_tol=HEADING_TOL,
          slot_tol=SLOT_TOL):
    """Score bricks (iterable of BrickPose-like objects, dicts or (colour, center xyz, heading) /
    (id, colour, center, heading) tuples; colour as 'RED' or 'R') against arena's pattern."""
    slot_tab = OrderedDict()
    for ch in arena.channels:
        for L in range(1, K.N_LAYERS + 1):
            for s in ch.slots(L):
                slot_tab[(ch.index, L, s.index)] = (s, SlotScore(ch.index, L, s.index, s.colour, s.along))
    claims = {}
    mistakes = []
    ignored = 0
    for i, b in enumerate(bricks):
        bid, colour, p, h = _read_brick(b, i)
        hit = None
        for ch in arena.channels:
            d = p[:2] - ch.start
            along, lat = float(d @ ch.direction), float(d @ ch.lateral)
            if 0.0 <= along <= ch.length and abs(lat) <= 0.5 * ch.mouth_width and \
                    ch.floor_z <= p[2] <= ch.floor_z + (K.N_LAYERS + 1) * K.BRICK_HEIGHT:
                hit = (ch, along, lat)
                break
        if hit is None:
            ignored += 1
            continue
        ch, along, lat = hit
        layer = next((L for L in range(1, K.N_LAYERS + 1) if abs(p[2] - ch.layer_z(L)) <= z_tol), None)
        off = math.degrees(line_angle_diff(h, ch.heading))
        if layer is None or abs(lat) > lateral_tol or off > math.degrees(heading_tol):
            mistakes.append('%s (%s) on channel %d is not resting at a layer position (%.2f m from '
                            'the start, lateral %+.2f m, z %.2f m, %.0f deg off the channel)'
                            % (bid, colour, ch.index, along, lat, p[2], off))
            continue
        slots = [slot_tab[(ch.index, layer, k)][0] for k in range(len(ch.patterns[layer - 1]))]
        k = int(np.argmin([abs(along - s.along) for s in slots]))
        dist = abs(along - slots[k].along)
        if dist > min(slot_tol, 0.5 * slots[k].length):
            mistakes.append('%s (%s) in channel %d layer %d at %.2f m from the start is off the '
                            'pattern positions (nearest slot %d at %.2f m)'
                            % (bid, colour, ch.index, layer, along, k, slots[k].along))
            continue
        claims.setdefault((ch.index, layer, k), []).append((colour != slots[k].colour, dist, i, bid, colour))
    points = 0
    placed = {c: {L: 0 for L in range(1, K.N_LAYERS + 1)} for c in K.COLOURS}
    for key, (slot, row) in slot_tab.items():
        cands = sorted(claims.get(key, []))
        if not cands:
            continue
        wrong, _, _, bid, colour = cands[0]
        row.brick, row.brick_colour = bid, colour
        where = 'channel %d layer %d slot %d' % key
        if wrong:
            row.status = 'wrong_colour'
            mistakes.append('%s (%s) at %s: wrong colour, the pattern wants %s'
                            % (bid, colour, where, slot.colour))
        else:
            row.status = 'correct'
            row.points = K.BRICK_TYPES[colour].points
            points += row.points
            placed[colour][key[1]] += 1
        for _, _, _, bid2, colour2 in cands[1:]:
            mistakes.append('%s (%s) at %s: slot occupied twice (already taken by %s)'
                            % (bid2, colour2, where, bid))
    max_points = sum(K.BRICK_TYPES[s.colour].points for s, _ in slot_tab.values())
    return ScoreResult(points, placed, mistakes, [r for _, r in slot_tab.values()], max_points, ignored)
