"""The detection map of one UAV (paper Sec. 5.4), ROS-free: a bank of linear Kalman filters, one
per object hypothesis.

Frame ``world`` (x east, y north, z up) [m]; headings [rad] ccw from +x, pi-ambiguous (a brick or a
wall segment is the same object turned by a half turn).

* Brick hypothesis state: (x, y, z, heading) of the brick centre, one hypothesis per colour.
* Wall hypothesis state: (x, y, z, heading, length) of a detected wall segment; x, y its centre,
  z the height of its top.  One physical channel usually holds several hypotheses (partial views);
  the topological mapper clusters them.

Each detection passes the preconditions (``check``), is associated with its nearest compatible
hypothesis (bricks: same colour within the gates; walls: the detection's endpoints projected
orthogonally onto the hypothesis line, compared by lateral distance, heading and overlap of the
projected intervals) and corrects it, or starts a new hypothesis.  ``corrections`` counts the
corrections applied (0 for a hypothesis seen once).  A brick detection turned by more than
brick_heading_gate corrects the position only and votes for a second heading mode, which takes over
when it gets the majority.  ``merge`` combines nearby hypotheses in the ratio of their measurement
counts (corrections + 1: the paper's "ratio of the number of corrections", defined for a
hypothesis seen once), for GPS drift.

Object types use the numeric values of msg/Body.msg (and msg/Detection.msg).
"""
from collections import Counter
from dataclasses import dataclass, field
import math

import numpy as np

from ..arena.constants import BRICK_TYPES
from ..arena.geometry import ccw, inside_depth
from .kalman import AXIAL, LinearKalman, axial_diff, axial_mean, wrap_axial, weighted_state_mean

BRICK_RED, BRICK_GREEN, BRICK_BLUE, BRICK_ORANGE, WALL = 1, 2, 3, 4, 10   # = Body.TYPE_*
BRICK_TYPE_IDS = {BRICK_RED: 'RED', BRICK_GREEN: 'GREEN', BRICK_BLUE: 'BLUE', BRICK_ORANGE: 'ORANGE'}
TYPE_OF_COLOUR = {v: k for k, v in BRICK_TYPE_IDS.items()}
TYPE_NAMES = {**BRICK_TYPE_IDS, WALL: 'WALL'}
COLOUR, DEPTH, FUSED = 0, 1, 2                                           # Detection.source

BRICK_KINDS = (None, None, None, AXIAL)
WALL_KINDS = (None, None, None, AXIAL, None)


def is_brick(t):
    return t in BRICK_TYPE_IDS


@dataclass
class Detection:
    """One detection in the world frame: type (BRICK_* or WALL), position (3,) [m] (brick centre /
    centre of the wall segment's top), heading [rad] (mod pi), length [m] (walls: the detected
    segment; bricks: unused), weight 0..1 (quality), source (COLOUR, DEPTH, FUSED), stamp [s]."""
    type: int
    position: np.ndarray
    heading: float
    length: float = 0.0
    weight: float = 1.0
    source: int = COLOUR
    stamp: float = 0.0


@dataclass
class MapObject:
    """A snapshot of one hypothesis (also the topological mapper's input).  Same fields as
    Detection plus id, corrections and std (1-sigma of the state components)."""
    id: int
    type: int
    position: np.ndarray
    heading: float
    length: float
    corrections: int
    stamp: float = 0.0
    std: np.ndarray = field(default_factory=lambda: np.zeros(0))

    @property
    def xy(self):
        return self.position[:2]


@dataclass
class AddResult:
    """What ``DetectionMap.add`` did: counts of created / corrected hypotheses and of rejected
    detections per reason ('not finite', 'outside arena', 'near other UAV target', ...)."""
    created: int = 0
    corrected: int = 0
    rejected: Counter = field(default_factory=Counter)


class _Hyp:
    """One hypothesis.  Bricks also keep a second heading mode: detections turned by more than the
    heading gate vote for ``alt_heading``; when it has more votes than the current heading, the
    two swap (a hypothesis started by a wrongly oriented detection recovers, Fig. 11)."""
    __slots__ = ('id', 'type', 'kf', 'corrections', 'heading_votes', 'alt_heading', 'alt_votes')

    def __init__(self, hid, typ, kf):
        self.id, self.type, self.kf, self.corrections = hid, typ, kf, 0
        self.heading_votes, self.alt_heading, self.alt_votes = 1, 0.0, 0

    @property
    def n(self):
        """Number of measurements fused (corrections + the initial one)."""
        return self.corrections + 1


def segment_match(center, heading, length, hyp_x):
    """Compare a wall segment (center (2,), heading, length) with a hypothesis state (..., 5) by
    projecting the segment's endpoints orthogonally onto the hypothesis line.

    Returns (lateral [m]: mean distance of the endpoints from the line, heading difference [rad]
    mod pi, overlap [-]: intersection / union of the projected interval and the hypothesis
    interval), each an array over the hypotheses."""
    X = np.atleast_2d(hyp_x)
    u = np.stack([np.cos(X[:, 3]), np.sin(X[:, 3])], axis=1)
    n = np.stack([-u[:, 1], u[:, 0]], axis=1)
    d = np.array([math.cos(heading), math.sin(heading)]) * 0.5 * length
    ends = np.stack([center[:2] - d, center[:2] + d])                        # (2, 2)
    rel = ends[None, :, :] - X[:, None, :2]                                  # (K, 2, 2)
    s = np.einsum('kij,kj->ki', rel, u)                                       # along (K, 2)
    e = np.einsum('kij,kj->ki', rel, n)                                       # across (K, 2)
    lo, hi = np.min(s, axis=1), np.max(s, axis=1)
    half = 0.5 * X[:, 4]
    inter = np.clip(np.minimum(hi, half) - np.maximum(lo, -half), 0.0, None)
    union = np.maximum(hi, half) - np.minimum(lo, -half)
    overlap = np.where(union > 1e-9, inter / np.maximum(union, 1e-9), 1.0)
    return np.mean(np.abs(e), axis=1), axial_diff(heading, X[:, 3]), overlap


class DetectionMap:
    """Bank of LKFs of one UAV.  params: mapping.params.DetectionMapParams; border: (N, 2) convex
    arena polygon [m] (None: no border check)."""

    def __init__(self, params, border=None):
        self.p = params
        self.border = None if border is None else ccw(np.asarray(border, dtype=float))
        self._hyps = {}                # id -> _Hyp
        self._next_id = 0
        self.other_targets = {}        # source -> (xy (2,), stamp [s])
        self.banned = []               # xy (2,) of failed grasps
        self.last_stamp = 0.0
        p = params
        self._brick_q = np.array([p.process_noise_xy, p.process_noise_xy, p.process_noise_z,
                                  p.process_noise_heading])
        self._wall_q = np.append(self._brick_q, p.process_noise_length)

    # --- inputs besides detections ---------------------------------------------------------------
    def set_other_target(self, source, xy, stamp):
        """Current target (2,) [m] of another UAV (from the relay); xy None clears it."""
        if xy is None:
            self.other_targets.pop(source, None)
        else:
            xy = np.asarray(xy, dtype=float)[:2]
            if np.all(np.isfinite(xy)):
                self.other_targets[source] = (xy.copy(), float(stamp))

    def ban(self, xy):
        """A failed grasp at xy [m]: bricks within ban_radius are removed and never fused again.
        Returns the number of hypotheses removed."""
        xy = np.asarray(xy, dtype=float)[:2]
        if not np.all(np.isfinite(xy)):
            raise ValueError('ban: non-finite location %r' % (xy,))
        self.banned.append(xy.copy())
        gone = [h.id for h in self._hyps.values() if is_brick(h.type)
                and np.hypot(*(h.kf.x[:2] - xy)) <= self.p.ban_radius]
        for hid in gone:
            del self._hyps[hid]
        return len(gone)

    def clear(self):
        """Forget all hypotheses (the bans and other UAVs' targets are kept)."""
        self._hyps.clear()

    # --- detections ------------------------------------------------------------------------------
    def check(self, d, now=None):
        """None if detection d may be fused, else the reason it is rejected (a short string)."""
        p = self.p
        if d.type not in TYPE_NAMES:
            return 'unknown type'
        try:
            pos = np.asarray(d.position, dtype=float)
            if pos.shape != (3,) or not np.all(np.isfinite(pos)) or not math.isfinite(d.heading) \
                    or not math.isfinite(d.weight) or not math.isfinite(d.stamp):
                return 'not finite'
            if d.type == WALL and not (math.isfinite(d.length) and 0.0 < d.length <= p.wall_max_length):
                return 'bad wall length'
        except (TypeError, ValueError):
            return 'not finite'
        if self.border is not None and float(inside_depth(self.border, pos[:2])[0]) < p.border_margin:
            return 'outside arena'
        now = d.stamp if now is None else now
        for xy, t in self.other_targets.values():
            if now - t <= p.other_target_timeout and np.hypot(*(pos[:2] - xy)) <= p.other_target_radius:
                return 'near other UAV target'
        if d.type == WALL:
            if not p.wall_height_min <= pos[2] <= p.wall_height_max:
                return 'wall height'
        elif any(np.hypot(*(pos[:2] - b)) <= p.ban_radius for b in self.banned):
            return 'banned location'
        return None

    def add(self, detections, now=None):
        """Check and fuse detections (an iterable of Detection).  now [s]: time of the other-UAV
        target timeout check (default: each detection's stamp).  Returns an AddResult."""
        res = AddResult()
        for d in detections:
            reason = self.check(d, now)
            if reason is not None:
                res.rejected[reason] += 1
                continue
            if self._fuse(d):
                res.corrected += 1
            else:
                res.created += 1
            self.last_stamp = max(self.last_stamp, float(d.stamp))
        return res

    def _noise(self, d):
        p, w = self.p, max(self.p.min_weight, min(1.0, float(d.weight)))
        if d.type == WALL:
            s = np.array([p.wall_sigma_xy, p.wall_sigma_xy, p.wall_sigma_z, p.wall_sigma_heading,
                          p.wall_sigma_length])
        else:
            s = np.array([p.brick_sigma_xy, p.brick_sigma_xy, p.brick_sigma_z, p.brick_sigma_heading])
        return s ** 2 / w

    def _measurement(self, d):
        pos = np.asarray(d.position, dtype=float)
        z = [pos[0], pos[1], pos[2], wrap_axial(d.heading)]
        return np.array(z + [float(d.length)] if d.type == WALL else z)

    def _candidates(self, typ):
        return [h for h in self._hyps.values() if h.type == typ]

    def _associate(self, d, z):
        """The hypothesis d should correct, or None."""
        p = self.p
        cands = self._candidates(d.type)
        if not cands:
            return None
        X = np.array([h.kf.x for h in cands])
        if d.type == WALL:
            lat, dh, ov = segment_match(z[:2], z[3], z[4], X)
            ok = (lat <= p.wall_gate_lateral) & (dh <= p.wall_gate_heading) & (ov >= p.wall_min_overlap)
            score = lat / p.wall_gate_lateral + dh / p.wall_gate_heading + (1.0 - ov)
        else:
            dxy = np.hypot(X[:, 0] - z[0], X[:, 1] - z[1])
            ok = (dxy <= p.brick_gate_xy) & (np.abs(X[:, 2] - z[2]) <= p.brick_gate_z)
            score = dxy
        if not np.any(ok):
            return None
        return cands[int(np.argmin(np.where(ok, score, np.inf)))]

    def _fuse(self, d):
        """Correct the associated hypothesis (True) or create a new one (False)."""
        z, R = self._measurement(d), self._noise(d)
        h = self._associate(d, z)
        if h is None:
            self._create(d.type, z, R, d.stamp)
            return False
        h.kf.predict(d.stamp)
        idx = list(range(len(z)))
        if d.type != WALL:
            if axial_diff(z[3], h.kf.x[3]) <= self.p.brick_heading_gate:
                h.heading_votes += 1
            else:                            # a turned detection: its position still counts
                idx.remove(3)
                self._vote_alt_heading(h, z[3], R[3])
        h.kf.correct(z[idx], R[idx], idx)
        h.corrections += 1
        return True

    def _vote_alt_heading(self, h, heading, var):
        if h.alt_votes and axial_diff(heading, h.alt_heading) <= self.p.brick_heading_gate:
            h.alt_heading = axial_mean([h.alt_heading, heading], [h.alt_votes, 1])
            h.alt_votes += 1
        else:
            h.alt_heading, h.alt_votes = wrap_axial(heading), 1
        if h.alt_votes > h.heading_votes:   # the other mode has the majority: swap
            old = h.kf.x[3]
            h.kf.x[3] = h.alt_heading
            h.kf.P[3, :] = 0.0
            h.kf.P[:, 3] = 0.0
            h.kf.P[3, 3] = var / h.alt_votes
            h.alt_heading, h.alt_votes, h.heading_votes = old, h.heading_votes, h.alt_votes

    def _create(self, typ, z, R, stamp):
        if len(self._hyps) >= self.p.max_hypotheses:
            worst = min(self._hyps.values(), key=lambda h: (h.corrections, h.kf.t))
            del self._hyps[worst.id]
        kinds, q = (WALL_KINDS, self._wall_q) if typ == WALL else (BRICK_KINDS, self._brick_q)
        h = _Hyp(self._next_id, typ, LinearKalman(z, np.diag(R), kinds, q, stamp))
        self._next_id += 1
        self._hyps[h.id] = h
        return h

    # --- periodic merge (Sec. 5.4) ---------------------------------------------------------------
    def _merge_pairs(self, X, typ):
        """(distance, i, j) for i < j of mergeable hypotheses with states X (K, n) of one type:
        bricks within brick_merge_distance / brick_merge_dz, walls passing the association test
        both ways (each projected onto the other)."""
        p = self.p
        K = len(X)
        if typ == WALL:
            ok = np.zeros((K, K), dtype=bool)
            for i in range(K):
                lat, dh, ov = segment_match(X[i, :2], X[i, 3], X[i, 4], X)
                ok[i] = (lat <= p.wall_gate_lateral) & (dh <= p.wall_gate_heading) & \
                    (ov >= p.wall_min_overlap)
            ok &= ok.T
            ii, jj = np.nonzero(np.triu(ok, 1))
        else:                                   # in row blocks: memory O(block x K)
            ii, jj = [], []
            for i0 in range(0, K, 512):
                B = X[i0:i0 + 512]
                ok = (np.hypot(B[:, None, 0] - X[None, :, 0], B[:, None, 1] - X[None, :, 1])
                      <= p.brick_merge_distance) & (np.abs(B[:, None, 2] - X[None, :, 2]) <= p.brick_merge_dz)
                a, j = np.nonzero(ok)
                keep = a + i0 < j
                ii.extend(a[keep] + i0)
                jj.extend(j[keep])
        return [(float(np.hypot(*(X[i, :2] - X[j, :2]))), int(i), int(j)) for i, j in zip(ii, jj)]

    def merge(self):
        """Merge every pair of nearby hypotheses of one type (bricks within brick_merge_distance,
        walls passing the association test both ways), closest pairs first, combining states and
        covariances in the ratio of their measurement counts.  Returns the number of merges."""
        merged = 0
        for typ in sorted(set(h.type for h in self._hyps.values())):
            while True:
                hs = self._candidates(typ)
                pairs = self._merge_pairs(np.array([h.kf.x for h in hs]), typ) if len(hs) > 1 else []
                if not pairs:
                    break
                used = set()
                for _, i, j in sorted(pairs):
                    if i in used or j in used:
                        continue
                    used.update((i, j))
                    self._combine(hs[i], hs[j])
                    merged += 1
        return merged

    def _combine(self, a, b):
        """Fold hypothesis b into a (weights = measurement counts) and delete b."""
        wa, wb = a.n, b.n
        t = max(a.kf.t, b.kf.t)
        a.kf.predict(t)
        b.kf.predict(t)
        a.kf.x = weighted_state_mean([a.kf.x, b.kf.x], [wa, wb], a.kf.kinds)
        a.kf.P = (wa * a.kf.P + wb * b.kf.P) / (wa + wb)
        a.corrections = wa + wb - 1
        a.heading_votes += b.heading_votes
        a.alt_votes += b.alt_votes
        del self._hyps[b.id]

    # --- outputs ---------------------------------------------------------------------------------
    def _snapshot(self, h):
        x = h.kf.x
        length = float(x[4]) if h.type == WALL else BRICK_TYPES[BRICK_TYPE_IDS[h.type]].length
        return MapObject(h.id, h.type, x[:3].copy(), float(x[3]), length, h.corrections, h.kf.t,
                         np.sqrt(np.clip(np.diag(h.kf.P), 0.0, None)))

    def objects(self, types=None, min_corrections=0):
        """MapObject snapshots of the hypotheses (of the given types), ordered by id."""
        ts = None if types is None else set([types] if isinstance(types, int) else types)
        return [self._snapshot(h) for _, h in sorted(self._hyps.items())
                if (ts is None or h.type in ts) and h.corrections >= min_corrections]

    def closest_brick(self, typ, xy, min_corrections=0):
        """(MapObject, horizontal distance [m]) of the brick hypothesis of type typ nearest to xy,
        with at least min_corrections; None if there is none."""
        if not is_brick(typ):
            raise ValueError('closest_brick: %r is not a brick type' % (typ,))
        xy = np.asarray(xy, dtype=float)[:2]
        best = None
        for h in self._hyps.values():
            if h.type == typ and h.corrections >= min_corrections:
                dist = float(np.hypot(*(h.kf.x[:2] - xy)))
                if best is None or dist < best[1]:
                    best = (h, dist)
        return None if best is None else (self._snapshot(best[0]), best[1])

    def __len__(self):
        return len(self._hyps)

    def counts(self):
        """{type name: number of hypotheses}."""
        return dict(Counter(TYPE_NAMES[h.type] for h in self._hyps.values()))

