"""Linear Kalman filter primitives for the detection map (paper Sec. 5.4), ROS-free.

Angles [rad] are counter-clockwise from +x in the ``world`` frame.  Bricks and wall segments are
symmetric under a half turn, so their headings are *axial*: h and h + pi describe the same object.
Axial headings are kept in [-pi/2, pi/2) and their innovations wrapped to [-pi/2, pi/2).

The filter is a static-object LKF: the state does not move on its own, but a random-walk process
noise Q [unit^2/s] lets it follow slow apparent motion such as GPS drift (paper Sec. 5.4).
"""
import math

import numpy as np

ANGLE = 'angle'          # a directed angle: wrapped to [-pi, pi)
AXIAL = 'axial'          # a pi-ambiguous heading: wrapped to [-pi/2, pi/2)


def wrap_angle(a):
    """Angle(s) wrapped to [-pi, pi) [rad]; numpy arrays are wrapped element-wise."""
    if np.ndim(a):
        return (np.asarray(a, dtype=float) + math.pi) % (2.0 * math.pi) - math.pi
    return (float(a) + math.pi) % (2.0 * math.pi) - math.pi


def wrap_axial(a):
    """pi-ambiguous heading(s) wrapped to [-pi/2, pi/2) [rad]."""
    if np.ndim(a):
        return (np.asarray(a, dtype=float) + 0.5 * math.pi) % math.pi - 0.5 * math.pi
    return (float(a) + 0.5 * math.pi) % math.pi - 0.5 * math.pi


def axial_diff(a, b):
    """Unsigned difference [rad] in [0, pi/2] between pi-ambiguous headings a and b."""
    d = wrap_axial(np.asarray(a, dtype=float) - np.asarray(b, dtype=float))
    return np.abs(d) if np.ndim(d) else abs(float(d))


def axial_mean(headings, weights=None):
    """Weighted mean [rad] in [-pi/2, pi/2) of pi-ambiguous headings (mean of doubled angles).

    Raises ValueError on an empty input or when the doubled angles cancel out (no mean)."""
    h = np.asarray(headings, dtype=float).ravel()
    if h.size == 0:
        raise ValueError('axial_mean of no headings')
    w = np.ones_like(h) if weights is None else np.asarray(weights, dtype=float).ravel()
    s, c = float(np.sum(w * np.sin(2 * h))), float(np.sum(w * np.cos(2 * h)))
    if math.hypot(s, c) < 1e-9 * max(1.0, float(np.sum(np.abs(w)))):
        raise ValueError('axial_mean undefined: the headings cancel out')
    return wrap_axial(0.5 * math.atan2(s, c))


def axial_median(headings, reference=None):
    """Median [rad] of pi-ambiguous headings, taken after unwrapping them to within pi/2 of a
    reference heading (default: their axial mean); result in [-pi/2, pi/2)."""
    h = np.asarray(headings, dtype=float).ravel()
    if h.size == 0:
        raise ValueError('axial_median of no headings')
    ref = axial_mean(h) if reference is None else float(reference)
    return wrap_axial(ref + float(np.median(wrap_axial(h - ref))))


def weighted_state_mean(states, weights, kinds):
    """Weighted mean of state vectors (K, n) with per-component kind (None, ANGLE or AXIAL):
    linear components are averaged, angles by their unit vectors, axial ones by doubled angles."""
    x = np.asarray(states, dtype=float)
    w = np.asarray(weights, dtype=float)
    if x.ndim != 2 or len(w) != len(x) or np.sum(w) <= 0:
        raise ValueError('weighted_state_mean: need (K, n) states and K positive weights')
    w = w / np.sum(w)
    out = w @ x
    for i, k in enumerate(kinds):
        if k == ANGLE:
            out[i] = math.atan2(float(w @ np.sin(x[:, i])), float(w @ np.cos(x[:, i])))
        elif k == AXIAL:
            s, c = float(w @ np.sin(2 * x[:, i])), float(w @ np.cos(2 * x[:, i]))
            # opposite axial headings (cancel out): fall back to the heaviest one
            out[i] = 0.5 * math.atan2(s, c) if math.hypot(s, c) > 1e-9 else x[int(np.argmax(w)), i]
            out[i] = wrap_axial(out[i])
    return out


class LinearKalman:
    """Static-state linear Kalman filter with identity measurement model on a subset of the state.

    x: state (n,); P: covariance (n, n); kinds: per component None (linear), ANGLE or AXIAL;
    q: process noise spectral densities (n,) [unit^2/s]; t: time [s] of the last update.
    """

    def __init__(self, x0, P0, kinds, q, t=0.0):
        self.x = np.array(x0, dtype=float)
        n = self.x.size
        self.P = np.array(P0, dtype=float).reshape(n, n)
        self.kinds = tuple(kinds)
        self.q = np.asarray(q, dtype=float).reshape(n)
        if len(self.kinds) != n:
            raise ValueError('LinearKalman: %d kinds for a state of size %d' % (len(self.kinds), n))
        if not np.all(np.isfinite(self.x)) or not np.all(np.isfinite(self.P)):
            raise ValueError('LinearKalman: non-finite initial state or covariance')
        self.t = float(t)
        self._wrap()

    def _wrap(self):
        for i, k in enumerate(self.kinds):
            if k == ANGLE:
                self.x[i] = wrap_angle(self.x[i])
            elif k == AXIAL:
                self.x[i] = wrap_axial(self.x[i])

    def innovation(self, z, idx):
        """z - x[idx] with angle / axial components wrapped."""
        y = np.asarray(z, dtype=float) - self.x[idx]
        for j, i in enumerate(idx):
            if self.kinds[i] == ANGLE:
                y[j] = wrap_angle(y[j])
            elif self.kinds[i] == AXIAL:
                y[j] = wrap_axial(y[j])
        return y

    def predict(self, t):
        """Advance to time t [s]: P += diag(q) * dt (dt < 0, e.g. out-of-order input, is ignored)."""
        dt = float(t) - self.t
        if dt > 0.0:
            self.P[np.diag_indices_from(self.P)] += self.q * dt
            self.t = float(t)

    def correct(self, z, R, idx=None):
        """Measurement update with z (m,) of the state components idx (default: all) and noise
        covariance R (m, m) or its diagonal (m,).  Returns the innovation (m,)."""
        idx = list(range(self.x.size)) if idx is None else list(idx)
        R = np.asarray(R, dtype=float)
        R = np.diag(R) if R.ndim == 1 else R
        y = self.innovation(z, idx)
        H = np.zeros((len(idx), self.x.size))
        H[np.arange(len(idx)), idx] = 1.0
        S = H @ self.P @ H.T + R
        K = np.linalg.solve(S, H @ self.P).T              # P H^T S^-1 (S and P symmetric)
        self.x = self.x + K @ y
        IKH = np.eye(self.x.size) - K @ H
        self.P = IKH @ self.P @ IKH.T + K @ R @ K.T       # Joseph form: stays symmetric PSD
        self._wrap()
        return y

    def copy(self):
        k = LinearKalman(self.x, self.P, self.kinds, self.q, self.t)
        return k
