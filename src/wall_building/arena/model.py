"""ROS-free model of the Challenge 2 arena: the structures, the bricks' initial poses and the wall
pattern, derived from an arena file (see loader.py and docs/arena_format.md).

Frame ``world``: x east, y north, z up [m]; headings [rad] counter-clockwise from +x about z.
All positions are numpy float arrays; ``center`` of a box is its geometric centre.
"""
from dataclasses import dataclass, field
import math
from typing import List, Tuple

import numpy as np

from . import constants as K
from .geometry import ccw, direction, inside_depth, lateral, rect_corners


@dataclass
class Slot:
    """One pattern position: the index-th brick (from the channel's start end) of a layer.

    colour: brick type name ('RED', ...); center: (3,) world [m] of the brick resting there;
    heading: the channel heading [rad]; length: the brick length [m] along the channel."""
    index: int
    colour: str
    center: np.ndarray
    heading: float
    length: float
    channel: int = -1
    layer: int = 1
    along: float = 0.0          # [m] brick centre measured from the channel start


@dataclass
class BrickPose:
    """Initial pose of a brick: id (e.g. 'uav_R_00'), colour name, center (3,) [m], heading [rad]
    (along the brick length)."""
    id: str
    colour: str
    center: np.ndarray
    heading: float

    @property
    def type(self):
        return K.BRICK_TYPES[self.colour]


@dataclass
class Box:
    """A static box: name, kind ('uav_wall_block', 'uav_wall_wing', 'ugv_wall', 'takeoff_area',
    'brick_plate'), center (3,) [m], heading [rad], size (3,) = (length along the heading, width,
    height) [m], colour_name ('GREY', 'TRANSPARENT', 'WHITE'), roll [rad] about the box's own
    length axis: orientation = Rz(heading) Rx(roll)."""
    name: str
    kind: str
    center: np.ndarray
    heading: float
    size: np.ndarray
    colour_name: str
    roll: float = 0.0


@dataclass
class OrientedRect:
    """A rectangle on the ground: center (2,) [m], heading [rad] of its first side, size (2,) =
    (length along heading, width) [m]."""
    center: np.ndarray
    heading: float
    size: Tuple[float, float]

    def corners(self, pad=0.0):
        """(4, 2) corners [m], counter-clockwise, grown by pad [m] on every side."""
        return rect_corners(self.center, self.heading, self.size[0] + 2 * pad,
                            self.size[1] + 2 * pad)

    def to_local(self, xy):
        """(along, across) [m] of world points (N, 2) or (2,) in this rectangle's frame."""
        d = np.asarray(xy, dtype=float)[..., :2] - self.center
        return np.stack([d @ direction(self.heading), d @ lateral(self.heading)], axis=-1)

    def contains(self, xy, margin=0.0):
        """True (or bool array) where xy lies inside the rectangle, at least margin [m] from its edges."""
        loc = np.abs(self.to_local(xy))
        return (loc[..., 0] <= 0.5 * self.size[0] - margin) & (loc[..., 1] <= 0.5 * self.size[1] - margin)


@dataclass
class TakeoffArea(OrientedRect):
    """The 20 x 5 m white take-off rectangle (heading along the 20 m side)."""


@dataclass
class BrickStack(OrientedRect):
    """A brick stack area: 'uav' (8 x 4 m, rows along the heading) or 'ugv' (5 x 1.5 m, pillars)."""
    kind: str = 'uav'


@dataclass
class UgvWall(OrientedRect):
    """One straight UGV wall segment: a UGV_WALL_WIDTH wide, UGV_WALL_HEIGHT high box."""

    @property
    def length(self):
        return self.size[0]


def slot_layout(letters, length=K.CHANNEL_LENGTH):
    """[(along_centre, brick_length)] [m] from the channel start for a layer pattern (letters):
    equal gaps between consecutive bricks and at both ends, gap = (length - sum) / (n + 1)."""
    lens = [K.BRICK_TYPES[K.LETTER_TO_COLOUR[c]].length for c in letters]
    gap = (length - sum(lens)) / (len(lens) + 1)
    out, s = [], 0.0
    for ln in lens:
        s += gap
        out.append((s + 0.5 * ln, ln))
        s += ln
    return out


@dataclass
class Channel:
    """One UAV wall segment and its U channel.

    index: 0..3 in W order (w_shape.py); center (2,) [m] of the segment; heading [rad] along the
    chain; length [m]; floor_z [m] channel floor (top of the base block); patterns: per layer
    (1, 2) the colour letters from the start end.  start / end (2,) [m] are the segment ends."""
    index: int
    center: np.ndarray
    heading: float
    length: float = K.CHANNEL_LENGTH
    patterns: Tuple[str, ...] = ('', '')
    floor_z: float = K.WALL_HEIGHT
    floor_width: float = K.CHANNEL_FLOOR_WIDTH
    mouth_width: float = K.CHANNEL_MOUTH_WIDTH
    wing_height: float = K.CHANNEL_WING_HEIGHT
    start: np.ndarray = field(init=False)
    end: np.ndarray = field(init=False)

    def __post_init__(self):
        self.center = np.asarray(self.center, dtype=float)[:2]
        self.start = self.center - 0.5 * self.length * self.direction
        self.end = self.center + 0.5 * self.length * self.direction

    @property
    def direction(self):
        return direction(self.heading)

    @property
    def lateral(self):
        """Unit vector (2,) to the left of the heading."""
        return lateral(self.heading)

    def layer_z(self, layer):
        """Centre height [m] of a brick resting in layer 1 or 2."""
        return self.floor_z + 0.5 * K.BRICK_HEIGHT + K.BRICK_HEIGHT * (layer - 1)

    def pattern_colours(self, layer):
        return [K.LETTER_TO_COLOUR[c] for c in self.patterns[layer - 1]]

    def slots(self, layer):
        """Slots of layer (1 or 2) in order from the start end (slot_layout)."""
        out = []
        z = self.layer_z(layer)
        for k, (s, ln) in enumerate(slot_layout(self.patterns[layer - 1], self.length)):
            xy = self.start + s * self.direction
            out.append(Slot(k, K.LETTER_TO_COLOUR[self.patterns[layer - 1][k]],
                            np.array([xy[0], xy[1], z]), self.heading, ln, self.index, layer, s))
        return out

    def footprint(self, pad=0.0):
        """(4, 2) ground footprint [m] (length x FOOTPRINT_WIDTH, the wings' mouth) grown by pad."""
        return rect_corners(self.center, self.heading, self.length + 2 * pad,
                            K.FOOTPRINT_WIDTH + 2 * pad)

    def boxes(self):
        """Base block and the two sloped transparent wings."""
        name = 'uav_wall_%d' % self.index
        c = self.center
        out = [Box(name, 'uav_wall_block', np.array([c[0], c[1], 0.5 * self.floor_z]),
                   self.heading, np.array([self.length, K.WALL_BLOCK_WIDTH, self.floor_z]), 'GREY')]
        dy = 0.5 * (self.mouth_width - self.floor_width)
        slant = math.hypot(dy, self.wing_height)
        roll = math.atan2(self.wing_height, dy)
        lat = 0.25 * (self.floor_width + self.mouth_width)
        for side, sgn in (('left', 1.0), ('right', -1.0)):
            xy = c + sgn * lat * self.lateral
            out.append(Box('%s_wing_%s' % (name, side), 'uav_wall_wing',
                           np.array([xy[0], xy[1], self.floor_z + 0.5 * self.wing_height]),
                           self.heading, np.array([self.length, slant, K.WING_THICKNESS]),
                           'TRANSPARENT', sgn * roll))
        return out


def _stack_bricks(prefix, placements):
    """BrickPose list from [(colour, xy, z, heading)] with per-colour running ids."""
    counts, out = {}, []
    for colour, xy, z, h in placements:
        n = counts.get(colour, 0)
        counts[colour] = n + 1
        out.append(BrickPose('%s_%s_%02d' % (prefix, K.BRICK_TYPES[colour].letter, n), colour,
                             np.array([xy[0], xy[1], z]), h))
    return out


@dataclass
class Arena:
    """The arena.  border: (N, 2) convex polygon [m] (the net, counter-clockwise); uav_start: list of
    (x, y, heading) for UAV1..3; channels: 4 Channel in W order (3 = ORANGE); extra: other
    top-level keys of the file (seed, name, notes, ...), kept for round trips."""
    border: np.ndarray
    takeoff_area: TakeoffArea
    uav_start: List[Tuple[float, float, float]]
    channels: List[Channel]
    ugv_walls: List[UgvWall]
    uav_stack: BrickStack
    ugv_stack: BrickStack
    extra: dict = field(default_factory=dict)
    frame: str = 'world'

    def __post_init__(self):
        self.border = ccw(self.border)

    @property
    def name(self):
        return str(self.extra.get('name', ''))

    @property
    def pattern(self):
        """{'layer1': [4 letter strings], 'layer2': [...]}"""
        return {'layer%d' % (L + 1): [c.patterns[L] for c in self.channels]
                for L in range(K.N_LAYERS)}

    def pattern_colours(self, layer, channel):
        """Colour names of layer (1, 2) of channel (0..3) from the channel's start end."""
        return self.channels[channel].pattern_colours(layer)

    def contains(self, xy, margin=0.0):
        """True (bool array for (N, 2)) where xy [m] is inside the border, >= margin [m] from the net."""
        d = inside_depth(self.border, xy) >= margin
        return bool(d[0]) if np.ndim(xy) == 1 else d

    def takeoff_polygon(self):
        """(4, 2) corners [m] of the take-off rectangle, counter-clockwise."""
        return self.takeoff_area.corners()

    def slots(self, layer=None):
        """All slots of one layer (1, 2) or of both (None), channel by channel."""
        layers = range(1, K.N_LAYERS + 1) if layer is None else (layer,)
        return [s for L in layers for c in self.channels for s in c.slots(L)]

    def uav_bricks(self):
        """Initial UAV stack: rows UAV_STACK_ROWS across the stack (first row at the -lateral side),
        bricks lengthwise along the heading in equal cells of the 8 m, on the ground (z = 0.1 m).
        Ids 'uav_<letter>_<nn>' numbered per colour, row by row from the -heading end."""
        st = self.uav_stack
        u, v = direction(st.heading), lateral(st.heading)
        L, W = st.size
        nrows = len(K.UAV_STACK_ROWS)
        placements = []
        for r, (colour, n) in enumerate(K.UAV_STACK_ROWS):
            off = -0.5 * W + W / nrows * (r + 0.5)
            for j in range(n):
                along = -0.5 * L + L / n * (j + 0.5)
                placements.append((colour, st.center + along * u + off * v,
                                   0.5 * K.BRICK_HEIGHT, st.heading))
        return _stack_bricks('uav', placements)

    def ugv_bricks(self):
        """Initial UGV stack: lanes UGV_STACK_LANES of pillars UGV_STACK_PILLAR_ORDER along the
        heading (equal gaps between pillars and at both ends), bricks at z = 0.1, 0.3, 0.5, ... m.
        Ids 'ugv_<letter>_<nn>' numbered per colour."""
        st = self.ugv_stack
        u, v = direction(st.heading), lateral(st.heading)
        letters = ''.join(K.BRICK_TYPES[c].letter for c in K.UGV_STACK_PILLAR_ORDER)
        placements = []
        for off, height in K.UGV_STACK_LANES:
            for (s, _), colour in zip(slot_layout(letters, st.size[0]), K.UGV_STACK_PILLAR_ORDER):
                xy = st.center + (s - 0.5 * st.size[0]) * u + off * v
                for k in range(height):
                    placements.append((colour, xy, K.BRICK_HEIGHT * (k + 0.5), st.heading))
        return _stack_bricks('ugv', placements)

    def bricks(self):
        return self.uav_bricks() + self.ugv_bricks()

    def static_boxes(self):
        """UAV wall blocks and wings (Channel.boxes) and the UGV wall boxes ('ugv_wall_<k>')."""
        out = [b for c in self.channels for b in c.boxes()]
        for k, w in enumerate(self.ugv_walls):
            out.append(Box('ugv_wall_%d' % k, 'ugv_wall',
                           np.array([w.center[0], w.center[1], 0.5 * K.UGV_WALL_HEIGHT]), w.heading,
                           np.array([w.length, K.UGV_WALL_WIDTH, K.UGV_WALL_HEIGHT]), 'GREY'))
        return out

    def ground_markings(self):
        """The take-off rectangle as a 2 mm thick white Box (kind 'takeoff_area'); not an obstacle."""
        t = self.takeoff_area
        return [Box('takeoff_area', 'takeoff_area', np.array([t.center[0], t.center[1], 0.001]),
                    t.heading, np.array([t.size[0], t.size[1], 0.002]), 'WHITE')]

    def to_dict(self):
        """YAML-ready dict in the arena file format (plain floats); load_arena(to_dict()) round-trips."""
        def xy(p):
            return [float(p[0]), float(p[1])]
        d = {k: v for k, v in self.extra.items()}
        d.update({
            'frame': self.frame,
            'border': [xy(p) for p in self.border],
            'takeoff_area': {'center': xy(self.takeoff_area.center),
                             'heading': float(self.takeoff_area.heading),
                             'size': [float(s) for s in self.takeoff_area.size]},
            'uav_start': [[float(a) for a in s] for s in self.uav_start],
            'uav_wall': [{'center': xy(c.center), 'heading': float(c.heading)} for c in self.channels],
            'ugv_wall': [{'center': xy(w.center), 'heading': float(w.heading),
                          'length': float(w.length)} for w in self.ugv_walls],
            'uav_stack': {'center': xy(self.uav_stack.center), 'heading': float(self.uav_stack.heading)},
            'ugv_stack': {'center': xy(self.ugv_stack.center), 'heading': float(self.ugv_stack.heading)},
            'pattern': self.pattern,
        })
        return d


def brick_box(brick):
    """The Box [m] of a brick at its pose (kind 'brick', colour_name = colour)."""
    t = K.BRICK_TYPES[brick.colour]
    return Box(brick.id, 'brick', np.asarray(brick.center, float), brick.heading,
               np.array([t.length, t.width, t.height]), brick.colour)


def brick_plates(brick):
    """White ferromagnetic plates of a (level) brick as Boxes [m] on its top face."""
    t = K.BRICK_TYPES[brick.colour]
    u = direction(brick.heading)
    c = np.asarray(brick.center, float)
    out = []
    for k, (off, pl, pw) in enumerate(t.plates):
        xy = c[:2] + off * u
        out.append(Box('%s_plate_%d' % (brick.id, k), 'brick_plate',
                       np.array([xy[0], xy[1], c[2] + 0.5 * t.height + 0.5 * K.PLATE_THICKNESS]),
                       brick.heading, np.array([pl, pw, K.PLATE_THICKNESS]), 'WHITE'))
    return out
