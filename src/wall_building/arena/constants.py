"""Fixed dimensions of the MBZIRC 2020 Challenge 2 arena (UAV part) and of its bricks.

Units: metres, kilograms, radians, points.  Frame: ``world`` (x east, y north, z up; headings
counter-clockwise from +x).

Sources: paper Sec. 1.2 and its Table 2 ("Parameters of the bricks", after the MBZIRC 2020
rules [4]) for brick lengths, masses and points, the 8 x 4 m UAV stack with six rows, the 'W'
wall of four 4 m segments on a 1.7 m base and the 40 x 50 x 20 m arena; the MBZIRC 2020 rules
for brick width/height (0.20 m), the ferromagnetic plates, and the 20 x 5 m take-off area.
Values marked *project choice* are not published and are chosen (and documented in
``docs/arena_format.md``) by this project.
"""
from dataclasses import dataclass
from typing import Tuple
import math


@dataclass(frozen=True)
class BrickType:
    """One brick colour (paper Table 2 / MBZIRC 2020 rules).

    letter: one-letter code used in wall patterns ('R', 'G', 'B', 'O').
    length, width, height: box extents [m]; length along the brick's heading.
    mass: [kg].  points: reward for a brick placed at a pattern position of its colour.
    plates: white ferromagnetic plates (6 mm thick) on the top face, each
        (offset_along_length [m] from the brick centre, plate_length_along_brick [m],
        plate_width across the brick [m]).
    """
    name: str
    letter: str
    length: float
    width: float
    height: float
    mass: float
    points: int
    plates: Tuple[Tuple[float, float, float], ...]


BRICK_WIDTH = 0.20           # [m] all colours (MBZIRC 2020 rules)
BRICK_HEIGHT = 0.20          # [m] all colours (MBZIRC 2020 rules)
PLATE_THICKNESS = 0.006      # [m] white ferromagnetic plate on the top face (MBZIRC 2020 rules)

BRICK_TYPES = {
    # name: BrickType(name, letter, length [m], width [m], height [m], mass [kg], points, plates)
    'RED': BrickType('RED', 'R', 0.30, BRICK_WIDTH, BRICK_HEIGHT, 1.0, 6, ((0.0, 0.20, 0.15),)),
    'GREEN': BrickType('GREEN', 'G', 0.60, BRICK_WIDTH, BRICK_HEIGHT, 1.0, 8, ((0.0, 0.30, 0.15),)),
    'BLUE': BrickType('BLUE', 'B', 1.20, BRICK_WIDTH, BRICK_HEIGHT, 1.5, 10, ((0.0, 0.30, 0.15),)),
    'ORANGE': BrickType('ORANGE', 'O', 1.80, BRICK_WIDTH, BRICK_HEIGHT, 2.0, 20,
                        ((-0.805, 0.19, 0.15), (0.0, 0.19, 0.15), (0.805, 0.19, 0.15))),
}
COLOURS = ('RED', 'GREEN', 'BLUE', 'ORANGE')
LETTER_TO_COLOUR = {t.letter: n for n, t in BRICK_TYPES.items()}


def colour_name(value):
    """'RED' for 'RED', 'red', 'R' or 'r'; raises ValueError for anything else."""
    if isinstance(value, str):
        v = value.strip().upper()
        if v in BRICK_TYPES:
            return v
        if v in LETTER_TO_COLOUR:
            return LETTER_TO_COLOUR[v]
    raise ValueError('unknown brick colour %r (expected one of R G B O or %s)'
                     % (value, ', '.join(COLOURS)))


# --- arena (paper Sec. 1.2: 40 x 50 x 20 m) -------------------------------------------------
ARENA_SIZE = (40.0, 50.0)        # [m] default border rectangle, x by y
ARENA_HEIGHT = 20.0              # [m]
FLIGHT_Z_MIN = 0.5               # [m] allowed flight heights above ground (MBZIRC 2020 rules)
FLIGHT_Z_MAX = 18.0              # [m]
TAKEOFF_SIZE = (20.0, 5.0)       # [m] white take-off rectangle (length along heading, width)

# --- UAV wall: four channels in a 'W' (paper Sec. 1.2) ---------------------------------------
N_CHANNELS = 4
N_LAYERS = 2                     # layers per channel (paper Sec. 1.2)
CHANNEL_LENGTH = 4.0             # [m] segment length
WALL_BLOCK_WIDTH = 0.30          # [m] width of the 1.7 m base block
WALL_HEIGHT = 1.7                # [m] base height = channel floor z
CHANNEL_FLOOR_WIDTH = 0.24       # [m] floor of the U channel
CHANNEL_MOUTH_WIDTH = 0.39       # [m] width between the top edges of the wings
CHANNEL_WING_HEIGHT = 0.10       # [m] *project choice*: vertical height of the sloped wings
WING_THICKNESS = 0.01            # [m] *project choice*: acrylic wing thickness (simulation)
FOOTPRINT_WIDTH = CHANNEL_MOUTH_WIDTH   # [m] width used for overlap/containment checks
CHANNEL_COMPOSITION = ({'R': 4, 'G': 2, 'B': 1},) * 3 + ({'O': 2},)   # per layer, per channel
# Slot layout (project choice): in each layer the bricks of the pattern are laid from the
# channel's start end with equal gaps between consecutive bricks and at both ends:
# gap = (CHANNEL_LENGTH - sum(lengths)) / (n + 1), i.e. 0.05 m for channels 0-2 (7 bricks,
# 3.6 m) and 0.1333 m for channel 3 (2 ORANGE, 3.6 m).

# --- W geometry rule tolerances (see w_shape.py) ---------------------------------------------
W_CONTINUITY_TOL = 0.35          # [m] max distance end_i -> start_{i+1}
W_ANGLE_TOL = math.radians(15.0)  # [rad] allowed deviation from 90 deg between adjacent channels
W_JOINT_CONTACT = 0.60           # [m] adjacent W blocks may overlap only this close to their joint
                                 #     (>= continuity tol + half the footprint width)

# --- brick stacks ----------------------------------------------------------------------------
UAV_STACK_SIZE = (8.0, 4.0)      # [m] (along the rows = heading, across) paper Sec. 1.2
# Row order across the stack (project choice), from the -lateral side to the +lateral side,
# lateral = heading rotated +90 deg; each row: (colour, number of bricks).
UAV_STACK_ROWS = (('RED', 12), ('RED', 12), ('GREEN', 6), ('GREEN', 6), ('BLUE', 6),
                  ('ORANGE', 4))
UGV_STACK_SIZE = (5.0, 1.5)      # [m] *project choice* (along heading, across)
# UGV stack (project choice): two lanes of pillars across the 1.5 m (lateral -0.375 / +0.375 m),
# each lane with one pillar per colour in this order along the heading, equal gaps between the
# pillars and at both ends; lane 0 pillars 4 bricks (0.8 m) high, lane 1 pillars 3 (0.6 m).
UGV_STACK_PILLAR_ORDER = ('ORANGE', 'BLUE', 'GREEN', 'RED')
UGV_STACK_LANES = ((-0.375, 4), (0.375, 3))    # (lateral offset [m], bricks per pillar)

# --- UGV wall (not for the UAVs; a physical obstacle) ----------------------------------------
UGV_WALL_WIDTH = 0.30            # [m] *project choice*
UGV_WALL_HEIGHT = 0.20           # [m] *project choice*: a low base on the ground

# --- validation margins ----------------------------------------------------------------------
STRUCTURE_BORDER_MARGIN = 1.0    # [m] structures must stay this far inside the net
UAV_START_MIN_SEPARATION = 2.0   # [m]
UAV_START_TAKEOFF_MARGIN = 0.5   # [m] UAV starts this far inside the take-off rectangle
