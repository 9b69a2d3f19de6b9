"""Robust statistics shared by the brick and wall parts of the topological mapper (ROS-free)."""
from dataclasses import dataclass

import numpy as np


@dataclass
class MedianResult:
    """Iterative median filter result: keep (N,) bool, median (2,) [m], iterations run, converged
    (the median moved less than the tolerance before the iteration limit)."""
    keep: np.ndarray
    median: np.ndarray
    iterations: int
    converged: bool


def iterative_median(xy, max_distance, max_iterations, tolerance):
    """Iterative median filter with outlier removal (paper Sec. 5.5).

    xy: (N, 2) positions [m].  Each iteration keeps the points within max_distance [m] of the
    current median and recomputes the (component-wise) median of the kept points; it stops when the
    median moves less than tolerance [m] or after max_iterations.  Raises ValueError when xy is
    empty or no point is left."""
    xy = np.asarray(xy, dtype=float).reshape(-1, 2)
    if len(xy) == 0:
        raise ValueError('iterative median of no points')
    med = np.median(xy, axis=0)
    converged, it = False, 0
    for it in range(1, int(max_iterations) + 1):
        keep = np.hypot(*(xy - med).T) <= max_distance
        if not np.any(keep):
            raise ValueError('iterative median: no point within %.1f m of the median' % max_distance)
        new = np.median(xy[keep], axis=0)
        moved = float(np.hypot(*(new - med)))
        med = new
        if moved < tolerance:
            converged = True
            break
    keep = np.hypot(*(xy - med).T) <= max_distance
    return MedianResult(keep, med, it, converged)


def checked_median(xy, p, what, fail, warnings):
    """iterative_median with the parameters p.median_outlier_distance, p.median_max_iterations and
    p.median_tolerance: raises fail('<what> scattered: ...') when no point is left, and appends a
    warning to the list warnings when the median did not converge."""
    try:
        med = iterative_median(xy, p.median_outlier_distance, p.median_max_iterations, p.median_tolerance)
    except ValueError as e:
        raise fail('%s scattered: %s' % (what, e))
    if not med.converged:
        warnings.append('%s median did not converge in %d iterations' % (what, med.iterations))
    return med


def pca2(xy, weights=None):
    """Principal axes of 2-D points: (mean (2,), stds (2,) [m] descending, axes (2, 2) rows = unit
    principal directions).  The stds are the square roots of the PCA variances (Sec. 5.5: they are
    proportional to the length and width of a stack)."""
    xy = np.asarray(xy, dtype=float).reshape(-1, 2)
    w = np.ones(len(xy)) if weights is None else np.asarray(weights, dtype=float)
    w = w / np.sum(w)
    mean = w @ xy
    d = xy - mean
    cov = (d * w[:, None]).T @ d
    val, vec = np.linalg.eigh(cov)
    order = np.argsort(val)[::-1]
    return mean, np.sqrt(np.clip(val[order], 0.0, None)), vec[:, order].T


def gaps_1d(values, gap):
    """Group sorted-or-not 1-D values into runs separated by more than gap; returns a list of index
    arrays (into values), ordered by increasing value."""
    v = np.asarray(values, dtype=float)
    order = np.argsort(v)
    groups, cur = [], [order[0]] if len(v) else []
    for a, b in zip(order[:-1], order[1:]):
        if v[b] - v[a] > gap:
            groups.append(np.array(cur))
            cur = []
        cur.append(b)
    if cur:
        groups.append(np.array(cur))
    return groups
