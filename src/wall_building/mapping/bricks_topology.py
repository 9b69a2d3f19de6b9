"""Brick part of the topological mapper (paper Sec. 5.5, 8.1), ROS-free: from the brick hypotheses
of a detection map to the UAV stack area and one line per brick colour.

Steps (each a function, tested on its own):
 1. ``group_bricks``: hypotheses of different colours at one place are one brick that votes on its
    colour (blue bricks read as green, Sec. 8.1), then ``filter_bricks`` drops bricks with fewer
    than min_corrections, bricks on the wall (too high, or near a mapped channel: bricks placed
    before a restart, Sec. 8.5) and false positives in the take-off area (Sec. 8.1);
 2. ``split_stacks``: a two-component Gaussian mixture on (x, y) separates the UAV and UGV stacks;
    bricks within keep_distance of their cluster mean are kept; PCA per cluster; the paper takes
    the wider one as the UAV stack, here stack_choice weighs its size, colour layout and colour
    counts against the UGV stack's (Sec. 1.2); clusters that touch are one stack;
 3. ``robust.iterative_median`` with outlier removal on the UAV stack;
 4. ``stack_frame`` + ``brick_lines``: the median heading of the remaining bricks gives the rows;
    the stack layout (constants.UAV_STACK_ROWS) is fitted across them (stack_rows.fit_rows: the
    positions fix the rows, the colour votes which row is which, so mislabelled bricks count in
    their row: blue read as green, Sec. 8.1); a line per colour on its rows, along them at the
    mean of their bricks (the paper: the colour's mean position).

Frame ``world`` [m]; headings [rad].  Failures raise MappingError(reason, 'bricks').
"""
from collections import Counter
from dataclasses import dataclass, field
import math
from typing import Dict, List, Optional

import numpy as np
from sklearn.mixture import GaussianMixture

from ..arena.constants import UAV_STACK_SIZE
from ..arena.geometry import ccw, inside_depth
from .detection_map import BRICK_TYPE_IDS, is_brick
from .kalman import axial_diff, axial_median, axial_mean
from .map_types import BrickLine, MappingError, StackMap
from .robust import checked_median, pca2
from .stack_choice import StackChoice, choose_uav_stack
from .stack_rows import ROW_COLOURS, fit_rows

def _fail(reason):
    return MappingError(reason, 'bricks')


@dataclass
class Brick:
    """One physical brick: xy (2,) [m], z [m], heading [rad] (mod pi), votes {colour: measurement
    count}, members (input indices).  colour = majority vote; share = its fraction."""
    xy: np.ndarray
    z: float
    heading: float
    votes: Dict[str, float]
    members: List[int]

    @property
    def total(self):
        return float(sum(self.votes.values()))

    @property
    def corrections(self):
        return int(round(self.total)) - 1

    @property
    def colour(self):
        return max(sorted(self.votes), key=lambda c: self.votes[c])

    @property
    def share(self):
        return self.votes[self.colour] / self.total


@dataclass
class BrickDiagnostics:
    """What the brick mapping saw (for tests, plots and logs)."""
    bricks: List[Brick] = field(default_factory=list)       # after filter_bricks
    dropped: Counter = field(default_factory=Counter)        # reason -> count
    clusters: List[np.ndarray] = field(default_factory=list)  # indices into bricks per GMM cluster
    widths: List[float] = field(default_factory=list)        # PCA minor std [m] per cluster
    lengths: List[float] = field(default_factory=list)       # PCA major std [m] per cluster
    uav_cluster: int = -1
    stack_choice: Optional[StackChoice] = None               # the cues of the two clusters
    stack: List[int] = field(default_factory=list)           # indices into bricks: final UAV stack
    warnings: List[str] = field(default_factory=list)


def group_bricks(objects, distance):
    """Greedy grouping of brick objects (MapObject-like) of any colour within distance [m] (xy), in
    order of decreasing corrections; each group is a Brick whose colour votes are the members'
    measurement counts (corrections + 1).  Position and heading: count-weighted means."""
    order = sorted((k for k, o in enumerate(objects) if is_brick(o.type)),
                   key=lambda k: (-objects[k].corrections, k))
    groups = []             # [sum w, sum w xy, sum w z, [h], [w], votes, members]
    for k in order:
        o = objects[k]
        xy = np.asarray(o.position[:2], dtype=float)
        best, best_d = None, None
        for g in groups:
            d = float(np.hypot(*(xy - g[1] / g[0])))
            if d <= distance and (best is None or d < best_d):
                best, best_d = g, d
        w = o.corrections + 1.0
        if best is None:
            best = [0.0, np.zeros(2), 0.0, [], [], Counter(), []]
            groups.append(best)
        best[0] += w
        best[1] = best[1] + w * xy
        best[2] += w * float(o.position[2])
        best[3].append(float(o.heading))
        best[4].append(w)
        best[5][BRICK_TYPE_IDS[o.type]] += w
        best[6].append(k)
    out = []
    for w, wxy, wz, hs, ws, votes, members in groups:
        try:
            h = axial_mean(hs, ws)
        except ValueError:
            h = hs[int(np.argmax(ws))]
        out.append(Brick(wxy / w, wz / w, h, dict(votes), members))
    return out


def _segment_distance(xy, a, b):
    d = b - a
    t = np.clip(((xy - a) @ d) / max(float(d @ d), 1e-12), 0.0, 1.0)
    return np.hypot(*(xy - (a + t[:, None] * d)).T)


def filter_bricks(bricks, params, channels=(), exclusions=(), dropped=None):
    """Bricks kept for the stack: enough corrections, not higher than max_height [m], farther than
    wall_clearance [m] from every channel (MapChannel-like with start/end), outside every
    exclusion polygon ((N, 2) convex, e.g. the take-off area) grown by exclusion_margin [m].
    dropped: optional Counter of reasons."""
    p = params
    dropped = Counter() if dropped is None else dropped
    keep = []
    polys = [ccw(np.asarray(e, dtype=float)) for e in exclusions]
    for b in bricks:
        if b.corrections < p.min_corrections:
            dropped['few corrections'] += 1
        elif b.z > p.max_height:
            dropped['too high (on the wall)'] += 1
        elif any(_segment_distance(b.xy[None, :], np.asarray(c.start), np.asarray(c.end))[0]
                 <= p.wall_clearance for c in channels):
            dropped['near a wall channel'] += 1
        elif any(float(inside_depth(q, b.xy)[0]) >= -p.exclusion_margin for q in polys):
            dropped['in an exclusion zone'] += 1
        else:
            keep.append(b)
    return keep


def _min_gap(a, b):
    return float(np.min(np.hypot(a[:, None, 0] - b[None, :, 0], a[:, None, 1] - b[None, :, 1])))


def _votes(votes):
    return ', '.join('%s %+d' % kv for kv in votes.items())


def split_stacks(xy, params, diag, colours=None):
    """Indices (into xy (N, 2)) of the UAV stack from a 2-component GMM (Sec. 5.5); which cluster
    is the UAV stack: stack_choice.choose_uav_stack (size, colour layout, colour counts; colours
    (N,) colour names, default all unknown).  Fills diag's clusters, widths, lengths, uav_cluster,
    stack_choice; raises MappingError when ambiguous."""
    p = params
    colours = np.array(['?'] * len(xy) if colours is None else list(colours))
    if len(xy) < p.min_bricks:
        raise _fail('only %d bricks left after filtering (>= %d needed for the stacks)'
                    % (len(xy), p.min_bricks))
    gmm = GaussianMixture(2, covariance_type='full', random_state=p.gmm_seed, n_init=p.gmm_inits)
    labels = gmm.fit(xy).predict(xy)
    clusters = []
    for k in range(2):
        near = np.hypot(*(xy - gmm.means_[k]).T) <= p.keep_distance
        clusters.append(np.nonzero((labels == k) & near)[0])
    if any(len(c) == 0 for c in clusters):
        diag.warnings.append('one GMM cluster has no brick within %.1f m of its mean' % p.keep_distance)
        clusters = [c for c in clusters if len(c) > 0]
        if not clusters:
            raise _fail('no brick lies within %.1f m of a GMM cluster mean' % p.keep_distance)
    if len(clusters) == 2 and _min_gap(xy[clusters[0]], xy[clusters[1]]) < p.min_stack_gap:
        diag.warnings.append('the two brick clusters touch (%.2f m apart): one stack, no UGV stack '
                             'seen' % _min_gap(xy[clusters[0]], xy[clusters[1]]))
        clusters = [np.sort(np.concatenate(clusters))]
    diag.clusters = clusters
    for c in clusters:
        _, std, _ = pca2(xy[c]) if len(c) > 1 else (None, np.zeros(2), None)
        diag.lengths.append(float(std[0]))
        diag.widths.append(float(std[1]))
    if len(clusters) == 1:
        diag.uav_cluster = 0
        return clusters[0]
    choice = choose_uav_stack(xy, colours, clusters, p)
    diag.stack_choice = choice
    if choice.uav is None:
        raise _fail('cannot tell the UAV stack from the UGV stack (%s; votes %s): cluster 0: %s; '
                    'cluster 1: %s' % (choice.reason, _votes(choice.votes), choice.cues[0].describe(),
                                       choice.cues[1].describe()))
    k = choice.uav
    if choice.disagreeing:
        diag.warnings.append('UAV stack chosen by %s; %s disagreed (UAV: %s; other: %s)'
                             % (_votes(choice.votes), ', '.join(choice.disagreeing),
                                choice.cues[k].describe(), choice.cues[1 - k].describe()))
    diag.uav_cluster = k
    return clusters[k]


def stack_frame(bricks, params, diag):
    """(median (2,), heading [rad] mod pi, keep (N,) bool) of the UAV stack bricks: iterative median
    with outlier removal (Sec. 5.5), the median heading of the remaining bricks (unwrapped about
    the PCA major axis), then bricks beyond the 8 x 4 m stack + stack_size_tolerance dropped."""
    p = params
    xy = np.array([b.xy for b in bricks])
    med = checked_median(xy, p, 'UAV stack bricks', _fail, diag.warnings)
    keep = med.keep.copy()
    _, std, axes = pca2(xy[keep])
    major = math.atan2(axes[0][1], axes[0][0])
    heading = axial_median([b.heading for b, k in zip(bricks, keep) if k], major)
    if axial_diff(heading, major) > 0.35 and std[0] > 1.2 * std[1]:
        diag.warnings.append('median brick heading %.0f deg differs from the stack axis %.0f deg'
                             % (math.degrees(heading), math.degrees(major)))
    u = np.array([math.cos(heading), math.sin(heading)])
    loc = np.stack([(xy - med.median) @ u, (xy - med.median) @ np.array([-u[1], u[0]])], axis=1)
    tol = p.stack_size_tolerance
    inside = (np.abs(loc[:, 0]) <= 0.5 * UAV_STACK_SIZE[0] + tol) & \
             (np.abs(loc[:, 1]) <= 0.5 * UAV_STACK_SIZE[1] + tol)
    if np.any(keep & ~inside):
        diag.warnings.append('dropped %d bricks outside the 8 x 4 m stack area' % int(np.sum(keep & ~inside)))
    return med.median, heading, keep & inside


def brick_lines(bricks, center, heading, params, warnings):
    """(StackMap, [BrickLine]) of the UAV stack bricks: the rows run along heading; which brick is
    in which row, and the rows' lateral positions, come from the layout fitted to the bricks
    (stack_rows.fit_rows); each colour's line lies on its rows, along them at the mean of their
    bricks, with the stack heading (oriented so that the rows follow constants.UAV_STACK_ROWS
    along +lateral) and the extent of those bricks along it."""
    p = params
    xy = np.array([b.xy for b in bricks])
    u = np.array([math.cos(heading), math.sin(heading)])
    v = np.array([-u[1], u[0]])
    fit = fit_rows((xy - center) @ v, [b.votes for b in bricks], p)
    if fit.loglik - fit.loglik_other_flip < p.row_flip_margin:
        warnings.append('UAV stack orientation (which side the colour rows are) barely determined: '
                        'log-likelihood %.1f vs %.1f reversed' % (fit.loglik, fit.loglik_other_flip))
    for (label, colour), n in sorted(fit.relabelled.items()):
        warnings.append('%d %s-labelled brick(s) lie in a %s row: counted as %s' % (n, label, colour, colour))
    if np.any(fit.rows < 0):
        warnings.append('%d brick(s) lie off every row (> %.2f m): in no line'
                        % (int(np.sum(fit.rows < 0)), p.row_gap))
    ff = float(fit.flip)
    u2, v2 = ff * u, ff * v                 # the frame in which the rows follow the layout
    along, across = (xy - center) @ u2, (xy - center) @ v2
    ext = np.array([[along.min(), along.max()], [across.min(), across.max()]])
    size = ext[:, 1] - ext[:, 0]
    L, W = UAV_STACK_SIZE
    if size[0] > L + p.stack_size_tolerance or size[1] > W + p.stack_size_tolerance:
        raise _fail('UAV stack bricks span %.1f x %.1f m, more than the %.0f x %.0f m stack + %.1f m'
                    % (size[0], size[1], L, W, p.stack_size_tolerance))
    if size[1] < 0.25 * W or size[0] < 0.25 * L:
        raise _fail('UAV stack bricks span only %.1f x %.1f m: not the %.0f x %.0f m stack'
                    % (size[0], size[1], L, W))
    mid = center + 0.5 * (ext[0, 0] + ext[0, 1]) * u2 + 0.5 * (ext[1, 0] + ext[1, 1]) * v2
    stack = StackMap(mid, math.atan2(u2[1], u2[0]), size + 2 * p.stack_pad)
    lines = []
    for colour in sorted(set(ROW_COLOURS)):
        rows = [r for r, c in enumerate(ROW_COLOURS) if c == colour]
        i = np.nonzero(np.isin(fit.rows, rows))[0]
        if len(i) < p.min_line_bricks:
            warnings.append('%s: only %d brick(s) in its row(s), no line' % (colour, len(i)))
            continue
        c = center + float(np.mean(along[i])) * u2 + fit.colour_across(colour) * v
        lines.append(BrickLine(colour, c, stack.heading, float(along[i].max() - along[i].min()), int(len(i))))
    return stack, lines


def map_bricks(objects, params, channels=(), exclusions=(), diag=None):
    """(StackMap, [BrickLine]) from detection-map objects (MapObject-like).  params:
    BrickTopologyParams; channels: mapped MapChannels (bricks near them are on the wall);
    exclusions: polygons of known false-positive areas (the take-off area).  Raises MappingError."""
    diag = BrickDiagnostics() if diag is None else diag
    bricks = filter_bricks(group_bricks(objects, params.same_brick_distance), params, channels,
                           exclusions, diag.dropped)
    diag.bricks = bricks
    xy = np.array([b.xy for b in bricks]).reshape(-1, 2)
    idx = split_stacks(xy, params, diag, [b.colour for b in bricks])
    stack_bricks = [bricks[k] for k in idx]
    center, heading, keep = stack_frame(stack_bricks, params, diag)
    diag.stack = [int(k) for k, ok in zip(idx, keep) if ok]
    final = [b for b, ok in zip(stack_bricks, keep) if ok]
    if len(final) < params.min_bricks:
        raise _fail('only %d bricks left in the UAV stack (>= %d needed)' % (len(final), params.min_bricks))
    return brick_lines(final, center, heading, params, diag.warnings)
