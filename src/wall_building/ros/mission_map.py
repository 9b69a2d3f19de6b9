"""wall_building/ArenaMap (the scanning UAV's map, shared through the relay) -> planning.MissionMap,
the input of the deterministic task split (paper Sec. 4.2): every UAV converts the same message
the same way, so every UAV computes the same split."""
import math

import numpy as np

from wall_building.mapping.detection_map import BRICK_TYPE_IDS
from wall_building.planning.task_split import MapLine, MissionMap

N_CHANNELS = 4


def _finite(name, *values):
    if not all(math.isfinite(float(v)) for v in values):
        raise ValueError(f'{name}: not finite: {values}')


def mission_map_from_msg(msg, pattern):
    """MissionMap of an ArenaMap message and the trial's pattern ({'layer1': [...], 'layer2': [...]}).

    Raises ValueError naming the offending field (a map that cannot be trusted is refused, never
    repaired by guessing).
    """
    if len(msg.channels) != N_CHANNELS:
        raise ValueError(f'channels: {len(msg.channels)} in the map, expected {N_CHANNELS}')
    channels = []
    for i, c in enumerate(msg.channels):
        if c.index != i:
            raise ValueError(f'channels[{i}].index: {c.index}, expected {i} (W order)')
        _finite(f'channels[{i}]', c.center.x, c.center.y, c.heading, c.length)
        if not c.length > 0:
            raise ValueError(f'channels[{i}].length: {c.length} m is not positive')
        channels.append(MapLine((c.center.x, c.center.y), c.heading, c.length))
    lines = {}
    for j, ln in enumerate(msg.lines):
        colour = BRICK_TYPE_IDS.get(ln.type)
        if colour is None:
            raise ValueError(f'lines[{j}].type: {ln.type} is not a brick type')
        if colour in lines:
            raise ValueError(f'lines[{j}]: a second line for {colour}')
        _finite(f'lines[{j}]', ln.center.x, ln.center.y, ln.heading, ln.length)
        lines[colour] = MapLine((ln.center.x, ln.center.y), ln.heading, ln.length)
    stack = np.array([(p.x, p.y) for p in msg.uav_stack.points], dtype=float).reshape(-1, 2)
    if len(stack) < 3 or not np.all(np.isfinite(stack)):
        raise ValueError(f'uav_stack: {len(stack)} corners or non-finite values; a polygon is needed')
    return MissionMap(channels=channels, brick_lines=lines, stack=stack, pattern=pattern)
