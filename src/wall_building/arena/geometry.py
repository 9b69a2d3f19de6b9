"""Small planar geometry helpers (ROS-free) for the arena model: oriented rectangles and convex
polygons in the world xy plane [m]; headings [rad] counter-clockwise from +x."""
import math

import numpy as np


def wrap_angle(a):
    """Angle wrapped to (-pi, pi] [rad]."""
    a = math.fmod(float(a) + math.pi, 2.0 * math.pi)
    if a <= 0.0:
        a += 2.0 * math.pi
    return a - math.pi


def line_angle_diff(a, b):
    """Unsigned angle [rad] between two undirected lines with headings a, b (mod pi), in [0, pi/2]."""
    d = abs(math.fmod(float(a) - float(b), math.pi))
    return min(d, math.pi - d)


def direction(heading):
    """Unit vector (2,) along a heading [rad]."""
    return np.array([math.cos(heading), math.sin(heading)])


def lateral(heading):
    """Unit vector (2,) 90 deg counter-clockwise (left) of a heading."""
    return np.array([-math.sin(heading), math.cos(heading)])


def rect_corners(center, heading, length, width):
    """Corners (4, 2) of an oriented rectangle, counter-clockwise.  length is along heading."""
    c, s = math.cos(heading), math.sin(heading)
    hl, hw = 0.5 * length, 0.5 * width
    u = np.array([c * hl, s * hl])
    v = np.array([-s * hw, c * hw])
    center = np.asarray(center, dtype=float)[:2]
    return np.array([center - u - v, center + u - v, center + u + v, center - u + v])


def polygon_area(poly):
    """Signed area [m^2] of a polygon (N, 2): positive when counter-clockwise."""
    p = np.asarray(poly, dtype=float)
    x, y = p[:, 0], p[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def convexity_problems(poly, min_edge=1e-3):
    """Human-readable reasons why poly (N, 2) is not a non-degenerate convex polygon ([] if it is).

    Collinear consecutive vertices are accepted; both orientations are accepted."""
    p = np.asarray(poly, dtype=float)
    n = len(p)
    if n < 3:
        return ['needs at least 3 vertices, got %d' % n]
    problems = []
    edges = np.roll(p, -1, axis=0) - p
    lengths = np.hypot(edges[:, 0], edges[:, 1])
    for i in np.nonzero(lengths < min_edge)[0]:
        problems.append('vertices %d and %d coincide' % (i, (i + 1) % n))
    if problems:
        return problems
    area = polygon_area(p)
    if abs(area) < 1.0:
        return ['degenerate polygon (area %.3f m^2)' % abs(area)]
    e2 = np.roll(edges, -1, axis=0)
    cross = edges[:, 0] * e2[:, 1] - edges[:, 1] * e2[:, 0]
    sign = 1.0 if area > 0 else -1.0
    tol = 1e-9 * float(np.max(lengths)) ** 2
    bad = np.nonzero(cross * sign < -tol)[0]
    for i in bad:
        problems.append('not convex at vertex %d' % ((i + 1) % n))
    # a star polygon has all turns the same sign but winds more than once
    if not problems:
        turn = np.arctan2(cross, np.sum(edges * e2, axis=1))
        if abs(abs(float(np.sum(turn))) - 2.0 * math.pi) > 1e-6:
            problems.append('self-intersecting polygon')
    return problems


def ccw(poly):
    """Copy of poly (N, 2) ordered counter-clockwise."""
    p = np.array(poly, dtype=float)
    return p if polygon_area(p) >= 0 else p[::-1].copy()


def edge_normals(poly_ccw):
    """(points (N,2), inward unit normals (N,2)) of the edges of a CCW convex polygon."""
    p = np.asarray(poly_ccw, dtype=float)
    e = _edges(p)
    n = np.stack([-e[:, 1], e[:, 0]], axis=1)
    n /= np.hypot(n[:, 0], n[:, 1])[:, None]
    return p, n


def inside_depth(poly_ccw, pts):
    """Signed distance [m] of points (M, 2) to the boundary of a CCW convex polygon, positive inside
    (exact inside, a lower bound of the distance outside).  Returns (M,)."""
    p, n = edge_normals(poly_ccw)
    pts = np.atleast_2d(np.asarray(pts, dtype=float))[:, :2]
    d = (pts[:, None, :] - p[None, :, :]) * n[None, :, :]
    return np.min(d.sum(axis=2), axis=1)


def _edges(poly):
    """Edge vectors (N, 2) p[i+1] - p[i] of a closed polygon (faster than np.roll for small N)."""
    e = np.empty_like(poly)
    e[:-1] = poly[1:] - poly[:-1]
    e[-1] = poly[0] - poly[-1]
    return e


def polygons_overlap(a, b, eps=1e-9):
    """True when two convex polygons (corner arrays) overlap with positive area (separating axis
    test); touching along an edge or at a corner is not an overlap."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    amin, amax, bmin, bmax = a.min(axis=0), a.max(axis=0), b.min(axis=0), b.max(axis=0)
    if (amax <= bmin + eps).any() or (bmax <= amin + eps).any():
        return False                          # separated along x or y (cheap early out)
    e = np.concatenate([_edges(a), _edges(b)])
    axes = np.array([-e[:, 1], e[:, 0]])      # (2, K) edge normals
    pa = a @ axes
    pb = b @ axes
    sep = (pa.max(axis=0) <= pb.min(axis=0) + eps) | (pb.max(axis=0) <= pa.min(axis=0) + eps)
    return not bool(sep.any())
