"""Oriented boxes and the geometric queries of the simulator's environment (ROS-free).

Frame: ``world`` (x east, y north, z up), units metres and radians.  A :class:`Box` is rotated
about the world z axis only (heading counter-clockwise from +x); a brick carried by a tilted UAV is
the only fully rotated box and uses :func:`ray_obb` with explicit axes.

Everything on the simulator's hot path works on plain Python floats: numpy calls on 3-vectors cost
microseconds each, which is more than the whole per-step budget of a UAV far from everything.
"""
import math

INF = math.inf


class Box:
    """A box rotated about world z (and optionally rolled about its own length axis).

    name, kind (e.g. 'uav_wall_block', 'uav_wall_wing', 'ugv_wall', 'brick'), colour: strings.
    center: (x, y, z) [m] of the box centre, world.  heading: [rad] of the box's length axis.
    size: (length, width, height) [m] along the box's x, y, z.
    owner: the object this box belongs to (a brick) or None for static structures.
    roll: [rad] about the box's length axis, orientation Rz(heading) Rx(roll) (the sloped channel
    wings of the arena model); footprint queries use the rolled box's xy bounds (fy).
    The derived fields (c, s, hx, hy, hz, fy, axis-aligned bounds xmin..zmax) are refreshed by
    :meth:`set_pose`; never assign center/heading directly.
    """
    __slots__ = ('name', 'kind', 'colour', 'size', 'owner', 'cx', 'cy', 'cz', 'heading', 'c', 's',
                 'hx', 'hy', 'hz', 'fy', 'roll', 'cr', 'sr', 'rolled',
                 'xmin', 'xmax', 'ymin', 'ymax', 'zmin', 'zmax')

    def __init__(self, name, kind, center, heading, size, colour='', owner=None, roll=0.0):
        self.name = str(name)
        self.kind = str(kind)
        self.colour = str(colour or '')
        self.size = (float(size[0]), float(size[1]), float(size[2]))
        if min(self.size) <= 0.0:
            raise ValueError('box %s: size %r must be positive' % (self.name, size))
        self.hx, self.hy, self.hz = 0.5 * self.size[0], 0.5 * self.size[1], 0.5 * self.size[2]
        self.owner = owner
        self.roll = float(roll)
        self.cr, self.sr = math.cos(self.roll), math.sin(self.roll)
        self.rolled = abs(self.roll) > 1e-9
        self.set_pose(center, heading)

    def set_pose(self, center, heading):
        """Move the box: center (3,) [m], heading [rad]."""
        self.cx, self.cy, self.cz = float(center[0]), float(center[1]), float(center[2])
        self.heading = float(heading)
        self.c, self.s = math.cos(self.heading), math.sin(self.heading)
        if self.rolled:
            self.fy = abs(self.cr) * self.hy + abs(self.sr) * self.hz
            ez = abs(self.sr) * self.hy + abs(self.cr) * self.hz
        else:
            self.fy, ez = self.hy, self.hz
        ex = abs(self.c) * self.hx + abs(self.s) * self.fy
        ey = abs(self.s) * self.hx + abs(self.c) * self.fy
        self.xmin, self.xmax = self.cx - ex, self.cx + ex
        self.ymin, self.ymax = self.cy - ey, self.cy + ey
        self.zmin, self.zmax = self.cz - ez, self.cz + ez

    @property
    def center(self):
        return (self.cx, self.cy, self.cz)

    @property
    def top(self):
        """z [m] of the top face."""
        return self.zmax

    def to_local(self, x, y, z):
        """World point -> box frame (lx along the length, ly across, lz up from the centre) [m]."""
        dx, dy = x - self.cx, y - self.cy
        return self.c * dx + self.s * dy, -self.s * dx + self.c * dy, z - self.cz

    def to_world(self, lx, ly, lz):
        """Box-frame point -> world [m]."""
        return (self.cx + self.c * lx - self.s * ly, self.cy + self.s * lx + self.c * ly,
                self.cz + lz)

    def contains_xy(self, x, y, margin=0.0):
        """True when (x, y) lies over the box's footprint grown by margin [m]."""
        dx, dy = x - self.cx, y - self.cy
        return (abs(self.c * dx + self.s * dy) <= self.hx + margin
                and abs(-self.s * dx + self.c * dy) <= self.fy + margin)

    def corners_xy(self):
        """Footprint corners [(x, y)] x 4, counter-clockwise."""
        c, s, hx, hy = self.c, self.s, self.hx, self.fy
        return [(self.cx + c * a - s * b, self.cy + s * a + c * b)
                for a, b in ((-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy))]

    def __repr__(self):
        return 'Box(%r, %r, (%.3f, %.3f, %.3f), %.3f, %r)' % (
            self.name, self.kind, self.cx, self.cy, self.cz, self.heading, self.size)


def penetration(box, x, y, z):
    """Contact of a point with a box: ``(depth [m], nx, ny, nz)`` or None when the point is outside.

    depth > 0 is the distance to the nearest face; n is that face's outward unit normal (world), the
    direction that pushes the point out.
    """
    if z <= box.zmin or z >= box.zmax:
        return None
    dx, dy = x - box.cx, y - box.cy
    c, s = box.c, box.s
    lx = c * dx + s * dy
    dxf = box.hx - abs(lx)
    if dxf <= 0.0:
        return None
    if box.rolled:
        return _penetration_rolled(box, lx, -s * dx + c * dy, z - box.cz, dxf)
    ly = -s * dx + c * dy
    dyf = box.hy - abs(ly)
    if dyf <= 0.0:
        return None
    lz = z - box.cz
    dzf = box.hz - abs(lz)
    if dzf <= dxf and dzf <= dyf:
        return dzf, 0.0, 0.0, (1.0 if lz >= 0.0 else -1.0)
    if dxf <= dyf:
        sg = 1.0 if lx >= 0.0 else -1.0
        return dxf, sg * c, sg * s, 0.0
    sg = 1.0 if ly >= 0.0 else -1.0
    return dyf, -sg * s, sg * c, 0.0


def _penetration_rolled(box, lx, ly, lz, dxf):
    cr, sr = box.cr, box.sr
    ly, lz = cr * ly + sr * lz, -sr * ly + cr * lz
    dyf = box.hy - abs(ly)
    dzf = box.hz - abs(lz)
    if dyf <= 0.0 or dzf <= 0.0:
        return None
    if dxf < dyf and dxf < dzf:
        sg = 1.0 if lx >= 0.0 else -1.0
        return dxf, sg * box.c, sg * box.s, 0.0
    if dzf <= dyf:
        depth, ny, nz = dzf, 0.0, (1.0 if lz >= 0.0 else -1.0)
    else:
        depth, ny, nz = dyf, (1.0 if ly >= 0.0 else -1.0), 0.0
    ny, nz = cr * ny - sr * nz, sr * ny + cr * nz       # unroll, then un-yaw
    return depth, -box.s * ny, box.c * ny, nz


def ray_box(box, ox, oy, oz, dx, dy, dz, max_range=INF):
    """Distance [m] along a ray (origin o, unit direction d, world) to its first hit of a box
    (inf if none).

    A ray starting inside the box hits at distance 0.
    """
    rx, ry, rz = ox - box.cx, oy - box.cy, oz - box.cz
    c, s = box.c, box.s
    py, dyl = -s * rx + c * ry, -s * dx + c * dy
    if box.rolled:
        cr, sr = box.cr, box.sr
        py, rz = cr * py + sr * rz, -sr * py + cr * rz
        dyl, dz = cr * dyl + sr * dz, -sr * dyl + cr * dz
    return _slabs(((c * rx + s * ry, c * dx + s * dy, box.hx), (py, dyl, box.hy), (rz, dz, box.hz)),
                  max_range)


def ray_obb(center, axes, half, ox, oy, oz, dx, dy, dz, max_range=INF):
    """Like :func:`ray_box` for a box of any rotation: axes = three unit vectors (world) of the
    box's x, y, z; half = half extents [m]."""
    rx, ry, rz = ox - center[0], oy - center[1], oz - center[2]
    slabs = []
    for a, h in zip(axes, half):
        slabs.append((a[0] * rx + a[1] * ry + a[2] * rz, a[0] * dx + a[1] * dy + a[2] * dz, h))
    return _slabs(slabs, max_range)


def _slabs(slabs, max_range):
    t0, t1 = 0.0, max_range
    for p, d, h in slabs:
        if abs(d) < 1e-12:
            if p < -h or p > h:
                return INF
            continue
        inv = 1.0 / d
        ta, tb = (-h - p) * inv, (h - p) * inv
        if ta > tb:
            ta, tb = tb, ta
        if ta > t0:
            t0 = ta
        if tb < t1:
            t1 = tb
        if t0 > t1:
            return INF
    return t0


def ray_ground(oz, dz, max_range=INF):
    """Distance [m] along a ray to the ground plane z = 0 (from above), or inf."""
    if oz <= 0.0:
        return 0.0
    if dz >= -1e-12:
        return INF
    t = -oz / dz
    return t if t <= max_range else INF


def ray_sphere(cx, cy, cz, r, ox, oy, oz, dx, dy, dz, max_range=INF):
    """Distance [m] along a ray to a sphere of radius r [m], or inf (origin inside: 0)."""
    px, py, pz = ox - cx, oy - cy, oz - cz
    b = px * dx + py * dy + pz * dz
    cc = px * px + py * py + pz * pz - r * r
    if cc <= 0.0:
        return 0.0
    if b > 0.0:
        return INF
    disc = b * b - cc
    if disc < 0.0:
        return INF
    t = -b - math.sqrt(disc)
    return t if t <= max_range else INF


def footprint_mtv(a, b, margin=0.0):
    """Separating-axis test of two boxes' footprints (xy).

    Returns None when they do not overlap (touching, or a gap of at least margin [m]), else the
    minimal translation (mx, my) [m] that moves ``a`` out of ``b`` plus margin.
    """
    axes = ((a.c, a.s), (-a.s, a.c), (b.c, b.s), (-b.s, b.c))
    best, bx, by = INF, 0.0, 0.0
    dxc, dyc = a.cx - b.cx, a.cy - b.cy
    for ux, uy in axes:
        ra = a.hx * abs(a.c * ux + a.s * uy) + a.fy * abs(-a.s * ux + a.c * uy)
        rb = b.hx * abs(b.c * ux + b.s * uy) + b.fy * abs(-b.s * ux + b.c * uy)
        d = dxc * ux + dyc * uy
        ov = ra + rb + margin - abs(d)
        if ov <= 1e-9:
            return None
        if ov < best:
            sg = 1.0 if d >= 0.0 else -1.0
            best, bx, by = ov, sg * ux * ov, sg * uy * ov
    return bx, by


def footprints_overlap(a, b, margin=0.0):
    """True when the footprints of boxes a and b overlap (with positive area) or are closer than
    margin [m]."""
    return footprint_mtv(a, b, margin) is not None


def footprint_overlap_area(a, b):
    """Area [m^2] of the intersection of two boxes' footprints (convex clipping)."""
    poly = a.corners_xy()
    clip = b.corners_xy()
    for i in range(4):
        (x1, y1), (x2, y2) = clip[i], clip[(i + 1) % 4]
        ex, ey = x2 - x1, y2 - y1
        out = []
        n = len(poly)
        for j in range(n):
            p, q = poly[j], poly[(j + 1) % n]
            sp = ex * (p[1] - y1) - ey * (p[0] - x1)
            sq = ex * (q[1] - y1) - ey * (q[0] - x1)
            if sp >= 0.0:
                out.append(p)
            if (sp >= 0.0) != (sq >= 0.0):
                t = sp / (sp - sq)
                out.append((p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])))
        poly = out
        if not poly:
            return 0.0
    area = 0.0
    for j in range(len(poly)):
        (x1, y1), (x2, y2) = poly[j], poly[(j + 1) % len(poly)]
        area += x1 * y2 - x2 * y1
    return abs(0.5 * area)


def point_in_convex(px, py, edges):
    """True when (px, py) is inside a convex polygon given by :func:`convex_edges`."""
    for x0, y0, nx, ny in edges:
        if (px - x0) * nx + (py - y0) * ny < 0.0:
            return False
    return True


def convex_edges(poly):
    """[(x0, y0, inward nx, ny)] of a convex polygon [(x, y)] in either orientation."""
    pts = [(float(p[0]), float(p[1])) for p in poly]
    n = len(pts)
    area = sum(pts[i][0] * pts[(i + 1) % n][1] - pts[(i + 1) % n][0] * pts[i][1] for i in range(n))
    sg = 1.0 if area >= 0.0 else -1.0
    out = []
    for i in range(n):
        (x0, y0), (x1, y1) = pts[i], pts[(i + 1) % n]
        ex, ey = x1 - x0, y1 - y0
        ln = math.hypot(ex, ey) or 1.0
        out.append((x0, y0, -sg * ey / ln, sg * ex / ln))
    return out


def yaw_of(rot):
    """Heading [rad] of the x axis of a rotation given as a 3x3 nested sequence."""
    return math.atan2(rot[1][0], rot[0][0])


def quat_from_matrix(r):
    """Quaternion (x, y, z, w) of a 3x3 rotation matrix (nested sequence)."""
    m00, m01, m02 = r[0][0], r[0][1], r[0][2]
    m10, m11, m12 = r[1][0], r[1][1], r[1][2]
    m20, m21, m22 = r[2][0], r[2][1], r[2][2]
    tr = m00 + m11 + m22
    if tr > 0.0:
        s = 0.5 / math.sqrt(tr + 1.0)
        return ((m21 - m12) * s, (m02 - m20) * s, (m10 - m01) * s, 0.25 / s)
    if m00 > m11 and m00 > m22:
        s = 2.0 * math.sqrt(1.0 + m00 - m11 - m22)
        return (0.25 * s, (m01 + m10) / s, (m02 + m20) / s, (m21 - m12) / s)
    if m11 > m22:
        s = 2.0 * math.sqrt(1.0 + m11 - m00 - m22)
        return ((m01 + m10) / s, 0.25 * s, (m12 + m21) / s, (m02 - m20) / s)
    s = 2.0 * math.sqrt(1.0 + m22 - m00 - m11)
    return ((m02 + m20) / s, (m12 + m21) / s, 0.25 * s, (m10 - m01) / s)


def quat_from_yaw(h):
    """Quaternion (x, y, z, w) of a rotation by h [rad] about z."""
    return (0.0, 0.0, math.sin(0.5 * h), math.cos(0.5 * h))


class Grid:
    """Coarse 2D broad phase over the world xy plane.

    Each item (anything with xmin, xmax, ymin, ymax, zmax) is listed in every cell its footprint
    bounds, grown by ``margin`` [m], touch; ``cell_top`` keeps the highest zmax per cell.  A query
    for a point therefore returns every item within ``margin`` of it (plus some farther ones).
    """

    def __init__(self, cell=2.0, margin=1.0):
        self.cell = float(cell)
        self.inv = 1.0 / self.cell
        self.margin = float(margin)
        self.cells = {}
        self.top = {}

    def key(self, x, y):
        return (math.floor(x * self.inv), math.floor(y * self.inv))

    def _keys(self, item):
        m, inv = self.margin, self.inv
        i0, i1 = math.floor((item.xmin - m) * inv), math.floor((item.xmax + m) * inv)
        j0, j1 = math.floor((item.ymin - m) * inv), math.floor((item.ymax + m) * inv)
        return [(i, j) for i in range(i0, i1 + 1) for j in range(j0, j1 + 1)]

    def insert(self, item):
        for k in self._keys(item):
            self.cells.setdefault(k, []).append(item)
            if item.zmax > self.top.get(k, -INF):
                self.top[k] = item.zmax

    def remove(self, item):
        for k in self._keys(item):
            lst = self.cells.get(k)
            if not lst:
                continue
            for i, it in enumerate(lst):
                if it is item:
                    del lst[i]
                    break
            self.top[k] = max((it.zmax for it in lst), default=-INF)

    def at(self, x, y):
        """Items listed in the cell of (x, y) (do not modify the returned list)."""
        return self.cells.get((math.floor(x * self.inv), math.floor(y * self.inv)), ())

    def top_at(self, x, y):
        """Highest zmax [m] of the items of the cell of (x, y), -inf for an empty cell."""
        return self.top.get((math.floor(x * self.inv), math.floor(y * self.inv)), -INF)

    def query(self, xmin, xmax, ymin, ymax):
        """Distinct items of every cell the rectangle (grown by nothing) touches."""
        inv = self.inv
        i0, i1 = math.floor(xmin * inv), math.floor(xmax * inv)
        j0, j1 = math.floor(ymin * inv), math.floor(ymax * inv)
        if i0 == i1 and j0 == j1:
            return list(self.cells.get((i0, j0), ()))
        seen, out = set(), []
        for i in range(i0, i1 + 1):
            for j in range(j0, j1 + 1):
                for it in self.cells.get((i, j), ()):
                    if id(it) not in seen:
                        seen.add(id(it))
                        out.append(it)
        return out

    def max_top(self, xmin, xmax, ymin, ymax):
        """Highest zmax [m] over the cells the rectangle touches (-inf if all empty)."""
        inv, top = self.inv, self.top
        i0, i1 = math.floor(xmin * inv), math.floor(xmax * inv)
        j0, j1 = math.floor(ymin * inv), math.floor(ymax * inv)
        best = -INF
        for i in range(i0, i1 + 1):
            for j in range(j0, j1 + 1):
                v = top.get((i, j), -INF)
                if v > best:
                    best = v
        return best

    def along_ray(self, ox, oy, dx, dy, length):
        """Distinct items of the cells a 2D segment from (ox, oy) along (dx, dy) (not necessarily
        unit) for ``length`` [m] of the 3D ray crosses (Amanatides-Woo traversal)."""
        ex, ey = ox + dx * length, oy + dy * length
        i, j = math.floor(ox * self.inv), math.floor(oy * self.inv)
        ie, je = math.floor(ex * self.inv), math.floor(ey * self.inv)
        if i == ie and j == je:
            return self.cells.get((i, j), ())
        cells = self.cells
        seen, out = set(), []
        si = 1 if dx > 0 else -1
        sj = 1 if dy > 0 else -1
        cs = self.cell
        tdx = cs / abs(dx) if dx != 0.0 else INF
        tdy = cs / abs(dy) if dy != 0.0 else INF
        tmx = (((i + (si > 0)) * cs - ox) / dx) if dx != 0.0 else INF
        tmy = (((j + (sj > 0)) * cs - oy) / dy) if dy != 0.0 else INF
        n = abs(ie - i) + abs(je - j) + 1
        for _ in range(n):
            for it in cells.get((i, j), ()):
                if id(it) not in seen:
                    seen.add(id(it))
                    out.append(it)
            if i == ie and j == je:
                break
            if tmx < tmy:
                i += si
                tmx += tdx
            else:
                j += sj
                tmy += tdy
        return out
