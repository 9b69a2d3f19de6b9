"""The UAV stack's brick rows from its known layout (paper Sec. 1.2, 5.5), ROS-free.

The paper forms a colour's line from the mean position of the bricks labelled with that colour.
In the simulated scan the labels are unreliable row by row (blue read as green, Sec. 8.1; whole
rows of one colour read as another) and one colour's detections can sit off their row, so the
per-label means were up to 0.8 m off across the rows.  The layout is known: six rows across the
4 m side (constants.UAV_STACK_ROWS, evenly spaced).  ``fit_rows`` slides that template across the
bricks and picks the flip and lateral shift of greatest likelihood: each brick belongs to its
nearest template row (Gaussian in the lateral distance, capped at the row gap: outliers) and its
colour votes are explained by the row's colour with a label-error probability.  The position
fixes the rows, the colours fix which row is which.  A colour's line then lies on its template
rows (shifted), and along the rows at the mean of the bricks assigned to them.

Coordinates: ``across`` [m] lateral offsets of the bricks in the stack frame (heading rotated
+90 deg), as numpy arrays.
"""
from collections import Counter
from dataclasses import dataclass, field
import math

import numpy as np

from ..arena.constants import COLOURS, UAV_STACK_ROWS, UAV_STACK_SIZE

ROW_COLOURS = tuple(c for c, _ in UAV_STACK_ROWS)


def row_offsets(width=UAV_STACK_SIZE[1], n=len(UAV_STACK_ROWS)):
    """(n,) lateral offsets [m] of the rows' centre lines from the stack centre (evenly spaced)."""
    return -0.5 * width + width / n * (np.arange(n) + 0.5)


@dataclass
class RowFit:
    """flip: +1 the layout's rows run along +lateral, -1 reversed; shift [m]: the layout's lateral
    offset; rows (N,): template row per brick, -1 for an outlier; loglik of the best and of the
    best with the other flip; relabelled Counter {(label, row colour): bricks}."""
    flip: int
    shift: float
    rows: np.ndarray
    loglik: float
    loglik_other_flip: float
    relabelled: Counter = field(default_factory=Counter)

    def row_position(self, r):
        return self.flip * float(row_offsets()[r]) + self.shift

    def colour_across(self, colour):
        """Lateral position [m] of the colour's line: the mean of its template rows."""
        return float(np.mean([self.row_position(r) for r, c in enumerate(ROW_COLOURS) if c == colour]))


def _colour_loglik(shares, error):
    """(N, R) log-likelihood of each brick's colour votes (N, 4 shares over COLOURS) per row."""
    same, other = math.log(1.0 - error), math.log(error / (len(COLOURS) - 1))
    L = np.full((len(COLOURS), len(ROW_COLOURS)), other)
    for r, c in enumerate(ROW_COLOURS):
        L[COLOURS.index(c), r] = same
    return shares @ L


def fit_rows(across, votes, params):
    """RowFit of bricks at lateral offsets across (N,) [m] with colour votes (N dicts colour ->
    count).  params: BrickTopologyParams (row_sigma [m], row_gap [m] outlier distance,
    row_label_error [-], row_max_shift [m])."""
    p = params
    across = np.asarray(across, dtype=float)
    shares = np.zeros((len(across), len(COLOURS)))
    for i, v in enumerate(votes):
        tot = float(sum(v.values()))
        for c, n in v.items():
            if c in COLOURS and tot > 0:
                shares[i, COLOURS.index(c)] = n / tot
    col = _colour_loglik(shares, p.row_label_error)
    offs = row_offsets()
    cap = p.row_gap ** 2 / (2 * p.row_sigma ** 2)
    best = {}
    for flip in (1, -1):
        for s in np.arange(-p.row_max_shift, p.row_max_shift + 1e-9, 0.01):
            d = across[:, None] - (flip * offs[None, :] + s)
            pos = np.minimum(d ** 2 / (2 * p.row_sigma ** 2), cap)
            near = np.argmin(np.abs(d), axis=1)                  # the row a brick lies in
            k = np.arange(len(across))
            ll = float(np.sum(col[k, near] - pos[k, near]))
            if flip not in best or ll > best[flip][0]:
                best[flip] = (ll, float(s), near, np.abs(d[k, near]))
    flip = 1 if best[1][0] >= best[-1][0] else -1
    ll, shift, near, dist = best[flip]
    rows = np.where(dist <= p.row_gap, near, -1)
    relabelled = Counter()
    for i, r in enumerate(rows):
        if r >= 0 and votes[i]:
            label = max(sorted(votes[i]), key=lambda c: votes[i][c])
            if label != ROW_COLOURS[r]:
                relabelled[(label, ROW_COLOURS[r])] += 1
    return RowFit(flip, shift, rows, ll, best[-flip][0], relabelled)
