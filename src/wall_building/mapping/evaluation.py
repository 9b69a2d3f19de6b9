"""Errors of a topological arena map against the ground-truth arena (issue 5 acceptance), ROS-free.

``evaluate_map(amap, arena)`` compares a ``mapping.ArenaMap`` (what the scanning UAV shares) with
the ``arena.Arena`` it was made from; ``failed_evaluation(arena, reason)`` is the record of a run
that produced no map (the failure is reported, never hidden); ``summarize`` aggregates several
runs and checks them against the acceptance thresholds of issue 5; ``format_*`` print them.

Definitions (frame world [m], headings [rad] ccw from +x).  Every mapped position is first moved
by an offset: none (raw), the scanning UAV's mean GPS offset during the scan (``offset``), or per
object the offset while the UAV was seen near it (``offsets`` from ``seen_offsets``):

* ``w_order_correct``: strict, by the arena format's numbering rule: for every i the true channel
  nearest to mapped channel i is true channel i (so the four are a permutation, not mirrored),
  and mapped channel i runs in the same direction along the chain as true channel i (directed
  heading difference below 90 deg).
* ``channel_center_error_m`` / ``channel_heading_error_rad``: per index i, |centre_i - truth_i|
  and |wrap(heading_i - truth_i)| (directed: a reversed channel is off by pi).
* ``uav_stack_correct``: the mapped UAV stack centre lies inside the true 8 x 4 m UAV stack area
  (and so not on the UGV stack) and the mapped row axis agrees with the true one within
  ``STACK_AXIS_TOLERANCE`` (mod pi).
* ``brick_line_error_m`` (per colour): how far the mapped line of a colour lies from the true
  one, measured across the rows: the lateral component (perpendicular to the true rows) of the
  difference between the mapped line centre and the true line centre, the mean of that colour's
  UAV-stack brick centres (map_types.BrickLine).  The along-row component depends only on which
  of the colour's bricks had enough corrections to count (one missed ORANGE brick of four moves
  the mean by 1 m) and is reported apart as ``brick_line_along_error_m``, with the full distance
  ``brick_line_center_error_m``.  A colour of the truth missing from the map is NaN there and
  listed in ``missing_lines``.
"""
from dataclasses import asdict, dataclass, field
import json
import math
from typing import Dict, List

import numpy as np

from ..arena.constants import COLOURS
from ..arena.geometry import direction, lateral, line_angle_diff, wrap_angle

ORDER_HEADING_TOLERANCE = math.pi / 2     # [rad] directed heading difference of 'same direction'
STACK_AXIS_TOLERANCE = math.radians(20)   # [rad] row axis agreement of the UAV stack (mod pi)
# Acceptance of issue 5 over the generated arenas (the issue text; the paper gives no numbers).
ACCEPTANCE = {'w_order_rate': 1.0, 'uav_stack_rate': 1.0,
              'channel_center_median_m': 0.15, 'channel_center_max_m': 0.40,
              'channel_heading_median_rad': 0.03, 'brick_line_max_m': 0.30}
NAN = float('nan')
# A place counts as seen while the scanning UAV's true position is this close [m]: the cameras'
# ground footprint from the 4.5 m scanning altitude reaches 2.5-2.8 m across the track (paper
# Sec. 8.1: robust detection in a 5 x 3 m area; mapping_synth.ScanConfig).
SEEN_RADIUS = 3.0


@dataclass
class MapEvaluation:
    """Errors of one map against its arena (fields as in the module docstring).  map_ok false:
    no map was produced (``failure`` says why) and every error is NaN, every check false."""
    map_ok: bool
    failure: str = ''
    w_order_correct: bool = False
    uav_stack_correct: bool = False
    channel_center_error_m: List[float] = field(default_factory=lambda: [NAN] * 4)
    channel_heading_error_rad: List[float] = field(default_factory=lambda: [NAN] * 4)
    channel_length_error_m: List[float] = field(default_factory=lambda: [NAN] * 4)
    nearest_truth_channel: List[int] = field(default_factory=lambda: [-1] * 4)
    uav_stack_center_error_m: float = NAN
    uav_stack_axis_error_rad: float = NAN
    brick_line_error_m: Dict[str, float] = field(default_factory=dict)
    brick_line_along_error_m: Dict[str, float] = field(default_factory=dict)
    brick_line_center_error_m: Dict[str, float] = field(default_factory=dict)
    missing_lines: List[str] = field(default_factory=list)
    warnings: List[str] = field(default_factory=list)

    def to_dict(self):
        """JSON-ready dict; NaN becomes None (JSON has no NaN)."""
        return jsonable(asdict(self))

    def to_json(self, **extra):
        d = dict(extra)
        d.update(self.to_dict())
        return json.dumps(d, sort_keys=False, allow_nan=False)


def jsonable(x):
    """x with every non-finite float (nested in dicts, lists) replaced by None, for JSON."""
    if isinstance(x, float):
        return x if math.isfinite(x) else None
    if isinstance(x, dict):
        return {k: jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [jsonable(v) for v in x]
    return x


def truth_lines(arena):
    """{colour: (2,) true line centre [m]}: the mean of the colour's UAV-stack brick centres."""
    out = {}
    for colour in COLOURS:
        pts = np.array([b.center[:2] for b in arena.uav_bricks() if b.colour == colour])
        if len(pts):
            out[colour] = pts.mean(axis=0)
    return out


def failed_evaluation(arena, reason, warnings=()):
    """The record of a run without a map (e.g. the mapper refused: 'walls: only 3 wall clusters')."""
    lines = sorted(truth_lines(arena))
    nan = {c: NAN for c in lines}
    return MapEvaluation(map_ok=False, failure=str(reason) or 'no map', brick_line_error_m=dict(nan),
                         brick_line_along_error_m=dict(nan), brick_line_center_error_m=dict(nan),
                         missing_lines=lines, warnings=list(warnings))


def seen_offsets(track, arena, radius=SEEN_RADIUS):
    """The GPS frame in which the objects of the arena were measured: the scanning UAV's offset
    (estimate - truth) [m] averaged over the scan samples while its true position was within
    radius [m] of the object: each channel's segment, and the UAV stack's bricks (the brick lines
    are placed by the layout fitted across the whole stack, bricks_topology.brick_lines, so they
    are in the stack's frame).  The offset drifts during the scan (evaluate_mapping seed 2: by
    1.3 m in x), so its mean over the whole scan is not the frame a given object was seen in.
    track: (T, 5) rows [t, truth x, truth y, offset x, offset y] (ros/mapping_scan_flight).
    Returns {'channels': [(2,)], 'stack': (2,), 'unseen': [names]}; an object never within
    radius gets the track's mean offset and is named in 'unseen'.  Raises ValueError on a bad
    track."""
    tr = np.asarray(track, dtype=float)
    if tr.ndim != 2 or tr.shape[1] != 5 or len(tr) == 0 or not np.all(np.isfinite(tr)):
        raise ValueError('track: expected rows [t, x, y, dx, dy] of finite numbers, got shape %s'
                         % (tr.shape,))
    pos, off = tr[:, 1:3], tr[:, 3:5]
    unseen = []

    def avg(near, name):
        if not np.any(near):
            unseen.append(name)
            return off.mean(axis=0)
        return off[near].mean(axis=0)

    chans = [avg(_segment_distance(pos, c.start, c.end) <= radius, 'channel %d' % c.index)
             for c in arena.channels]
    pts = np.array([b.center[:2] for b in arena.uav_bricks()], dtype=float).reshape(-1, 2)
    near = np.min(np.hypot(pos[:, None, 0] - pts[None, :, 0], pos[:, None, 1] - pts[None, :, 1]),
                  axis=1) <= radius if len(pts) else np.zeros(len(pos), bool)
    return {'channels': chans, 'stack': avg(near, 'UAV stack'), 'unseen': unseen}


def _finite(*v):
    try:
        flat = np.concatenate([np.ravel(np.asarray(x, dtype=float)) for x in v])
    except (TypeError, ValueError):
        return False
    return bool(np.all(np.isfinite(flat)))


def evaluate_map(amap, arena, offset=None, offsets=None):
    """MapEvaluation of ``amap`` (mapping.ArenaMap) against ``arena`` (arena.Arena).  A map that
    is malformed (not 4 channels, non-finite numbers) is evaluated as a failure, not an error.

    :param offset: (2,) [m] subtracted from every mapped position before the comparison: the
        scanning UAV's mean position error (estimate - truth) during the scan.  The map lives in
        the UAV's drifting GPS frame, the frame every UAV flies in; without it the errors contain
        that drift (0.7 m per axis in the simulator, config/control.yaml).
    :param offsets: per object instead, {'channels': [(2,)] * 4, 'stack': (2,) (also the lines')}
        (seen_offsets: the frame each object was seen in); overrides offset for the keys it has."""
    off = np.zeros(2) if offset is None else np.asarray(offset, dtype=float)[:2]
    if not _finite(off):
        return failed_evaluation(arena, 'offset %r is not finite' % (offset,))
    offsets = offsets or {}
    ch_off = [np.asarray(o, dtype=float)[:2] for o in offsets.get('channels', [off] * len(arena.channels))]
    stack_off = np.asarray(offsets.get('stack', off), dtype=float)[:2]      # also the lines'
    if len(ch_off) != len(arena.channels) or not _finite(stack_off, *ch_off):
        return failed_evaluation(arena, 'per-object offsets are malformed or not finite')
    chans = list(getattr(amap, 'channels', None) or [])
    if len(chans) != len(arena.channels):
        return failed_evaluation(arena, 'map has %d channels, expected %d' % (len(chans), len(arena.channels)))
    for i, c in enumerate(chans):
        if not _finite(c.center[:2], c.heading, c.length):
            return failed_evaluation(arena, 'map channel %d is not finite' % i)
    st = amap.uav_stack
    if not _finite(st.center[:2], st.heading):
        return failed_evaluation(arena, 'map UAV stack is not finite')
    truth_c = np.array([t.center[:2] for t in arena.channels])
    ev = MapEvaluation(map_ok=True, warnings=list(getattr(amap, 'warnings', []) or []))
    for i, (m, t) in enumerate(zip(chans, arena.channels)):
        c = np.asarray(m.center, dtype=float)[:2] - ch_off[i]
        ev.channel_center_error_m[i] = float(np.hypot(*(c - t.center[:2])))
        ev.channel_heading_error_rad[i] = abs(wrap_angle(m.heading - t.heading))
        ev.channel_length_error_m[i] = abs(float(m.length) - float(t.length))
        ev.nearest_truth_channel[i] = int(np.argmin(np.hypot(*(truth_c - c).T)))
    ev.w_order_correct = (ev.nearest_truth_channel == list(range(len(chans))) and
                          all(h < ORDER_HEADING_TOLERANCE for h in ev.channel_heading_error_rad))
    ts = arena.uav_stack
    centre = np.asarray(st.center, dtype=float)[:2] - stack_off
    ev.uav_stack_center_error_m = float(np.hypot(*(centre - ts.center[:2])))
    ev.uav_stack_axis_error_rad = float(line_angle_diff(st.heading, ts.heading))
    ev.uav_stack_correct = bool(ts.contains(centre)) and ev.uav_stack_axis_error_rad < STACK_AXIS_TOLERANCE
    u, v = direction(ts.heading), lateral(ts.heading)
    mapped = {ln.colour: ln for ln in getattr(amap, 'lines', [])}
    for colour, tc in sorted(truth_lines(arena).items()):
        ln = mapped.get(colour)
        if ln is None or not _finite(ln.center[:2]):
            for errs in (ev.brick_line_error_m, ev.brick_line_along_error_m, ev.brick_line_center_error_m):
                errs[colour] = NAN
            ev.missing_lines.append(colour)
            continue
        d = np.asarray(ln.center, dtype=float)[:2] - stack_off - tc
        ev.brick_line_error_m[colour] = abs(float(d @ v))
        ev.brick_line_along_error_m[colour] = abs(float(d @ u))
        ev.brick_line_center_error_m[colour] = float(np.hypot(*d))
    return ev


# --- the detection map behind a map ------------------------------------------------------------
def _segment_distance(p, a, b):
    v = b - a
    t = np.clip(((p - a) @ v) / max(float(v @ v), 1e-12), 0.0, 1.0)
    return np.hypot(*(p - (a + np.outer(t, v))).T)


def hypothesis_stats(hypotheses, arena, wall_distance=1.0, brick_distance=0.3, brick_corrections=6,
                     offset=None):
    """How much of a detection map is real: ``hypotheses`` = [(type, (x, y), corrections)] (type
    as in msg/Detection.msg, 10 = wall).  Walls with >= 1 correction (the wall mapper's input)
    within ``wall_distance`` [m] of a UAV channel segment are true, the others false (UGV walls
    count as false: the mapper must drop them); bricks with >= ``brick_corrections`` (the brick
    mapper's input) within ``brick_distance`` [m] of a true brick centre are true.  Also the most
    corrections of any true channel hypothesis.  ``offset`` as in evaluate_map."""
    off = np.zeros(2) if offset is None else np.asarray(offset, dtype=float)[:2]
    walls = np.array([[*xy] for t, xy, c in hypotheses if t == 10 and c >= 1], float).reshape(-1, 2) - off
    wall_c = np.array([c for t, _, c in hypotheses if t == 10 and c >= 1], int)
    bricks = np.array([[*xy] for t, xy, c in hypotheses if t != 10 and c >= brick_corrections],
                      float).reshape(-1, 2) - off
    if len(walls):
        d = np.min([_segment_distance(walls, c.start, c.end) for c in arena.channels], axis=0)
        true_walls = d <= wall_distance
    else:
        true_walls = np.zeros(0, bool)
    truth = np.array([b.center[:2] for b in arena.bricks()])
    if len(bricks):
        true_bricks = np.min(np.hypot(bricks[:, None, 0] - truth[None, :, 0],
                                      bricks[:, None, 1] - truth[None, :, 1]), axis=1) <= brick_distance
    else:
        true_bricks = np.zeros(0, bool)
    return {'walls': int(len(walls)), 'walls_true': int(true_walls.sum()),
            'wall_max_corrections_true': int(wall_c[true_walls].max()) if true_walls.any() else 0,
            'bricks': int(len(bricks)), 'bricks_true': int(true_bricks.sum())}


# --- several runs -------------------------------------------------------------------------------
def _stats(values):
    v = np.array([x for x in values if math.isfinite(x)], dtype=float)
    if not len(v):
        return NAN, NAN
    return float(np.median(v)), float(np.max(v))


def summarize(evals):
    """Aggregate of several MapEvaluations: rates of the two checks (failed runs count as wrong),
    median / max of all channel centre and heading errors and the max brick-line error over the
    runs that produced a map, and per acceptance key of issue 5 the value and whether it passes.
    A run without a map, or with a colour missing, fails the brick-line criterion."""
    n = len(evals)
    if n == 0:
        raise ValueError('summarize: no evaluations')
    ok = [e for e in evals if e.map_ok]
    cc = [x for e in ok for x in e.channel_center_error_m]
    hh = [x for e in ok for x in e.channel_heading_error_rad]
    ll = [x for e in ok for x in e.brick_line_error_m.values()]
    c_med, c_max = _stats(cc)
    h_med, h_max = _stats(hh)
    _, l_max = _stats(ll)
    complete = len(ok) == n and not any(e.missing_lines for e in ok)
    values = {'w_order_rate': sum(e.w_order_correct for e in evals) / n,
              'uav_stack_rate': sum(e.uav_stack_correct for e in evals) / n,
              'channel_center_median_m': c_med, 'channel_center_max_m': c_max,
              'channel_heading_median_rad': h_med, 'brick_line_max_m': l_max if complete else NAN}
    passed = {}
    for k, target in ACCEPTANCE.items():
        v = values[k]
        passed[k] = bool(math.isfinite(v) and (v >= target if k.endswith('_rate') else v <= target))
    return {'runs': n, 'maps': len(ok), 'failures': [e.failure for e in evals if not e.map_ok],
            'values': values, 'targets': dict(ACCEPTANCE), 'passed': passed,
            'channel_heading_max_rad': h_max, 'all_passed': all(passed.values())}


def _f(x, fmt='%.3f'):
    return fmt % x if isinstance(x, (int, float)) and math.isfinite(x) else '-'


def _max(xs):
    xs = [x for x in xs if math.isfinite(x)]
    return max(xs) if xs else NAN


def format_evaluation(ev, label=''):
    """Human-readable lines of one MapEvaluation."""
    head = 'mapping evaluation%s:' % (' (%s)' % label if label else '')
    if not ev.map_ok:
        return [head, '  NO MAP: %s' % ev.failure] + ['  warning: %s' % w for w in ev.warnings]
    out = [head,
           '  W order correct: %s (nearest true channel per mapped channel: %s)'
           % (ev.w_order_correct, ev.nearest_truth_channel),
           '  UAV stack correct: %s (centre error %s m, row axis error %s rad)'
           % (ev.uav_stack_correct, _f(ev.uav_stack_center_error_m), _f(ev.uav_stack_axis_error_rad)),
           '  channel centre error [m]:   ' + ' '.join(_f(x) for x in ev.channel_center_error_m),
           '  channel heading error [rad]: ' + ' '.join(_f(x) for x in ev.channel_heading_error_rad),
           '  channel length error [m]:   ' + ' '.join(_f(x) for x in ev.channel_length_error_m),
           '  brick line error across rows [m]: ' + ', '.join(
               '%s %s (along %s)' % (c, _f(v), _f(ev.brick_line_along_error_m[c]))
               for c, v in ev.brick_line_error_m.items())]
    if ev.missing_lines:
        out.append('  missing brick lines: %s' % ', '.join(ev.missing_lines))
    out += ['  map warning: %s' % w for w in ev.warnings]
    return out


def format_table(labels, evals, summary):
    """Summary table of several runs (one row each) and the acceptance check."""
    rows = ['%-10s %-5s %-7s %-6s %-12s %-12s %-12s %s' % (
        'arena', 'map', 'W order', 'stack', 'centre max', 'heading max', 'line max', 'failure')]
    for label, e in zip(labels, evals):
        rows.append('%-10s %-5s %-7s %-6s %-12s %-12s %-12s %s' % (
            label, 'yes' if e.map_ok else 'NO', e.w_order_correct, e.uav_stack_correct,
            _f(_max(e.channel_center_error_m)), _f(_max(e.channel_heading_error_rad), '%.4f'),
            _f(_max(list(e.brick_line_error_m.values()))), e.failure[:60]))
    v, t, p = summary['values'], summary['targets'], summary['passed']
    rows.append('acceptance (issue 5, over %d arena(s); the issue asks for 20):' % summary['runs'])
    for k in ACCEPTANCE:
        cmp = '>=' if k.endswith('_rate') else '<='
        rows.append('  %-28s %-8s target %s %-6g %s' % (k, _f(v[k]), cmp, t[k], 'pass' if p[k] else 'FAIL'))
    return rows
