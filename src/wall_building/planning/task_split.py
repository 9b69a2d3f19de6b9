"""Deterministic split of the wall-building task among the three UAVs (paper Sec. 4, 4.2), ROS-free.

Every UAV computes the same split from the same arena map (the map shared by the scanning UAV):
the result is a pure function of the map's numbers and of SplitParams (no clocks, no randomness,
no dict-order dependence).

* Channels 0, 1, 2 go to UAV1, UAV2, UAV3; each UAV's plan is the bricks of its channel in pattern
  order from the channel's start end, layer 1 then layer 2.
* The UAV stack is divided in three equal parts along its long side.  UAV1 and UAV3 take the two
  outer parts and grasp from the outer ends progressing to the middle; UAV2 takes the middle part
  and grasps from its middle outwards.  UAV1 and UAV3 swap parts when that shortens the sum of
  their stack-part-to-channel distances.  Grasp positions lie on the mapped line of the wanted
  colour, evenly spread over the UAV's part (one per brick of that colour in its plan).
* Flight altitudes between stack and channel: 3.0 / 4.0 / 5.0 m for UAV1..3.
* The ORANGE channel (3): its bricks are appended to one UAV's plan (``orange_carrier``, default
  UAV2, which the paper flies after UAV1 and UAV3 have finished) and become eligible once the
  other channels (``after_channels``) are done; one UAV carries the 1.8 m, 2 kg brick (a
  cooperative two-UAV carry is a later step).

Units: metres, radians, kilograms; frame: world.
"""
from dataclasses import dataclass, field, fields
import hashlib
import json
import math
from typing import Dict, List, Tuple

import numpy as np

from ..arena import constants as K
from ..arena.model import slot_layout

STACK_PARTS = 3


@dataclass(frozen=True)
class MapLine:
    """A mapped line segment: centre (x, y) [m], heading [rad], length [m] (a wall channel from its
    start end to its end end, or the line along one brick colour in the stack)."""
    center: Tuple[float, float]
    heading: float
    length: float

    @property
    def direction(self):
        return np.array([math.cos(self.heading), math.sin(self.heading)])

    def point(self, t):
        """(2,) point at signed distance t [m] from the centre along the heading."""
        return np.asarray(self.center, float) + t * self.direction

    @property
    def start(self):
        return self.point(-0.5 * self.length)

    def to_dict(self):
        return {'center': [float(self.center[0]), float(self.center[1])],
                'heading': float(self.heading), 'length': float(self.length)}

    @classmethod
    def from_dict(cls, d, what='line'):
        try:
            c = [float(v) for v in d['center']]
            line = cls((c[0], c[1]), float(d['heading']), float(d['length']))
        except (KeyError, TypeError, ValueError, IndexError) as e:
            raise ValueError('%s: expected {center: [x, y], heading, length}: %s' % (what, e))
        if len(c) != 2 or not all(math.isfinite(v) for v in (*c, line.heading, line.length)) \
                or line.length <= 0.0:
            raise ValueError('%s: non-finite value or length <= 0: %r' % (what, d))
        return line


@dataclass
class MissionMap:
    """The inputs of the split (what the arena map carries): channels (4 MapLine in W order,
    3 = ORANGE), brick_lines {colour name: MapLine} (RED, GREEN, BLUE required, ORANGE
    optional), stack (K, 2) polygon [m] of the UAV brick stack, pattern {'layer1': [4 strings],
    'layer2': [...]} of colour letters from each channel's start end."""
    channels: List[MapLine]
    brick_lines: Dict[str, MapLine]
    stack: np.ndarray
    pattern: Dict[str, List[str]]

    def __post_init__(self):
        self.stack = np.asarray(self.stack, float).reshape(-1, 2)
        if len(self.channels) != K.N_CHANNELS:
            raise ValueError('map: %d channels, expected %d' % (len(self.channels), K.N_CHANNELS))
        for c in ('RED', 'GREEN', 'BLUE'):
            if c not in self.brick_lines:
                raise ValueError('map: no brick line for %s' % c)
        for c in self.brick_lines:
            K.colour_name(c)
        if len(self.stack) < 3 or not np.all(np.isfinite(self.stack)):
            raise ValueError('map: stack polygon needs >= 3 finite vertices')
        for L in range(1, K.N_LAYERS + 1):
            row = self.pattern.get('layer%d' % L)
            if not isinstance(row, (list, tuple)) or len(row) != K.N_CHANNELS:
                raise ValueError('map: pattern.layer%d must list %d channels' % (L, K.N_CHANNELS))
            for ch, letters in enumerate(row):
                for x in letters:
                    if x not in K.LETTER_TO_COLOUR or (ch == 3) != (x == 'O'):
                        raise ValueError('map: pattern.layer%d[%d] = %r: bad letter %r'
                                         % (L, ch, letters, x))

    def to_dict(self):
        return {'channels': [c.to_dict() for c in self.channels],
                'brick_lines': {k: self.brick_lines[k].to_dict() for k in sorted(self.brick_lines)},
                'stack': [[float(x), float(y)] for x, y in self.stack],
                'pattern': {k: [str(s) for s in v] for k, v in sorted(self.pattern.items())}}

    @classmethod
    def from_dict(cls, d):
        try:
            return cls([MapLine.from_dict(c, 'map.channels[%d]' % i) for i, c in enumerate(d['channels'])],
                       {K.colour_name(k): MapLine.from_dict(v, 'map.brick_lines.%s' % k)
                        for k, v in d['brick_lines'].items()},
                       np.asarray(d['stack'], float),
                       {k: [''.join(K.BRICK_TYPES[K.colour_name(x)].letter for x in s) for s in v]
                        for k, v in d['pattern'].items()})
        except (KeyError, TypeError) as e:
            raise ValueError('map: missing or malformed key: %s' % e)

    def fingerprint(self):
        """Short hash of the map's numbers (rounded to 1 mm / 1 mrad), equal on every UAV."""
        def rnd(o):
            if isinstance(o, float):
                return round(o, 3)
            if isinstance(o, dict):
                return {k: rnd(v) for k, v in o.items()}
            if isinstance(o, list):
                return [rnd(v) for v in o]
            return o
        txt = json.dumps(rnd(self.to_dict()), sort_keys=True, separators=(',', ':'))
        return hashlib.sha256(txt.encode()).hexdigest()[:16]


def map_from_arena(arena):
    """Ground-truth MissionMap of an arena.Arena: its channels, one line per colour through the mean
    of that colour's stack bricks along their (common) heading, spanning their centres plus one
    brick length, the UAV stack rectangle and the pattern."""
    chans = [MapLine((float(c.center[0]), float(c.center[1])), float(c.heading), float(c.length))
             for c in arena.channels]
    lines = {}
    h = float(arena.uav_stack.heading)
    u = np.array([math.cos(h), math.sin(h)])
    for colour in K.COLOURS:
        xy = np.array([b.center[:2] for b in arena.uav_bricks() if b.colour == colour])
        if len(xy) == 0:
            continue
        m = xy.mean(axis=0)
        a = (xy - m) @ u
        mid = m + 0.5 * (a.max() + a.min()) * u
        lines[colour] = MapLine((float(mid[0]), float(mid[1])), h,
                                float(a.max() - a.min() + K.BRICK_TYPES[colour].length))
    return MissionMap(chans, lines, arena.uav_stack.corners(), arena.pattern)


@dataclass(frozen=True)
class SplitParams:
    """uav_names: UAV1..UAV3 names; altitudes [m] per UAV (paper 3.0, 4.0, 5.0); orange_carrier:
    the UAV whose plan gets the ORANGE channel ('' = none); swap_parts: apply the swap rule;
    wall_height [m] channel floor height (1.7 m)."""
    uav_names: Tuple[str, ...] = ('uav1', 'uav2', 'uav3')
    altitudes: Tuple[float, ...] = (3.0, 4.0, 5.0)
    orange_carrier: str = 'uav2'
    swap_parts: bool = True
    wall_height: float = K.WALL_HEIGHT

    def __post_init__(self):
        if len(self.uav_names) != 3 or len(set(self.uav_names)) != 3 or not all(self.uav_names):
            raise ValueError('split parameter uav_names = %r: need 3 distinct names' % (self.uav_names,))
        if len(self.altitudes) != 3 or not all(K.FLIGHT_Z_MIN <= float(a) <= K.FLIGHT_Z_MAX
                                               for a in self.altitudes):
            raise ValueError('split parameter altitudes = %r: need 3 values in [%.1f, %.1f] m'
                             % (self.altitudes, K.FLIGHT_Z_MIN, K.FLIGHT_Z_MAX))
        if len({float(a) for a in self.altitudes}) != 3:
            raise ValueError('split parameter altitudes = %r: must differ per UAV' % (self.altitudes,))
        if self.orange_carrier and self.orange_carrier not in self.uav_names:
            raise ValueError('split parameter orange_carrier = %r: not one of %r'
                             % (self.orange_carrier, self.uav_names))
        if not 0.0 < self.wall_height < K.FLIGHT_Z_MAX:
            raise ValueError('split parameter wall_height = %r m out of range' % self.wall_height)

    @classmethod
    def from_dict(cls, d):
        names = {f.name for f in fields(cls)}
        bad = set(d or {}) - names
        if bad:
            raise ValueError('unknown split parameter(s) %s (known: %s)' % (sorted(bad), sorted(names)))
        kw = dict(d or {})
        for k in ('uav_names', 'altitudes'):
            if k in kw:
                kw[k] = tuple(kw[k])
        if 'altitudes' in kw:
            kw['altitudes'] = tuple(float(a) for a in kw['altitudes'])
        return cls(**kw)


@dataclass(frozen=True)
class PlanItem:
    """One brick of a plan: id 'c<channel>_l<layer>_s<slot>', the UAV, the pattern position
    (channel, layer, slot), colour, length [m], mass [kg], place (x, y, z) [m] of the brick centre
    in the channel, place_heading [rad] (the channel's), after_channels: channels that must be
    finished before this brick is started (ORANGE only)."""
    id: str
    uav: str
    channel: int
    layer: int
    slot: int
    colour: str
    length: float
    mass: float
    place: Tuple[float, float, float]
    place_heading: float
    after_channels: Tuple[int, ...] = ()


@dataclass
class UavPlan:
    """One UAV's share: channel, altitude [m], stack part ('low', 'middle', 'high' end of the
    stack axis) with its axis range (a0, a1) [m] and centre (x, y), the items in order, and
    per colour the grasp candidates [(x, y)] [m] in the order they are to be tried and the
    grasp heading [rad] (the colour line's)."""
    uav: str
    index: int
    channel: int
    altitude: float
    part: str
    part_range: Tuple[float, float]
    part_center: Tuple[float, float]
    items: List[PlanItem]
    candidates: Dict[str, List[Tuple[float, float]]] = field(default_factory=dict)
    grasp_heading: Dict[str, float] = field(default_factory=dict)
    map_fingerprint: str = ''

    def item(self, item_id):
        for it in self.items:
            if it.id == item_id:
                return it
        raise KeyError('%s: no plan item %r' % (self.uav, item_id))


@dataclass
class TeamPlan:
    """The split: uavs {name: UavPlan}, the stack axis (unit (2,)) and centre, whether UAV1 and
    UAV3 swapped parts, and the summed stack-to-channel distances [m] without / with the swap."""
    uavs: Dict[str, UavPlan]
    axis: Tuple[float, float]
    stack_center: Tuple[float, float]
    swapped: bool
    distance_default: float
    distance_swapped: float
    map_fingerprint: str

    def items(self):
        return [it for name in sorted(self.uavs) for it in self.uavs[name].items]


def _stack_axis(poly):
    """(centre (2,), unit long axis (2,), (amin, amax)) of the stack polygon.  The axis is the
    principal direction of the vertices, its sign fixed so its larger component is positive (a
    property of the geometry, not of how the heading was written)."""
    c = poly.mean(axis=0)
    w, v = np.linalg.eigh(np.cov((poly - c).T))
    ax = v[:, int(np.argmax(w))]
    k = int(np.argmax(np.abs(ax)))
    if ax[k] < 0.0 or (abs(abs(ax[0]) - abs(ax[1])) < 1e-12 and ax[0] < 0.0):
        ax = -ax
    a = (poly - c) @ ax
    return c, ax, (float(a.min()), float(a.max()))


def _candidates(line, c, ax, lo, hi, n, order, ref=0.0):
    """n grasp points on a colour line where its axis coordinate lies in [lo, hi], in the order
    'up' (from lo), 'down' (from hi) or 'centre' (closest to ref first)."""
    k = float(line.direction @ ax)
    if abs(k) < 0.2:
        raise ValueError('brick line heading %.2f rad is not along the stack axis' % line.heading)
    a_c = float((np.asarray(line.center) - c) @ ax)
    ends = sorted((a_c - 0.5 * line.length * abs(k), a_c + 0.5 * line.length * abs(k)))
    lo2, hi2 = max(lo, ends[0]), min(hi, ends[1])
    if lo2 > hi2:                               # the line does not reach this part: nearest end
        lo2 = hi2 = ends[0] if ends[0] > hi else ends[1]
    step = (hi2 - lo2) / n
    a = [lo2 + (j + 0.5) * step for j in range(n)]
    if order == 'down':
        a = a[::-1]
    elif order == 'centre':
        a = sorted(a, key=lambda x: (round(abs(x - ref), 9), x))
    pts = [line.point((x - a_c) / k) for x in a]
    return [(float(p[0]), float(p[1])) for p in pts]


def _channel_items(mmap, uav, ch, params, after=()):
    line = mmap.channels[ch]
    out = []
    for L in range(1, K.N_LAYERS + 1):
        letters = mmap.pattern['layer%d' % L][ch]
        z = params.wall_height + K.BRICK_HEIGHT * (L - 0.5)
        for k, (s, ln) in enumerate(slot_layout(letters, line.length)):
            xy = line.start + s * line.direction
            colour = K.LETTER_TO_COLOUR[letters[k]]
            out.append(PlanItem('c%d_l%d_s%d' % (ch, L, k), uav, ch, L, k, colour, float(ln),
                                K.BRICK_TYPES[colour].mass, (float(xy[0]), float(xy[1]), float(z)),
                                float(line.heading), tuple(after)))
    return out


def split_tasks(mmap, params=None):
    """The TeamPlan of a MissionMap (see the module docstring)."""
    params = params or SplitParams()
    c, ax, (amin, amax) = _stack_axis(mmap.stack)
    third = (amax - amin) / STACK_PARTS
    ranges = {'low': (amin, amin + third), 'middle': (amin + third, amax - third),
              'high': (amax - third, amax)}
    centre = {k: c + 0.5 * (r[0] + r[1]) * ax for k, r in ranges.items()}

    def dist(part, ch):
        return float(np.hypot(*(centre[part] - np.asarray(mmap.channels[ch].center))))
    d_def = dist('low', 0) + dist('high', 2)
    d_swp = dist('high', 0) + dist('low', 2)
    swapped = bool(params.swap_parts and d_swp < d_def - 1e-6)
    parts = ('high', 'middle', 'low') if swapped else ('low', 'middle', 'high')
    fp = mmap.fingerprint()
    uavs = {}
    for i, name in enumerate(params.uav_names):
        items = _channel_items(mmap, name, i, params)
        part = parts[i]
        lo, hi = ranges[part]
        order = {'low': 'up', 'high': 'down', 'middle': 'centre'}[part]
        ref = 0.5 * (lo + hi)
        plan = UavPlan(name, i, i, float(params.altitudes[i]), part, (lo, hi),
                       (float(centre[part][0]), float(centre[part][1])), items, map_fingerprint=fp)
        if name == params.orange_carrier and 'ORANGE' in mmap.brick_lines:
            plan.items = items + _channel_items(mmap, name, 3, params,
                                                after=tuple(j for j in range(3)))
        for colour in sorted({it.colour for it in plan.items}):
            n = sum(1 for it in plan.items if it.colour == colour)
            line = mmap.brick_lines[colour]
            if colour == 'ORANGE':      # the single ORANGE row: the whole line, nearest first
                plan.candidates[colour] = _candidates(line, c, ax, amin, amax, n, 'centre', ref)
            else:
                plan.candidates[colour] = _candidates(line, c, ax, lo, hi, n, order, ref)
            plan.grasp_heading[colour] = float(line.heading)
        uavs[name] = plan
    return TeamPlan(uavs, (float(ax[0]), float(ax[1])), (float(c[0]), float(c[1])), swapped,
                    d_def, d_swp, fp)
