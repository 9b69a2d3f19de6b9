"""The topological map as YAML (ROS-free), so a restart can reload it instead of scanning again.

The file uses the arena format's keys (docs/arena_format.md) for what the arena file also has, plus
extra top-level keys, which the arena loader keeps and ignores::

    frame: world
    source_uav: uav1                 # extra: the scanning UAV
    stamp: 412.5                     # extra: [s] newest detection used
    uav_wall:                        # arena format: 4 channels in W order (3 = ORANGE)
      - {center: [x, y], heading: h}
    uav_stack: {center: [x, y], heading: h}      # arena format: rows along heading
    uav_stack_size: [8.1, 4.1]       # extra: [m] (along, across) of the mapped stack area
    channel_lengths: [4.0, 3.9, 4.0, 4.0]        # extra: [m] mapped length per channel
    channel_heights: [1.7, 1.7, 1.7, 1.7]        # extra: [m] mean detected wall-top height
    brick_lines:                     # extra: one line per colour found in the UAV stack
      RED: {center: [x, y], heading: h, length: 7.3, count: 24}
    warnings: []                     # extra

Units: metres, radians, frame ``world``.  ``merge_into_arena`` puts a map into an arena dict (for
checks with arena.load_arena, e.g. the W rule).
"""
import math
import os
import tempfile

import numpy as np
import yaml

from ..arena.constants import COLOURS, N_CHANNELS
from ..arena.loader import dump_arena_yaml
from .map_types import ArenaMap, BrickLine, MapChannel, StackMap

MAP_KEYS = ('frame', 'source_uav', 'stamp', 'uav_wall', 'uav_stack', 'uav_stack_size',
            'channel_lengths', 'channel_heights', 'brick_lines', 'warnings')
OPTIONAL_KEYS = ('name', 'notes', 'channel_heights', 'warnings', 'stamp', 'source_uav')


class ArenaMapError(ValueError):
    """Invalid map file; ``problems`` lists 'key.path: message' strings."""

    def __init__(self, problems):
        self.problems = list(problems)
        super().__init__('\n'.join(self.problems))


def _r(v, nd=4):
    return round(float(v), nd)


def map_to_dict(amap):
    """YAML-ready dict of an ArenaMap (plain floats)."""
    return {
        'frame': 'world',
        'source_uav': str(amap.source_uav),
        'stamp': _r(amap.stamp, 3),
        'uav_wall': [{'center': [_r(c.center[0]), _r(c.center[1])], 'heading': _r(c.heading, 6)}
                     for c in amap.channels],
        'uav_stack': {'center': [_r(amap.uav_stack.center[0]), _r(amap.uav_stack.center[1])],
                      'heading': _r(amap.uav_stack.heading, 6)},
        'uav_stack_size': [_r(s, 3) for s in amap.uav_stack.size],
        'channel_lengths': [_r(c.length, 3) for c in amap.channels],
        'channel_heights': [_r(c.z, 3) for c in amap.channels],
        'brick_lines': {ln.colour: {'center': [_r(ln.center[0]), _r(ln.center[1])],
                                    'heading': _r(ln.heading, 6), 'length': _r(ln.length, 3),
                                    'count': int(ln.count)} for ln in amap.lines},
        'warnings': [str(w) for w in amap.warnings],
    }


def _num(v, path, P, positive=False):
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(float(v)):
        P.append('%s: expected a finite number, got %r' % (path, v))
        return None
    if positive and v <= 0:
        P.append('%s: must be > 0, got %r' % (path, v))
        return None
    return float(v)


def _vec(v, n, path, P):
    if not isinstance(v, (list, tuple)) or len(v) != n:
        P.append('%s: expected a list of %d numbers, got %r' % (path, n, v))
        return None
    vals = [_num(x, '%s[%d]' % (path, i), P) for i, x in enumerate(v)]
    return None if any(x is None for x in vals) else np.array(vals)


def _obj(v, path, P, keys):
    if not isinstance(v, dict):
        P.append('%s: expected a mapping with keys %s, got %r' % (path, ', '.join(keys), v))
        return None
    bad = [k for k in v if k not in keys and k not in ('name', 'notes')]
    miss = [k for k in keys if k not in v]
    for k in bad:
        P.append('%s.%s: unknown key (expected %s)' % (path, k, ', '.join(keys)))
    for k in miss:
        P.append('%s: missing key %r' % (path, k))
    return None if bad or miss else v


def map_from_dict(d):
    """ArenaMap from a dict in the map format; raises ArenaMapError listing every problem."""
    P = []
    if not isinstance(d, dict):
        raise ArenaMapError(['top level: expected a mapping, got %r' % type(d).__name__])
    for k in MAP_KEYS:
        if k not in d and k not in OPTIONAL_KEYS:
            P.append('%s: missing key' % k)
    for k in d:
        if k not in MAP_KEYS and k not in OPTIONAL_KEYS:
            P.append('%s: unknown key (expected %s)' % (k, ', '.join(MAP_KEYS)))
    if d.get('frame', 'world') != 'world':
        P.append("frame: must be 'world', got %r" % (d.get('frame'),))
    n = N_CHANNELS

    def nlist(key, positive):
        v = d.get(key)
        a = None if v is None else _vec(v, n, key, P)
        if a is not None and positive and np.any(a <= 0):
            P.append('%s: every value must be > 0, got %r' % (key, list(a)))
            return None
        return a

    lengths, heights = nlist('channel_lengths', True), nlist('channel_heights', False)
    channels = []
    wall = d.get('uav_wall')
    if wall is not None:
        if not isinstance(wall, list) or len(wall) != n:
            P.append('uav_wall: expected a list of %d channels, got %r' % (n, wall))
        else:
            for i, c in enumerate(wall):
                m = _obj(c, 'uav_wall[%d]' % i, P, ('center', 'heading'))
                if m is None:
                    continue
                ctr = _vec(m['center'], 2, 'uav_wall[%d].center' % i, P)
                h = _num(m['heading'], 'uav_wall[%d].heading' % i, P)
                if ctr is not None and h is not None and lengths is not None:
                    channels.append(MapChannel(i, ctr, h, float(lengths[i]),
                                               0.0 if heights is None else float(heights[i])))
    stack = None
    if d.get('uav_stack') is not None:
        m = _obj(d['uav_stack'], 'uav_stack', P, ('center', 'heading'))
        size = _vec(d.get('uav_stack_size'), 2, 'uav_stack_size', P)
        if m is not None:
            ctr = _vec(m['center'], 2, 'uav_stack.center', P)
            h = _num(m['heading'], 'uav_stack.heading', P)
            if ctr is not None and h is not None and size is not None:
                if np.any(size <= 0):
                    P.append('uav_stack_size: must be > 0, got %r' % (list(size),))
                stack = StackMap(ctr, h, size)
    lines = []
    bl = d.get('brick_lines')
    if bl is not None:
        if not isinstance(bl, dict):
            P.append('brick_lines: expected a mapping colour -> line, got %r' % (bl,))
        else:
            for colour, v in bl.items():
                path = 'brick_lines.%s' % colour
                if colour not in COLOURS:
                    P.append('%s: unknown colour (expected %s)' % (path, ', '.join(COLOURS)))
                    continue
                m = _obj(v, path, P, ('center', 'heading', 'length', 'count'))
                if m is None:
                    continue
                ctr = _vec(m['center'], 2, path + '.center', P)
                h = _num(m['heading'], path + '.heading', P)
                ln = _num(m['length'], path + '.length', P)
                cnt = m['count']
                if isinstance(cnt, bool) or not isinstance(cnt, int) or cnt < 1:
                    P.append('%s.count: expected a positive integer, got %r' % (path, cnt))
                    continue
                if ln is not None and ln < 0:
                    P.append('%s.length: must be >= 0, got %r' % (path, ln))
                    continue
                if ctr is not None and h is not None and ln is not None:
                    lines.append(BrickLine(colour, ctr, h, ln, cnt))
    warnings = d.get('warnings', [])
    if not isinstance(warnings, list):
        P.append('warnings: expected a list of strings, got %r' % (warnings,))
    stamp = _num(d.get('stamp', 0.0), 'stamp', P)
    if P:
        raise ArenaMapError(P)
    return ArenaMap(channels, lines, stack, str(d.get('source_uav', '')), stamp,
                    [str(w) for w in warnings])


def save_map(amap, path, header=None):
    """Write an ArenaMap to path (atomically: a temporary file renamed over it)."""
    d = map_to_dict(amap)
    text = dump_arena_yaml({k: v for k, v in d.items() if k != 'brick_lines'},
                           header or 'Topological map of the arena (wall_building mapping); '
                                     'format: src/wall_building/mapping/arena_map_io.py')
    text += 'brick_lines:%s\n' % ('' if d['brick_lines'] else ' {}')
    for colour, line in d['brick_lines'].items():
        text += '  %s: %s\n' % (colour, yaml.safe_dump(line, default_flow_style=True, sort_keys=False,
                                                      width=1 << 30).strip())
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix='.map_', suffix='.yaml', dir=folder)
    with os.fdopen(fd, 'w') as f:
        f.write(text)
    os.replace(tmp, path)
    return path


def load_map(path):
    """ArenaMap from a map file; raises ArenaMapError naming the file and every problem."""
    try:
        with open(path) as f:
            d = yaml.safe_load(f)
    except (OSError, yaml.YAMLError) as e:
        raise ArenaMapError(['%s: cannot read: %s' % (path, e)])
    try:
        return map_from_dict(d)
    except ArenaMapError as e:
        raise ArenaMapError(['%s: %s' % (path, p) for p in e.problems])


def merge_into_arena(arena_dict, amap):
    """Copy of an arena dict (arena file format) with uav_wall and uav_stack taken from the map."""
    out = dict(arena_dict)
    d = map_to_dict(amap)
    out['uav_wall'] = d['uav_wall']
    out['uav_stack'] = d['uav_stack']
    return out
