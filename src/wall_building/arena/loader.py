"""Read, validate and write arena files (format: docs/arena_format.md).

``load_arena(path_or_dict)`` returns an ``Arena`` or raises ``ArenaError`` listing *all* problems,
one per line, each starting with the offending key path (``uav_wall[2].heading: ...``).
"""
import itertools
import math
import os

import numpy as np
import yaml

from . import constants as K
from .geometry import convexity_problems, inside_depth, polygons_overlap, ccw, rect_corners
from .model import Arena, BrickStack, Channel, TakeoffArea, UgvWall
from .w_shape import check_w

NESTED_FREE_KEYS = ('name', 'notes')     # accepted (and ignored) in any object
TOP_KEYS = ('frame', 'border', 'takeoff_area', 'uav_start', 'uav_wall', 'ugv_wall', 'uav_stack',
            'ugv_stack', 'pattern')


class ArenaError(ValueError):
    """Invalid arena; ``problems`` is the list of 'key.path: message' strings."""

    def __init__(self, problems):
        self.problems = list(problems)
        super().__init__('\n'.join(self.problems))

    def __str__(self):
        return '\n'.join(self.problems)


# --- parsing helpers: each returns None (and records a problem) on bad input -------------------

def _is_num(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _number(v, path, P, positive=False):
    if not _is_num(v):
        P.append('%s: expected a number, got %r' % (path, v))
        return None
    v = float(v)
    if not math.isfinite(v):
        P.append('%s: must be finite, got %r' % (path, v))
        return None
    if positive and v <= 0:
        P.append('%s: must be > 0, got %g' % (path, v))
        return None
    return v


def _vector(v, n, path, P, what='[x, y]'):
    if not isinstance(v, (list, tuple)) or len(v) != n:
        P.append('%s: expected %s, got %r' % (path, what, v))
        return None
    vals = [_number(x, '%s[%d]' % (path, i), P) for i, x in enumerate(v)]
    return None if any(x is None for x in vals) else np.array(vals)


def _mapping(v, path, P, required, optional=()):
    if not isinstance(v, dict):
        P.append('%s: expected a mapping with keys %s, got %r' % (path, ', '.join(required), v))
        return None
    ok = True
    for k in required:
        if k not in v:
            P.append('%s: missing key %r' % (path, k))
            ok = False
    for k in v:
        if k not in required and k not in optional and k not in NESTED_FREE_KEYS:
            P.append('%s.%s: unknown key (expected %s)' % (path, k, ', '.join(required + tuple(optional))))
            ok = False
    return v if ok else None


def _pose(v, path, P, extra=()):
    """{center: [x, y], heading: h, ...} -> (center, heading, raw dict) or None."""
    m = _mapping(v, path, P, ('center', 'heading'), extra)
    if m is None:
        return None
    c = _vector(m['center'], 2, path + '.center', P)
    h = _number(m['heading'], path + '.heading', P)
    return None if c is None or h is None else (c, h, m)


def _list(v, path, P, n=None, min_n=0):
    if not isinstance(v, list):
        P.append('%s: expected a list, got %r' % (path, v))
        return None
    if n is not None and len(v) != n:
        P.append('%s: expected %d entries, got %d' % (path, n, len(v)))
        return None
    if len(v) < min_n:
        P.append('%s: expected at least %d entries, got %d' % (path, min_n, len(v)))
        return None
    return v


def _pattern_entry(v, channel, path, P):
    """A layer pattern of one channel as a letter string, or None."""
    if isinstance(v, (list, tuple)):
        items = v
    elif isinstance(v, str):
        items = list(v.strip())
    else:
        P.append('%s: expected a string of colour letters, got %r' % (path, v))
        return None
    try:
        letters = ''.join(K.BRICK_TYPES[K.colour_name(x)].letter for x in items)
    except ValueError as e:
        P.append('%s: %s' % (path, e))
        return None
    want = K.CHANNEL_COMPOSITION[channel]
    n_want = sum(want.values())
    desc = ', '.join('%d %s' % (n, c) for c, n in want.items())
    shown = letters if isinstance(v, str) else v
    if len(letters) != n_want:
        P.append('%s: %r has %d bricks, expected %d (%s)' % (path, shown, len(letters), n_want, desc))
        return None
    got = {c: letters.count(c) for c in set(letters)}
    if got != want:
        P.append('%s: %r has %s, expected %s' % (
            path, shown, ', '.join('%d %s' % (got[c], c) for c in sorted(got)), desc))
        return None
    return letters


# --- main entry points -----------------------------------------------------------------------

def read_arena_file(path):
    """Parsed YAML of an arena file; ArenaError for a missing file or a YAML syntax error."""
    try:
        with open(path, 'r') as f:
            text = f.read()
    except OSError as e:
        raise ArenaError(['%s: cannot read file: %s' % (path, e.strerror or e)])
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as e:
        mark = getattr(e, 'problem_mark', None)
        where = ' at line %d, column %d' % (mark.line + 1, mark.column + 1) if mark else ''
        msg = getattr(e, 'problem', None) or str(e)
        raise ArenaError(['%s: YAML syntax error%s: %s' % (path, where, msg)])


def load_arena(src):
    """Arena from a file path, a parsed dict or an Arena (returned as is); raises ArenaError."""
    if isinstance(src, Arena):
        return src
    data = read_arena_file(src) if isinstance(src, (str, bytes, os.PathLike)) else src
    arena, problems = parse_arena(data)
    if problems:
        raise ArenaError(problems)
    return arena


def validate_arena(src):
    """List of problems (empty when valid) of a path / dict; never raises ArenaError."""
    try:
        data = read_arena_file(src) if isinstance(src, (str, bytes, os.PathLike)) else src
    except ArenaError as e:
        return e.problems
    return parse_arena(data)[1]


def parse_arena(d):
    """(Arena or None, problems): parse and validate a dict in the arena file format."""
    P = []
    if not isinstance(d, dict):
        return None, ['top level: expected a mapping with keys %s, got %r'
                      % (', '.join(TOP_KEYS), type(d).__name__)]
    for k in TOP_KEYS:
        if k not in d:
            P.append('%s: missing key' % k)
    g = {k: d.get(k) for k in TOP_KEYS}
    if 'frame' in d and g['frame'] != 'world':
        P.append("frame: must be 'world', got %r" % (g['frame'],))

    border = None
    if g['border'] is not None:
        raw = _list(g['border'], 'border', P, min_n=3)
        if raw is not None:
            pts = [_vector(p, 2, 'border[%d]' % i, P) for i, p in enumerate(raw)]
            if all(p is not None for p in pts):
                cp = convexity_problems(np.array(pts))
                P.extend('border: %s' % m for m in cp)
                border = None if cp else ccw(np.array(pts))

    takeoff = None
    if g['takeoff_area'] is not None:
        r = _pose(g['takeoff_area'], 'takeoff_area', P, ('size',))
        if r is not None:
            size = _vector(r[2].get('size', list(K.TAKEOFF_SIZE)), 2, 'takeoff_area.size', P,
                           '[length, width]')
            if size is not None and min(size) <= 0:
                P.append('takeoff_area.size: must be > 0, got %r' % (list(size),))
            elif size is not None:
                takeoff = TakeoffArea(r[0], r[1], (float(size[0]), float(size[1])))

    starts = None
    if g['uav_start'] is not None:
        raw = _list(g['uav_start'], 'uav_start', P, n=3)
        if raw is not None:
            vs = [_vector(s, 3, 'uav_start[%d]' % i, P, '[x, y, heading]') for i, s in enumerate(raw)]
            if all(v is not None for v in vs):
                starts = [tuple(float(a) for a in v) for v in vs]

    wall = None
    if g['uav_wall'] is not None:
        raw = _list(g['uav_wall'], 'uav_wall', P, n=K.N_CHANNELS)
        if raw is not None:
            ps = [_pose(c, 'uav_wall[%d]' % i, P) for i, c in enumerate(raw)]
            if all(p is not None for p in ps):
                wall = ps

    ugv_walls = None
    if g['ugv_wall'] is not None:
        raw = _list(g['ugv_wall'], 'ugv_wall', P)
        if raw is not None:
            out = []
            for i, w in enumerate(raw):
                r = _pose(w, 'ugv_wall[%d]' % i, P, ('length',))
                if r is None:
                    continue
                if 'length' not in r[2]:
                    P.append('ugv_wall[%d]: missing key %r' % (i, 'length'))
                    continue
                ln = _number(r[2]['length'], 'ugv_wall[%d].length' % i, P, positive=True)
                if ln is not None:
                    out.append(UgvWall(r[0], r[1], (ln, K.UGV_WALL_WIDTH)))
            ugv_walls = out if len(out) == len(raw) else None

    stacks = {}
    for key, kind, size in (('uav_stack', 'uav', K.UAV_STACK_SIZE), ('ugv_stack', 'ugv', K.UGV_STACK_SIZE)):
        if g[key] is not None:
            r = _pose(g[key], key, P)
            if r is not None:
                stacks[key] = BrickStack(r[0], r[1], size, kind)

    pattern = None
    if g['pattern'] is not None:
        m = _mapping(g['pattern'], 'pattern', P, tuple('layer%d' % (L + 1) for L in range(K.N_LAYERS)))
        if m is not None:
            layers = []
            for L in range(K.N_LAYERS):
                key = 'pattern.layer%d' % (L + 1)
                raw = _list(m['layer%d' % (L + 1)], key, P, n=K.N_CHANNELS)
                if raw is not None:
                    layers.append([_pattern_entry(v, c, '%s[%d]' % (key, c), P) for c, v in enumerate(raw)])
                else:
                    layers.append(None)
            if all(ly is not None and all(e is not None for e in ly) for ly in layers):
                pattern = layers

    channels = None
    if wall is not None:
        pats = pattern or [[''] * K.N_CHANNELS] * K.N_LAYERS
        channels = [Channel(i, c, h, K.CHANNEL_LENGTH, tuple(pats[L][i] for L in range(K.N_LAYERS)))
                    for i, (c, h, _) in enumerate(wall)]
        for p in check_w(channels):
            key = 'uav_wall' if p.channel < 0 else 'uav_wall[%d]%s' % (p.channel, '.' + p.field if p.field else '')
            P.append('%s: %s' % (key, p.message))

    _check_geometry(border, takeoff, starts, channels, ugv_walls, stacks, P)

    if P:
        return None, P
    extra = {k: v for k, v in d.items() if k not in TOP_KEYS}
    return Arena(border, takeoff, starts, channels, ugv_walls, stacks['uav_stack'],
                 stacks['ugv_stack'], extra), []


def _check_geometry(border, takeoff, starts, channels, ugv_walls, stacks, P):
    """Containment in the border, pairwise overlaps and UAV start checks (on what parsed)."""
    objects = []        # (key, label, corners, margin, group)
    if takeoff is not None:
        objects.append(('takeoff_area', 'the take-off area', takeoff.corners(), 0.0, 'takeoff'))
    for c in channels or []:
        objects.append(('uav_wall[%d].center' % c.index, 'UAV wall channel %d' % c.index,
                        c.footprint(), K.STRUCTURE_BORDER_MARGIN, ('w', c.index)))
    for i, w in enumerate(ugv_walls or []):
        objects.append(('ugv_wall[%d].center' % i, 'UGV wall segment %d' % i, w.corners(),
                        K.STRUCTURE_BORDER_MARGIN, 'ugv_wall'))
    for key, label in (('uav_stack', 'the UAV brick stack'), ('ugv_stack', 'the UGV brick stack')):
        if key in stacks:
            objects.append((key + '.center', label, stacks[key].corners(),
                            K.STRUCTURE_BORDER_MARGIN, key))
    if border is not None:
        for key, label, corners, margin, _ in objects:
            depth = float(np.min(inside_depth(border, corners)))
            if depth < margin - 1e-9:
                where = ('%.2f m outside the border' % -depth) if depth < 0 else \
                        ('only %.2f m from the border' % depth)
                P.append('%s: %s must be inside the border with a %.1f m margin (a corner is %s)'
                         % (key, label, margin, where))
    for a, b in itertools.combinations(objects, 2):
        if a[4] == b[4] == 'ugv_wall':
            continue                    # segments of one UGV wall may touch
        if isinstance(a[4], tuple) and isinstance(b[4], tuple):
            # W blocks whose ends meet (a vertex) may touch within W_JOINT_CONTACT of that vertex
            ca, cb = channels[a[4][1]], channels[b[4][1]]
            ends = [(float(np.linalg.norm(pa - pb)), sa, sb)
                    for sa, pa in ((-1.0, ca.start), (1.0, ca.end))
                    for sb, pb in ((-1.0, cb.start), (1.0, cb.end))]
            gap, sa, sb = min(ends)
            if gap <= K.W_CONTINUITY_TOL:
                cut = K.W_JOINT_CONTACT
                a_short = rect_corners(ca.center - sa * 0.5 * cut * ca.direction, ca.heading,
                                       ca.length - cut, K.FOOTPRINT_WIDTH)
                b_short = rect_corners(cb.center - sb * 0.5 * cut * cb.direction, cb.heading,
                                       cb.length - cut, K.FOOTPRINT_WIDTH)
                if polygons_overlap(a_short, b[2]) or polygons_overlap(a[2], b_short):
                    P.append('%s: %s overlaps %s farther than %.2f m from their shared vertex'
                             % (b[0], b[1], a[1], cut))
                continue
        if polygons_overlap(a[2], b[2]):
            P.append('%s: %s overlaps %s (%s)' % (b[0], b[1], a[1], a[0].split('.')[0]))
    if starts is not None:
        for i, (x, y, _) in enumerate(starts):
            if takeoff is not None and not takeoff.contains(np.array([x, y]), K.UAV_START_TAKEOFF_MARGIN):
                P.append('uav_start[%d]: UAV%d start (%.2f, %.2f) must be inside the take-off area, '
                         '%.1f m from its edges' % (i, i + 1, x, y, K.UAV_START_TAKEOFF_MARGIN))
        for i, j in itertools.combinations(range(len(starts)), 2):
            dist = math.hypot(starts[i][0] - starts[j][0], starts[i][1] - starts[j][1])
            if dist < K.UAV_START_MIN_SEPARATION:
                P.append('uav_start[%d]: UAV%d start is %.2f m from UAV%d (min %.1f m)'
                         % (j, j + 1, dist, i + 1, K.UAV_START_MIN_SEPARATION))


# --- writing ---------------------------------------------------------------------------------

def _flow(key, value):
    s = yaml.safe_dump({key: value}, default_flow_style=True, width=1 << 30, sort_keys=False).strip()
    return s[1:-1]


def dump_arena_yaml(d, header=None):
    """YAML text of an arena dict: one line per object, top-level keys in format order."""
    lines = ['# ' + h if h else '#' for h in (header or '').splitlines()]
    keys = [k for k in d if k not in TOP_KEYS] + [k for k in TOP_KEYS if k in d]
    for k in keys:
        v = d[k]
        if isinstance(v, list) and v and all(isinstance(e, (list, dict)) for e in v) and k != 'border':
            lines.append('%s:' % k)
            lines.extend('  - ' + _flow('x', e)[3:] for e in v)
        elif k == 'pattern' and isinstance(v, dict):
            lines.append('%s:' % k)
            lines.extend('  ' + _flow(sk, sv) for sk, sv in v.items())
        else:
            lines.append(_flow(k, v))
    return '\n'.join(lines) + '\n'


def save_arena(arena, path, header=None):
    """Write an Arena (or an arena dict) to path as YAML, with an optional '#' header comment."""
    d = arena.to_dict() if isinstance(arena, Arena) else arena
    with open(path, 'w') as f:
        f.write(dump_arena_yaml(d, header))
    return path
