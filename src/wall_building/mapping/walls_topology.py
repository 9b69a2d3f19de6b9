"""Wall part of the topological mapper (paper Sec. 5.5), ROS-free: from the wall hypotheses of a
detection map to the four channels of the 'W' in the arena format's numbering.

Steps (each a function, tested on its own):
 1. ``filter_walls``: drop hypotheses with too few corrections;
 2. ``robust.iterative_median``: drop wall centres far from the median (outlier removal);
 3. ``cluster_walls``: a detection joins a cluster within cluster_distance and cluster_heading;
 4. ``intersections``: line intersections of cluster pairs, kept when close to both cluster
    centres and the lines are far from parallel;
 5. ``chain_w``: the cluster with one intersection starts the chain (else the intersection with
    the largest distance sum is removed until one exists); the rest follow by the intersections;
 6. ``channels_from_chain``: channel ends, centres, lengths and headings from the intersections;
 7. ``number_channels``: arena-format numbering (w_shape.order_w), validated by check_w.

Frame ``world`` [m]; headings [rad].  Failures raise MappingError(reason, 'walls').
"""
from dataclasses import dataclass, field
import math
from typing import List

import numpy as np

from ..arena.constants import CHANNEL_LENGTH, N_CHANNELS
from ..arena.w_shape import WSegment, check_w, order_w
from .detection_map import WALL
from .kalman import axial_diff, axial_mean
from .map_types import MapChannel, MappingError
from .robust import checked_median


def _fail(reason):
    return MappingError(reason, 'walls')


@dataclass
class WallCluster:
    """Wall hypotheses that belong to one channel: members (indices into the input list), center
    (2,) [m] weighted mean of the member centres, heading [rad] (mod pi) weighted axial mean,
    z [m] mean height, support [-] sum of the members' measurement counts."""
    members: List[int]
    center: np.ndarray
    heading: float
    z: float
    support: float

    @property
    def direction(self):
        return np.array([math.cos(self.heading), math.sin(self.heading)])


@dataclass
class Intersection:
    """Line intersection of clusters i < j: point (2,) [m], cost = distance sum to both centres."""
    i: int
    j: int
    point: np.ndarray
    cost: float

    def other(self, k):
        return self.j if k == self.i else self.i


@dataclass
class WallDiagnostics:
    """What the wall mapping saw (for tests, plots and logs)."""
    used: List[int] = field(default_factory=list)         # input indices after filters
    clusters: List[WallCluster] = field(default_factory=list)
    intersections: List[Intersection] = field(default_factory=list)
    removed: List[Intersection] = field(default_factory=list)
    chain: List[int] = field(default_factory=list)         # cluster indices in chain order
    warnings: List[str] = field(default_factory=list)


def _weight(o):
    return (o.corrections + 1.0) * max(float(o.length), 0.1)


def filter_walls(objects, min_corrections):
    """Indices of the WALL objects with at least min_corrections corrections."""
    return [k for k, o in enumerate(objects) if o.type == WALL and o.corrections >= min_corrections]


def cluster_walls(objects, max_distance, max_heading):
    """Greedy clustering: objects (MapObject-like) in order of decreasing corrections each join the
    nearest cluster whose centre is within max_distance [m] and heading within max_heading [rad]
    (mod pi), else start one.  Cluster centre and heading are weighted means (weight:
    measurement count x length).  Returns a list of WallCluster (members index into objects)."""
    order = sorted(range(len(objects)), key=lambda k: (-objects[k].corrections, k))
    acc = []            # [members, sum w, sum w*xy, list h, list w]
    for k in order:
        o = objects[k]
        best, best_d = None, None
        for c in acc:
            ctr = c[2] / c[1]
            d = float(np.hypot(*(np.asarray(o.position[:2]) - ctr)))
            if d <= max_distance and axial_diff(o.heading, c[5]) <= max_heading \
                    and (best is None or d < best_d):
                best, best_d = c, d
        w = _weight(o)
        if best is None:
            acc.append([[k], w, w * np.asarray(o.position[:2], float), [o.heading], [w], o.heading])
        else:
            best[0].append(k)
            best[1] += w
            best[2] = best[2] + w * np.asarray(o.position[:2], float)
            best[3].append(o.heading)
            best[4].append(w)
            best[5] = axial_mean(best[3], best[4])
    out = []
    for members, wsum, wxy, hs, ws, h in acc:
        z = float(np.average([objects[k].position[2] for k in members], weights=ws))
        out.append(WallCluster(members, wxy / wsum, h, z,
                               float(sum(objects[k].corrections + 1 for k in members))))
    return out


def line_intersection(p, u, q, v):
    """Intersection (2,) of the lines p + t u and q + s v, or None when (nearly) parallel."""
    den = u[0] * v[1] - u[1] * v[0]
    if abs(den) < 1e-9:
        return None
    t = ((q[0] - p[0]) * v[1] - (q[1] - p[1]) * v[0]) / den
    return np.asarray(p, float) + t * np.asarray(u, float)


def intersections(clusters, max_distance, min_angle):
    """Intersections of every cluster pair whose lines cross at >= min_angle [rad] within
    max_distance [m] of both cluster centres (Sec. 5.5)."""
    out = []
    for i in range(len(clusters)):
        for j in range(i + 1, len(clusters)):
            a, b = clusters[i], clusters[j]
            if axial_diff(a.heading, b.heading) < min_angle:
                continue
            pt = line_intersection(a.center, a.direction, b.center, b.direction)
            if pt is None:
                continue
            da, db = float(np.hypot(*(pt - a.center))), float(np.hypot(*(pt - b.center)))
            if da <= max_distance and db <= max_distance:
                out.append(Intersection(i, j, pt, da + db))
    return out


def chain_w(n_clusters, edges, removed=None):
    """Cluster indices in chain order from intersections (Sec. 5.5).

    While no cluster has exactly one intersection, the intersection with the largest cost is
    removed (appended to ``removed``).  The chain starts at a cluster with one intersection (the
    one whose intersection is cheapest) and repeatedly follows the cheapest intersection to an
    unvisited cluster.  Raises MappingError when the chain does not contain all n_clusters."""
    edges = list(edges)
    removed = [] if removed is None else removed

    def degree():
        deg = [0] * n_clusters
        for e in edges:
            deg[e.i] += 1
            deg[e.j] += 1
        return deg

    while True:
        deg = degree()
        lonely = [k for k in range(n_clusters) if deg[k] == 0]
        if lonely:
            raise _fail('W chain broken: wall cluster(s) %s have no intersection with another '
                        'cluster within the limits' % lonely)
        if any(d == 1 for d in deg):
            break
        worst = max(edges, key=lambda e: e.cost)
        edges.remove(worst)
        removed.append(worst)
    deg = degree()
    ends = [k for k in range(n_clusters) if deg[k] == 1]
    start = min(ends, key=lambda k: (min(e.cost for e in edges if k in (e.i, e.j)), k))
    chain = [start]
    while True:
        nxt = [e for e in edges if chain[-1] in (e.i, e.j) and e.other(chain[-1]) not in chain]
        if not nxt:
            break
        chain.append(min(nxt, key=lambda e: e.cost).other(chain[-1]))
    if len(chain) != n_clusters:
        raise _fail('W chain broken: only %d of %d wall clusters chained by their intersections '
                    '(chain %s)' % (len(chain), n_clusters, chain))
    return chain


def _edge(edges, a, b):
    for e in edges:
        if {e.i, e.j} == {a, b}:
            return e
    return None


def channels_from_chain(clusters, chain, edges, length_tolerance):
    """Four WSegments in chain order from the intersections of consecutive clusters (Sec. 5.5).

    Inner channels run between their two intersections.  An end channel keeps its cluster's line,
    ends at its one intersection and has the known channel length (4 m, Sec. 1.2); it points away from
    the chain the way a W zigzag requires (parallel to the channel two places along).  Raises
    MappingError when a length is off 4 m by more than length_tolerance [m] or an end channel's
    detections lie on the wrong side of its intersection."""
    V = []
    for a, b in zip(chain[:-1], chain[1:]):
        e = _edge(edges, a, b)
        if e is None:
            raise _fail('W chain broken: clusters %d and %d have no intersection' % (a, b))
        V.append(e.point)
    inner = [float(np.hypot(*(V[k + 1] - V[k]))) for k in range(len(V) - 1)]
    for k, ln in enumerate(inner):
        if abs(ln - CHANNEL_LENGTH) > length_tolerance:
            raise _fail('chained channel %d spans %.2f m between its intersections, expected '
                        '%.1f +- %.1f m: not a W' % (k + 1, ln, CHANNEL_LENGTH, length_tolerance))
    end_len = CHANNEL_LENGTH    # one intersection only: the known 4 m (Sec. 1.2), not the inner
    # channels' measured lengths (3.75-4.2 m in the simulated scans, evaluate_mapping seeds 1-5)
    segs = [None] * len(chain)
    for k in range(1, len(chain) - 1):
        d = V[k] - V[k - 1]
        segs[k] = WSegment(0.5 * (V[k - 1] + V[k]), math.atan2(d[1], d[0]), inner[k - 1])
    for k, vertex, along in ((0, V[0], V[2] - V[1]), (len(chain) - 1, V[-1], V[1] - V[0])):
        c = clusters[chain[k]]
        u = c.direction if float(np.dot(c.direction, along)) >= 0 else -c.direction
        sign = 1.0 if k == 0 else -1.0             # channel 0 ends at V[0]; the last starts at V[-1]
        side = float(np.dot(c.center - vertex, u)) * sign
        if side > 1.0:
            raise _fail('end channel %d: its detections lie %.1f m beyond its intersection, on the '
                        'wrong side for a W' % (k, side))
        ctr = vertex - sign * 0.5 * end_len * u
        segs[k] = WSegment(ctr, math.atan2(u[1], u[0]), end_len)
    return segs


def number_channels(segs):
    """Channels 0..3 in the arena format's numbering (left to right seen from the W's front,
    headings along the chain) via w_shape.order_w, checked by w_shape.check_w.  segs: 4 WSegment in
    chain order (source_index is set here).  Returns the ordered WSegments."""
    segs = [WSegment(np.asarray(s.center, float), float(s.heading), float(s.length), k)
            for k, s in enumerate(segs)]
    try:
        ordered = order_w(segs)
    except ValueError as e:
        raise _fail('W numbering undefined: %s' % e)
    src = [s.source_index for s in ordered]
    if src not in ([0, 1, 2, 3], [3, 2, 1, 0]):
        raise _fail('W chain ambiguous: the intersections chain %s but the segment ends chain %s'
                    % ([0, 1, 2, 3], src))
    problems = check_w(ordered)
    if problems:
        raise _fail('mapped W invalid: %s' % '; '.join(str(p) for p in problems))
    return ordered


def map_walls(objects, params, diag=None):
    """The four channels (list of MapChannel in W order) from detection-map objects (MapObject-like:
    type, position, heading, length, corrections).  params: WallTopologyParams.  diag: optional
    WallDiagnostics filled in along the way.  Raises MappingError with the reason.

    When too few channels are found among the hypotheses with min_corrections (Sec. 5.5), the
    mapping is tried once more with fallback_min_corrections (a channel seen in one pass only:
    evaluate_mapping seeds 4 and 7); that map is kept only if it passes every W check (chain,
    4 m +- length_tolerance, angles, w_shape.check_w), with a warning, else the first reason is
    raised."""
    p = params
    diag = WallDiagnostics() if diag is None else diag
    try:
        return _map_walls(objects, p, diag, p.min_corrections)
    except MappingError as e:
        first = e
    if p.fallback_min_corrections >= p.min_corrections or not first.reason.startswith(_TOO_FEW):
        raise first
    retry = WallDiagnostics()
    try:
        out = _map_walls(objects, p, retry, p.fallback_min_corrections)
    except MappingError:
        raise first from None
    retry.warnings.insert(0, '%s; with hypotheses of >= %d corrections the W checks pass'
                          % (first.reason, p.fallback_min_corrections))
    for f in ('used', 'clusters', 'intersections', 'removed', 'chain', 'warnings'):
        setattr(diag, f, getattr(retry, f))
    return out


_TOO_FEW = ('only ',)       # the reasons of too few detections / clusters (not of a wrong W)


def _map_walls(objects, p, diag, min_corrections):
    idx = filter_walls(objects, min_corrections)
    if len(idx) < N_CHANNELS:
        raise _fail('only %d wall detections with >= %d corrections (%d channels needed)'
                    % (len(idx), min_corrections, N_CHANNELS))
    xy = np.array([objects[k].position[:2] for k in idx], dtype=float)
    med = checked_median(xy, p, 'wall detections', _fail, diag.warnings)
    idx = [k for k, keep in zip(idx, med.keep) if keep]
    diag.used = idx
    walls = [objects[k] for k in idx]
    clusters = cluster_walls(walls, p.cluster_distance, p.cluster_heading)
    for c in clusters:
        c.members = [idx[m] for m in c.members]
    clusters.sort(key=lambda c: -c.support)
    if len(clusters) > N_CHANNELS:
        floor = p.weak_cluster_ratio * clusters[N_CHANNELS - 1].support
        weak = [c for c in clusters[N_CHANNELS:] if c.support < floor]
        if weak:
            diag.warnings.append('dropped %d weak wall cluster(s) (support %s < %.0f)'
                                 % (len(weak), [round(c.support) for c in weak], floor))
        clusters = [c for c in clusters if c not in weak]
    diag.clusters = clusters
    if len(clusters) < N_CHANNELS:
        raise _fail('only %d wall clusters found (%d channels needed)' % (len(clusters), N_CHANNELS))
    edges = intersections(clusters, p.intersection_max_distance, p.intersection_min_angle)
    diag.intersections = list(edges)
    if len(clusters) > N_CHANNELS:
        deg = [sum(1 for e in edges if k in (e.i, e.j)) for k in range(len(clusters))]
        if sum(1 for d in deg if d > 0) > N_CHANNELS:
            raise _fail('W chain ambiguous: %d wall clusters of similar support intersect '
                        '(supports %s)' % (len(clusters), [round(c.support) for c in clusters]))
        keep = [k for k in range(len(clusters)) if deg[k] > 0]
        if len(keep) < N_CHANNELS:
            raise _fail('only %d of %d wall clusters intersect another one (%d channels needed)'
                        % (len(keep), len(clusters), N_CHANNELS))
        diag.warnings.append('ignored %d isolated wall cluster(s)' % (len(clusters) - len(keep)))
        remap = {k: n for n, k in enumerate(keep)}
        clusters = [clusters[k] for k in keep]
        edges = [Intersection(remap[e.i], remap[e.j], e.point, e.cost) for e in edges]
        diag.clusters = clusters
    chain = chain_w(len(clusters), edges, diag.removed)
    diag.chain = chain
    kept = [e for e in edges if e not in diag.removed]
    segs = channels_from_chain(clusters, chain, kept, p.length_tolerance)
    ordered = number_channels(segs)
    out = []
    for i, s in enumerate(ordered):
        c = clusters[chain[s.source_index]]
        out.append(MapChannel(i, np.asarray(s.center, float).copy(), float(s.heading),
                              float(s.length), c.z, c.support))
    return out
