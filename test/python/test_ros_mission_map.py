"""ArenaMap message -> MissionMap: every UAV gets the same split as from the map itself."""
import copy
import math

import pytest
from geometry_msgs.msg import Point, Point32, Polygon

from wall_building.arena import generate_arena, load_arena
from wall_building.mapping.detection_map import TYPE_OF_COLOUR
from wall_building.msg import ArenaMap, BrickLine, MapChannel
from wall_building.planning.task_split import map_from_arena, split_tasks
from wall_building.ros.mission_map import mission_map_from_msg


def message_of(mmap):
    m = ArenaMap(source_uav='uav1')
    m.channels = [MapChannel(index=i, center=Point(c.center[0], c.center[1], 1.7), heading=c.heading,
                             length=c.length) for i, c in enumerate(mmap.channels)]
    m.lines = [BrickLine(type=TYPE_OF_COLOUR[k], center=Point(v.center[0], v.center[1], 0.0),
                         heading=v.heading, length=v.length, count=1) for k, v in mmap.brick_lines.items()]
    m.uav_stack = Polygon([Point32(float(x), float(y), 0.0) for x, y in mmap.stack])
    return m


@pytest.mark.parametrize('seed', [0, 7, 21])
def test_split_from_the_message_equals_the_split_from_the_map(seed):
    arena = load_arena(generate_arena(seed))
    truth = map_from_arena(arena)
    converted = mission_map_from_msg(message_of(truth), arena.pattern)
    assert converted.fingerprint() == truth.fingerprint()
    assert split_tasks(converted) == split_tasks(truth)


def mutate(fn):
    arena = load_arena(generate_arena(3))
    truth = map_from_arena(arena)
    m = message_of(truth)
    fn(m)
    return m, arena.pattern


@pytest.mark.parametrize('fn,field', [
    (lambda m: m.channels.pop(), 'channels'),
    (lambda m: setattr(m.channels[2], 'index', 3), r'channels\[2\]\.index'),
    (lambda m: setattr(m.channels[1], 'heading', math.nan), r'channels\[1\]'),
    (lambda m: setattr(m.channels[0], 'length', 0.0), r'channels\[0\]\.length'),
    (lambda m: setattr(m.lines[0], 'type', 10), r'lines\[0\]\.type'),
    (lambda m: m.lines.append(copy.deepcopy(m.lines[0])), 'second line'),
    (lambda m: setattr(m.uav_stack, 'points', m.uav_stack.points[:2]), 'uav_stack'),
])
def test_bad_maps_are_refused_naming_the_field(fn, field):
    m, pattern = mutate(fn)
    with pytest.raises(ValueError, match=field):
        mission_map_from_msg(m, pattern)
