"""Which of two brick clusters is the UAV stack (paper Sec. 5.5, 1.2), ROS-free.

The paper takes the wider cluster (larger PCA minor std).  In the simulated scan the tops of the
UGV pillars (0.6-0.8 m high, Sec. 5.2) are detected scattered around the pillars, and the UGV
cluster came out as wide as the UAV one (seed 1: 1.07 vs 1.12 m).  So three cues of what tells the
stacks apart are weighed, each a vote when it is clear:

* ``size``: the product of the two PCA stds (the paper's width times the length): the UAV stack
  is 8 x 4 m, the UGV stack 5 x 1.5 m (Sec. 1.2; constants.UGV_STACK_SIZE);
* ``layout``: in the UAV stack the colours lie in rows along its long side (Sec. 1.2: six rows,
  constants.UAV_STACK_ROWS): colour explains the spread across the long axis and not along it;
  the UGV stack has one pillar per colour along its long side (constants.UGV_STACK_PILLAR_ORDER):
  colour explains the spread along it.  Score = eta^2 across - eta^2 along (eta^2: share of the
  variance explained by the colour means), about +1 for the UAV stack and -1 for the UGV stack;
* ``colours``: the colour counts (Sec. 1.2: 24 RED, 12 GREEN, 6 BLUE, 4 ORANGE in the UAV stack;
  the UGV pillars' tops are one per colour and lane): the mean log-likelihood ratio per brick of
  its colour under the UAV composition against the UGV one (expected +0.22 and -0.23).

The colour cues need stack_cue_min_bricks in both clusters.  The layout vote counts
stack_layout_weight times (it is what defines the two stacks: rows against pillars), the others
once; the cluster with the larger weighted vote is the UAV stack; a cue that votes the other way
is named in a warning; no clear cue, or a tie, raises MappingError with every cue's values.
"""
from collections import Counter
from dataclasses import dataclass
import math
from typing import List, Optional

import numpy as np

from ..arena.constants import COLOURS, UAV_STACK_ROWS, UGV_STACK_LANES, UGV_STACK_PILLAR_ORDER
from .robust import pca2


def _composition(counts):
    n = float(sum(counts.values()))
    return {c: counts.get(c, 0) / n for c in COLOURS}


UAV_COMPOSITION = _composition({c: sum(n for cc, n in UAV_STACK_ROWS if cc == c) for c in COLOURS})
UGV_COMPOSITION = _composition(Counter(c for c in UGV_STACK_PILLAR_ORDER for _ in UGV_STACK_LANES))
_FLOOR = 0.02       # probability floor of a colour absent from a composition (misread colours)


@dataclass
class ClusterCues:
    """Cue values of one cluster: n bricks, PCA stds (major, minor) [m], size = major x minor
    [m^2], layout score (0 with fewer than two colours of two bricks), colour LLR [nats/brick]."""
    n: int
    stds: tuple
    size: float
    layout: float
    colours: float

    def describe(self):
        return ('%d bricks, PCA std %.2f x %.2f m, layout %+.2f, colours %+.2f'
                % (self.n, self.stds[0], self.stds[1], self.layout, self.colours))


def _eta2(values, labels):
    """Share of the variance of values explained by the label means (NaN when no variance)."""
    tot = float(np.var(values))
    if tot <= 1e-12:
        return float('nan')
    within = sum(float(np.sum((values[labels == c] - values[labels == c].mean()) ** 2))
                 for c in set(labels)) / len(values)
    return 1.0 - within / tot


def cluster_cues(xy, colours):
    """ClusterCues of one cluster: xy (N, 2) [m], colours (N,) colour names."""
    xy = np.asarray(xy, dtype=float).reshape(-1, 2)
    labels = np.asarray(colours)
    _, std, axes = pca2(xy) if len(xy) > 1 else (None, np.zeros(2), np.eye(2))
    loc = (xy - xy.mean(axis=0)) @ np.asarray(axes).T
    counts = Counter(labels.tolist())
    usable = [c for c, n in counts.items() if n >= 2]
    layout = 0.0                        # one colour explains neither axis
    if len(usable) >= 2:
        m = np.isin(labels, usable)
        layout = _eta2(loc[m, 1], labels[m]) - _eta2(loc[m, 0], labels[m])
    llr = [math.log(max(UAV_COMPOSITION.get(c, 0.0), _FLOOR) / max(UGV_COMPOSITION.get(c, 0.0), _FLOOR))
           for c in labels]
    return ClusterCues(len(xy), (float(std[0]), float(std[1])), float(std[0] * std[1]), layout,
                       float(np.mean(llr)) if llr else float('nan'))


def _vote(a, b, margin, ratio=False):
    """+1 (a is the UAV stack), -1 (b is), 0 (not clear) for a cue where larger means UAV."""
    if not (math.isfinite(a) and math.isfinite(b)):
        return 0
    if ratio:
        if a <= 0 or b <= 0:
            return 0
        d = math.log(a / b)
        margin = math.log(margin)
    else:
        d = a - b
    return 0 if abs(d) < margin else (1 if d > 0 else -1)


@dataclass
class StackChoice:
    """uav: index (0 or 1) of the UAV stack cluster, or None; votes {cue: +1 / -1 / 0} (+1: cluster
    0); cues per cluster; reason: why no choice, or '' ; disagreeing: cues that voted the other way."""
    uav: Optional[int]
    votes: dict
    cues: List[ClusterCues]
    reason: str = ''
    disagreeing: tuple = ()


def choose_uav_stack(xy, colours, clusters, params):
    """StackChoice between two clusters (index arrays into xy (N, 2) [m] and colours (N,)).
    params: BrickTopologyParams (stack_size_ratio, stack_layout_margin, stack_colour_margin,
    stack_cue_min_bricks: the colour cues vote only when both clusters have this many bricks,
    stack_layout_weight: weight of the layout vote)."""
    p = params
    cues = [cluster_cues(np.asarray(xy)[c], np.asarray(colours)[c]) for c in clusters]
    a, b = cues
    votes = {'size': _vote(a.size, b.size, p.stack_size_ratio, ratio=True), 'layout': 0, 'colours': 0}
    if min(a.n, b.n) >= p.stack_cue_min_bricks:     # colour statistics of a few bricks are noise
        votes['layout'] = _vote(a.layout, b.layout, p.stack_layout_margin)
        votes['colours'] = _vote(a.colours, b.colours, p.stack_colour_margin)
    weights = {'size': 1.0, 'layout': float(p.stack_layout_weight), 'colours': 1.0}
    total = sum(weights[k] * v for k, v in votes.items())
    if total == 0:
        why = 'no cue is clear' if not any(votes.values()) else 'the cues disagree'
        return StackChoice(None, votes, cues, why)
    winner = 0 if total > 0 else 1
    sign = 1 if winner == 0 else -1
    return StackChoice(winner, votes, cues, '', tuple(k for k, v in votes.items() if v == -sign))
