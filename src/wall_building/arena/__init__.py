"""ROS-free arena model of MBZIRC 2020 Challenge 2: constants, the arena file loader/validator,
a seeded random generator, the W ordering rule and the model the simulator and scoring use.

    from wall_building.arena import load_arena, generate_arena
    arena = load_arena('config/arenas/default.yaml')
    arena.channels[0].slots(1); arena.uav_bricks(); arena.static_boxes()
"""
from .constants import BRICK_TYPES, BrickType, COLOURS, colour_name
from .model import (Arena, BrickPose, BrickStack, Box, Channel, Slot, TakeoffArea, UgvWall,
                    brick_box, brick_plates, slot_layout)
from .loader import ArenaError, load_arena, parse_arena, save_arena, validate_arena, dump_arena_yaml
from .generator import GenerationError, generate_arena
from .w_shape import WProblem, WSegment, check_w, order_w, canonical_w

__all__ = ['BRICK_TYPES', 'BrickType', 'COLOURS', 'colour_name', 'Arena', 'BrickPose',
           'BrickStack', 'Box', 'Channel', 'Slot', 'TakeoffArea', 'UgvWall', 'brick_box',
           'brick_plates', 'slot_layout', 'ArenaError', 'load_arena', 'parse_arena', 'save_arena',
           'validate_arena', 'dump_arena_yaml', 'GenerationError', 'generate_arena', 'WProblem',
           'WSegment', 'check_w', 'order_w', 'canonical_w']
