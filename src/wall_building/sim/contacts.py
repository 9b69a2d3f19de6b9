"""Contact wrench between one UAV (with its carried brick) and the static world (ROS-free).

Frames: world ``world`` (z up), body ``uavN/fcu`` (FLU); SI units.  Contact points are fixed in
the body frame: the four landing-gear feet, the four motors (a prop strike), the sprung magnet face
(when nothing is held) and, when a brick is held, its eight corners plus samples of its bottom face
(every <= 0.3 m along it).  Each point is tested against the ground plane z = 0 and the boxes the
broad phase returns (static structures and RESTING / ON_WALL bricks, which never move).

Normal force: spring-damper on the penetration depth d [m] and its rate,
``Fn = max(0, k d - c v_n)``.  The magnet face is sprung: stiffness ``face_spring`` up to the
spring travel (0.05 m), then ``face_hard`` (the rod is rigid).  Tangential force: a stick spring to
the point's anchor on the surface plus damping, limited to the Coulomb cone ``mu Fn`` (the anchor
slides when the cone is exceeded), so a landed UAV neither creeps nor jitters.  Stiffness and
damping are chosen for the explicit 200 Hz step (the wrench is held over the step, the UAV
integrates semi-implicitly): per foot k = 2500 N/m gives the 3.5 kg UAV on four feet a 53 rad/s
vertical mode (omega dt = 0.27) and 3.4 mm static sag, and every damping term stays below
c dt / J ~ 1 in the roll/pitch modes down to J = 0.045 kg m^2 (config/environment.yaml).  The
points of a held brick share the stiffness of four points between all its bottom points, so a
long brick is not stiffer than a short one.  Plates (6 mm) are ignored for contacts.
"""
import math


def _floats(a):
    """Plain floats (nested lists for a matrix) of a numpy array or a sequence."""
    return a.tolist() if hasattr(a, 'tolist') else [_floats(v) if hasattr(v, '__len__') else
                                                      float(v) for v in a]


class Kin:
    """Plain-float snapshot of a RigidState: position p [m], rotation r (9 floats, row-major,
    body -> world), velocity v [m/s] world, body rate wb [rad/s] and the same rate in world
    wx..wz."""
    __slots__ = ('px', 'py', 'pz', 'r', 'vx', 'vy', 'vz', 'wb', 'wx', 'wy', 'wz')

    def __init__(self, state):
        self.px, self.py, self.pz = _floats(state.position)
        (a, b, c), (d, e, f), (g, h, i) = _floats(state.rotation)
        self.r = (a, b, c, d, e, f, g, h, i)
        self.vx, self.vy, self.vz = _floats(state.velocity)
        w0, w1, w2 = self.wb = tuple(_floats(state.omega))
        self.wx = a * w0 + b * w1 + c * w2
        self.wy = d * w0 + e * w1 + f * w2
        self.wz = g * w0 + h * w1 + i * w2

    def to_world(self, p):
        """World point [m] of a body-frame point."""
        r = self.r
        x, y, z = p
        return (self.px + r[0] * x + r[1] * y + r[2] * z, self.py + r[3] * x + r[4] * y + r[5] * z,
                self.pz + r[6] * x + r[7] * y + r[8] * z)

    def to_world_vec(self, v):
        r = self.r
        x, y, z = v
        return (r[0] * x + r[1] * y + r[2] * z, r[3] * x + r[4] * y + r[5] * z,
                r[6] * x + r[7] * y + r[8] * z)

    def to_body_vec(self, v):
        """Body-frame components of a world vector."""
        r = self.r
        x, y, z = v
        return (r[0] * x + r[3] * y + r[6] * z, r[1] * x + r[4] * y + r[7] * z,
                r[2] * x + r[5] * y + r[8] * z)


class ContactMemory:
    """Per-UAV contact state kept between steps: the stick anchors of the points in contact."""
    __slots__ = ('anchors',)

    def __init__(self):
        self.anchors = {}


class WrenchResult:
    """Sum of the contact forces of one call: force (fx, fy, fz) [N] world, torque (mx, my, mz)
    [N m] world about the UAV origin; brick_force / brick_torque: the part acting on the held brick
    (same frame and reference point); contact: any point touches; impacts: [(approach speed [m/s],
    point class, surface name, surface kind)] of points that started touching in this call."""
    __slots__ = ('fx', 'fy', 'fz', 'mx', 'my', 'mz', 'brick_force', 'brick_torque', 'contact',
                 'impacts')

    def __init__(self):
        self.fx = self.fy = self.fz = self.mx = self.my = self.mz = 0.0
        self.brick_force = (0.0, 0.0, 0.0)
        self.brick_torque = (0.0, 0.0, 0.0)
        self.contact = False
        self.impacts = []


def uav_points(frames, params):
    """[(key, class, (x, y, z) body [m])] of the UAV itself: 'foot' x4, 'prop' x4, 'face' x1."""
    feet = frames.get('landing_gear', {}).get('feet') or [[0.25, 0.25, -0.42], [0.25, -0.25, -0.42],
                                                          [-0.25, 0.25, -0.42],
                                                          [-0.25, -0.25, -0.42]]
    out = [(('foot', i), 'foot', tuple(float(v) for v in f)) for i, f in enumerate(feet)]
    for i, m in enumerate(params.get('motor_points', ())):
        out.append((('prop', i), 'prop', tuple(float(v) for v in m)))
    g = frames.get('frames', {}).get('gripper', {}).get('xyz', (0.0, 0.0, -0.32))
    out.append((('face', 0), 'face', tuple(float(v) for v in g)))
    return out


def brick_points(length, width, height, spacing=0.3):
    """Brick-frame points [m] of a brick: 8 corners plus bottom-face samples every <= spacing [m]
    along both long bottom edges.  Returns (points, number of bottom points)."""
    hx, hy, hz = 0.5 * length, 0.5 * width, 0.5 * height
    n = max(1, int(math.ceil(length / spacing)))
    bottom = [(-hx + length * k / n, sy * hy, -hz) for k in range(n + 1) for sy in (-1.0, 1.0)]
    top = [(sx * hx, sy * hy, hz) for sx in (-1.0, 1.0) for sy in (-1.0, 1.0)]
    return bottom + top, len(bottom)


class ContactModel:
    """Spring-damper + stick/slip friction contacts (module doc); params: the ``contacts`` section
    of config/environment.yaml."""

    def __init__(self, params, penetration):
        def cls(name):
            p = params[name]
            return (float(p['stiffness']), float(p['damping']), float(p['tangential_stiffness']),
                    float(p['tangential_damping']), float(p['friction']))
        self.cls = {'foot': cls('foot'), 'prop': cls('prop'), 'brick': cls('brick')}
        f = params['face']
        self.face = (float(f['spring']), float(f['spring_damping']), float(f['hard_stiffness']),
                     float(f['hard_damping']), float(f['tangential_stiffness']),
                     float(f['tangential_damping']), float(f['friction']), float(f['travel']))
        self.penetration = penetration

    def wrench(self, mem, kin, points, boxes, brick_scale=1.0):
        """Contact wrench (WrenchResult) of body-frame points [(key, class, (x, y, z))] against the
        ground and ``boxes``; mem (ContactMemory) is updated.  brick_scale multiplies the
        stiffness/damping of 'brick' points."""
        res = WrenchResult()
        old, new = mem.anchors, {}
        pen = self.penetration
        r = kin.r
        px, py, pz = kin.px, kin.py, kin.pz
        bfx = bfy = bfz = bmx = bmy = bmz = 0.0
        for key, kind, (bx, by, bz) in points:
            rx = r[0] * bx + r[1] * by + r[2] * bz
            ry = r[3] * bx + r[4] * by + r[5] * bz
            rz = r[6] * bx + r[7] * by + r[8] * bz
            x, y, z = px + rx, py + ry, pz + rz
            depth, nx, ny, nz, surf = (-z, 0.0, 0.0, 1.0, None) if z < 0.0 else (0.0, 0.0, 0.0, 0.0,
                                                                                  None)
            for box in boxes:
                if (x <= box.xmin or x >= box.xmax or y <= box.ymin or y >= box.ymax
                        or z <= box.zmin or z >= box.zmax):
                    continue
                hit = pen(box, x, y, z)
                if hit is not None and hit[0] > depth:
                    depth, nx, ny, nz = hit
                    surf = box
            if depth <= 0.0:
                continue
            # velocity of the point
            vx = kin.vx + kin.wy * rz - kin.wz * ry
            vy = kin.vy + kin.wz * rx - kin.wx * rz
            vz = kin.vz + kin.wx * ry - kin.wy * rx
            vn = vx * nx + vy * ny + vz * nz
            if kind == 'face':
                ks, cs, kh, ch, kt, ct, mu, travel = self.face
                if depth <= travel:
                    fn = ks * depth - cs * vn
                else:
                    fn = ks * travel + kh * (depth - travel) - ch * vn
            else:
                k, c, kt, ct, mu = self.cls[kind]
                if kind == 'brick':
                    k, c = k * brick_scale, c * brick_scale
                    kt, ct = kt * brick_scale, ct * brick_scale
                fn = k * depth - c * vn
            if fn < 0.0:
                fn = 0.0
            sx, sy, sz = x + nx * depth, y + ny * depth, z + nz * depth
            a = old.get(key)
            if a is None:
                a = (sx, sy, sz)
                res.impacts.append((-vn if vn < 0.0 else 0.0, kind, surf.name if surf else 'ground',
                                    surf.kind if surf else 'ground'))
            dx, dy, dz = sx - a[0], sy - a[1], sz - a[2]
            dn = dx * nx + dy * ny + dz * nz
            dx, dy, dz = dx - dn * nx, dy - dn * ny, dz - dn * nz
            vtx, vty, vtz = vx - vn * nx, vy - vn * ny, vz - vn * nz
            ftx, fty, ftz = -kt * dx - ct * vtx, -kt * dy - ct * vty, -kt * dz - ct * vtz
            ft = math.sqrt(ftx * ftx + fty * fty + ftz * ftz)
            lim = mu * fn
            if ft > lim:
                sc = lim / ft if ft > 0.0 else 0.0
                ftx, fty, ftz = ftx * sc, fty * sc, ftz * sc
                a = (sx + ftx / kt, sy + fty / kt, sz + ftz / kt)
            new[key] = a
            fx, fy, fz = fn * nx + ftx, fn * ny + fty, fn * nz + ftz
            mx, my, mz = ry * fz - rz * fy, rz * fx - rx * fz, rx * fy - ry * fx
            res.fx += fx
            res.fy += fy
            res.fz += fz
            res.mx += mx
            res.my += my
            res.mz += mz
            if kind == 'brick':
                bfx += fx
                bfy += fy
                bfz += fz
                bmx += mx
                bmy += my
                bmz += mz
        mem.anchors = new
        if new:
            res.contact = True
            res.brick_force, res.brick_torque = (bfx, bfy, bfz), (bmx, bmy, bmz)
        return res
