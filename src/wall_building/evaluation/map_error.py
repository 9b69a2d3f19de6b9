"""Error of a topological map against the arena's ground truth (ROS-free).

The map is a dict in the format of wall_building.mapping.arena_map_io.map_to_dict (uav_wall,
uav_stack, channel_lengths, brick_lines); the truth is the wall_building.arena.Arena the simulator
was built from.  Channels are compared index by index (the W numbering is part of the map, so a
wrong numbering shows as large errors); headings of channels and of the stack compare as lines
(mod pi; the stack's also oriented, since its heading fixes the row order); a brick line is compared with the mean position of that colour's bricks in the arena's
UAV stack.  Metres and degrees.
"""
import math

import numpy as np

from wall_building.arena.geometry import line_angle_diff, wrap_angle


def _stats(values):
    v = [float(x) for x in values if x is not None and math.isfinite(x)]
    if not v:
        return None
    return {'mean': round(float(np.mean(v)), 4), 'max': round(float(np.max(v)), 4)}


def map_error(amap, arena):
    """{'channels': [...], 'channel_center_m': {mean, max}, 'channel_heading_deg': {...},
    'channel_length_m': {...}, 'stack_center_m', 'stack_heading_deg', 'brick_lines': {colour: m}}
    or {'problem': text} when the map is malformed."""
    try:
        wall = amap['uav_wall']
        stack = amap['uav_stack']
        lengths = amap.get('channel_lengths') or [None] * len(wall)
    except (KeyError, TypeError) as e:
        return {'problem': 'malformed map: %s' % e}
    if len(wall) != len(arena.channels):
        return {'problem': 'map has %d channels, the arena %d' % (len(wall), len(arena.channels))}
    rows = []
    for i, (m, ch) in enumerate(zip(wall, arena.channels)):
        c = np.asarray(m['center'], float)[:2]
        length = lengths[i] if i < len(lengths) else None
        rows.append({'index': i,
                     'center_m': round(float(np.linalg.norm(c - ch.center)), 4),
                     'heading_deg': round(math.degrees(line_angle_diff(float(m['heading']),
                                                                        ch.heading)), 3),
                     'length_m': None if length is None else round(abs(float(length) - ch.length), 4)})
    st = arena.uav_stack
    out = {'source_uav': amap.get('source_uav', ''), 'stamp': amap.get('stamp'),
           'channels': rows,
           'channel_center_m': _stats(r['center_m'] for r in rows),
           'channel_heading_deg': _stats(r['heading_deg'] for r in rows),
           'channel_length_m': _stats(r['length_m'] for r in rows),
           'stack_center_m': round(float(np.linalg.norm(np.asarray(stack['center'], float)[:2]
                                                        - np.asarray(st.center, float)[:2])), 4),
           'stack_heading_deg': round(math.degrees(line_angle_diff(float(stack['heading']),
                                                                   float(st.heading))), 3),
           # oriented (the row order): 180 deg = the colour rows mapped in reverse
           'stack_heading_oriented_deg': round(abs(math.degrees(wrap_angle(
               float(stack['heading']) - float(st.heading)))), 3)}
    truth = {}
    for b in arena.uav_bricks():
        truth.setdefault(b.colour, []).append(np.asarray(b.center, float)[:2])
    lines = {}
    for colour, ln in (amap.get('brick_lines') or {}).items():
        if colour in truth:
            lines[colour] = round(float(np.linalg.norm(np.asarray(ln['center'], float)[:2]
                                                       - np.mean(truth[colour], axis=0))), 4)
    out['brick_lines_center_m'] = lines
    return out
