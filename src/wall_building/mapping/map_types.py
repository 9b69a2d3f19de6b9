"""Result types of the topological mapper (paper Sec. 5.5), ROS-free.

Frame ``world`` [m]; headings [rad] ccw from +x.  ``ArenaMap`` is what the UAVs share (Sec. 4.2):
the four channels in W order (arena format numbering, docs/arena_format.md), one line per brick
colour of the UAV stack, and the UAV stack area.
"""
from dataclasses import dataclass, field
from typing import List

import numpy as np

from ..arena.geometry import rect_corners


class MappingError(RuntimeError):
    """The detections do not give a trustworthy map.  reason: one line saying why (e.g. 'only 3
    wall clusters found'); stage: 'walls' or 'bricks'."""

    def __init__(self, reason, stage=''):
        self.reason, self.stage = str(reason), str(stage)
        super().__init__('%s: %s' % (stage, reason) if stage else reason)


@dataclass
class MapChannel:
    """One mapped channel: index 0..3 in W order, center (2,) [m], heading [rad] along the W chain
    (end of channel i meets the start of i+1), length [m], z [m] mean detected wall-top height,
    support [-] measurement count of its detections."""
    index: int
    center: np.ndarray
    heading: float
    length: float
    z: float = 0.0
    support: float = 0.0

    @property
    def direction(self):
        return np.array([np.cos(self.heading), np.sin(self.heading)])

    @property
    def start(self):
        return self.center - 0.5 * self.length * self.direction

    @property
    def end(self):
        return self.center + 0.5 * self.length * self.direction


@dataclass
class BrickLine:
    """A line segment along one brick colour in the UAV stack (Sec. 5.5, Fig. 22b): colour name,
    center (2,) [m] (mean position of the colour's bricks), heading [rad] (median heading of all
    stack bricks, mod pi), length [m] (extent of the colour's brick centres along the heading),
    count (bricks of the colour used)."""
    colour: str
    center: np.ndarray
    heading: float
    length: float
    count: int


@dataclass
class StackMap:
    """The UAV brick stack area: center (2,) [m], heading [rad] along the rows (the arena format's
    uav_stack.heading, oriented so that the colour rows match constants.UAV_STACK_ROWS when the
    colours allow it), size (2,) [m] (along, across) of the mapped area."""
    center: np.ndarray
    heading: float
    size: np.ndarray

    def polygon(self):
        """(4, 2) corners [m], counter-clockwise."""
        return rect_corners(self.center, self.heading, float(self.size[0]), float(self.size[1]))


@dataclass
class ArenaMap:
    """The topological map: channels (4 MapChannel, index = position), lines (BrickLine per colour
    found), uav_stack (StackMap), source_uav (name of the scanning UAV), stamp [s] of the newest
    detection used, warnings (things the map survived, e.g. a dropped row of mislabelled bricks)."""
    channels: List[MapChannel]
    lines: List[BrickLine]
    uav_stack: StackMap
    source_uav: str = ''
    stamp: float = 0.0
    warnings: List[str] = field(default_factory=list)

    def line(self, colour):
        """The BrickLine of a colour name, or None."""
        for ln in self.lines:
            if ln.colour == colour:
                return ln
        return None
