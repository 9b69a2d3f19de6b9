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
    colour rows are checked against the stack layout (constants.UAV_STACK_ROWS) and a row of
    mislabelled bricks is relabelled or dropped; a line per colour from the colour's mean position.

Frame ``world`` [m]; headings [rad].  Failures raise MappingError(reason, 'bricks').
"""
from collections import Counter
from dataclasses import dataclass, field
import math
from typing import Dict, List, Optional

import numpy as np
from sklearn.mixture import GaussianMixture

from ..arena.constants import UAV_STACK_ROWS, UAV_STACK_SIZE
from ..arena.geometry import ccw, inside_depth
from .detection_map import BRICK_TYPE_IDS, is_brick
from .kalman import axial_diff, axial_median, axial_mean
from .map_types import BrickLine, MappingError, StackMap
from .robust import checked_median, gaps_1d, pca2
from .stack_choice import StackChoice, choose_uav_stack

EXPECTED_ROWS = Counter(c for c, _ in UAV_STACK_ROWS)      # colour -> rows in the UAV stack


def _fail(reason):
    return MappingError(reason, 'bricks')


def _row_offsets():
    """colour -> mean lateral offset [m] of its rows in the layout (constants.UAV_STACK_ROWS)."""
    n, W = len(UAV_STACK_ROWS), UAV_STACK_SIZE[1]
    offs = {}
    for r, (c, _) in enumerate(UAV_STACK_ROWS):
        offs.setdefault(c, []).append(-0.5 * W + W / n * (r + 0.5))
    return {c: float(np.mean(v)) for c, v in offs.items()}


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


def _orient(heading, colour_across):
    """heading or heading + pi so that the colours' mean lateral offsets (colour -> (offset, n))
    correlate positively with the layout's; (heading, determined?)."""
    exp = _row_offsets()
    score = sum(n * exp.get(c, 0.0) * off for c, (off, n) in colour_across.items())
    determined = abs(score) > 0.05 * sum(n for _, n in colour_across.values())
    return (heading + math.pi if score < 0 else heading), determined


def _rows_of(across, idx, gap):
    return [idx[g] for g in gaps_1d(across[idx], gap)]


def _foreign_votes(bricks, rows, colour):
    foreign = Counter()
    for k in rows:
        for c, v in bricks[k].votes.items():
            if c != colour:
                foreign[c] += v
    return foreign


def relabel_rows(bricks, across, labels, params, warnings):
    """Fix colour labels row by row (labels: colour per brick, changed in place and returned).

    Only a colour with more rows than the layout has (EXPECTED_ROWS) is examined; its rows are
    taken in order of increasing vote share.  A row with >= relabel_min_votes of its votes for
    another colour that is missing a row, or whose other bricks lie in this same row, is relabelled
    to that colour (blue read as green, Sec. 8.1); else a row with less than row_min_share of its
    own colour's votes is dropped (label None).  Rows that remain beyond the layout's count are kept
    with a warning: nothing tells which of them is mislabelled."""
    p = params
    for colour in sorted(set(labels) - {None}):
        idx = np.array([k for k, c in enumerate(labels) if c == colour])
        rows = _rows_of(across, idx, p.row_gap)
        if len(rows) <= EXPECTED_ROWS.get(colour, 0):
            continue
        share = [float(np.mean([bricks[k].votes.get(colour, 0.0) / bricks[k].total for k in r]))
                 for r in rows]
        left = len(rows)
        for r in sorted(range(len(rows)), key=lambda r: (share[r], len(rows[r]))):
            foreign = _foreign_votes(bricks, rows[r], colour)
            total = sum(bricks[k].total for k in rows[r])
            centre = float(np.mean(across[rows[r]]))
            best = None
            for c in sorted(foreign, key=lambda c: (-foreign[c], c)):
                if foreign[c] < p.relabel_min_votes * total:
                    break
                others = np.array([k for k, lab in enumerate(labels) if lab == c])
                if len(others) == 0 or np.any(np.abs(across[others] - centre) <= p.row_gap) or \
                        len(_rows_of(across, others, p.row_gap)) < EXPECTED_ROWS.get(c, 0):
                    best = c
                    break
            if best is not None:
                for k in rows[r]:
                    labels[k] = best
                warnings.append('a row of %d %s-labelled bricks relabelled %s (%.0f%% %s votes: %s '
                                'read as %s)' % (len(rows[r]), colour, best,
                                                 100 * foreign[best] / total, best, best, colour))
                left -= 1
            elif share[r] < p.row_min_share:
                for k in rows[r]:
                    labels[k] = None
                warnings.append('dropped a row of %d %s bricks (only %.0f%% %s votes)'
                                % (len(rows[r]), colour, 100 * share[r], colour))
                left -= 1
        if left > EXPECTED_ROWS.get(colour, 0):
            warnings.append('%s: %d brick rows found, %d expected; kept (no vote tells a '
                            'mislabelled row)' % (colour, left, EXPECTED_ROWS.get(colour, 0)))
    return labels


def brick_lines(bricks, center, heading, params, warnings):
    """(StackMap, [BrickLine]) of the UAV stack bricks (Sec. 5.5): the rows run along heading; each
    colour's line has the mean position of its bricks, the stack heading and the extent of its
    bricks along it."""
    p = params
    xy = np.array([b.xy for b in bricks])
    u = np.array([math.cos(heading), math.sin(heading)])
    v = np.array([-u[1], u[0]])
    across = (xy - center) @ v
    labels = relabel_rows(bricks, across, [b.colour for b in bricks], p, warnings)
    per = {c: np.array([k for k, lab in enumerate(labels) if lab == c])
           for c in sorted(set(labels) - {None})}
    heading, determined = _orient(heading, {c: (float(np.mean(across[i])), len(i)) for c, i in per.items()})
    if not determined:
        warnings.append('UAV stack orientation (which side the colour rows are) undetermined')
    u = np.array([math.cos(heading), math.sin(heading)])
    v = np.array([-u[1], u[0]])
    along, across = (xy - center) @ u, (xy - center) @ v
    ext = np.array([[along.min(), along.max()], [across.min(), across.max()]])
    size = ext[:, 1] - ext[:, 0]
    L, W = UAV_STACK_SIZE
    if size[0] > L + p.stack_size_tolerance or size[1] > W + p.stack_size_tolerance:
        raise _fail('UAV stack bricks span %.1f x %.1f m, more than the %.0f x %.0f m stack + %.1f m'
                    % (size[0], size[1], L, W, p.stack_size_tolerance))
    if size[1] < 0.25 * W or size[0] < 0.25 * L:
        raise _fail('UAV stack bricks span only %.1f x %.1f m: not the %.0f x %.0f m stack'
                    % (size[0], size[1], L, W))
    mid = center + 0.5 * (ext[0, 0] + ext[0, 1]) * u + 0.5 * (ext[1, 0] + ext[1, 1]) * v
    stack = StackMap(mid, math.atan2(u[1], u[0]), size + 2 * p.stack_pad)
    lines = []
    for c, i in per.items():
        if len(i) < p.min_line_bricks:
            warnings.append('%s: only %d brick(s), no line' % (c, len(i)))
            continue
        lines.append(BrickLine(c, xy[i].mean(axis=0), stack.heading,
                               float(along[i].max() - along[i].min()), int(len(i))))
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
