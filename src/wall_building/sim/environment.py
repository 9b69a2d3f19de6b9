"""The environment half of the simulator: static structures, bricks, magnet grippers, contacts and
trial events (ROS-free).  World frame ``world`` (x east, y north, z up), body frame ``uavN/fcu``
(FLU), SI units.

Call order per physics step (sim.world.World):

1. ``interact(uav, t, state, dt)`` for every UAV, before it integrates: the contact wrench on its
   feet, motors, sprung magnet face and held brick, plus the held brick's weight (Interaction);
2. the UAVs integrate;
3. ``step(t + dt, dt, states)``: magnet release / attach / in-flight drop, falling bricks, events
   (crash, collision, proximity, border).  ``crashed(uav)`` is then final.

Costs (scripts/bench/sim_env_cost.py): a UAV more than the broad-phase margin away from everything
costs one dict lookup in ``interact``; resting bricks cost nothing per step.
"""
import math

import numpy as np

from . import geometry as G
from .bricks import ATTACHED, FALLING, BrickField, BrickInit, ChannelGeom
from .contacts import ContactMemory, ContactModel, Kin, brick_points, uav_points
from .events import EventMonitor, crash_reason
from .gripper import Gripper
from .types import Interaction, SimEvent

__all__ = ['Environment', 'BrickInit', 'ChannelGeom']

KIND_TYPE = {'uav_wall_block': 'UAV_WALL', 'uav_wall_wing': 'UAV_WALL_WING',
             'ugv_wall': 'UGV_WALL', 'takeoff_area': 'TAKEOFF_AREA', 'border': 'BORDER'}
NOT_OBSTACLES = ('takeoff_area', 'brick_plate')


class _Uav:
    __slots__ = ('name', 'gripper', 'mem', 'kin', 'pos', 'crashed', 'crash', 'points',
                 'points_held', 'reach', 'brick_scale')


class Environment:
    """Static boxes, bricks and channels shared by N UAVs (module doc for the call order).

    static_boxes: list of geometry.Box (or objects with name, kind, center, heading, size,
    colour_name/colour and optional roll); bricks: list of BrickInit (or objects with id, colour,
    center, heading); channels: list of ChannelGeom (or arena Channel-like objects); border: (N, 2)
    convex polygon [m]; uav_names: list of str; frames: dict of config/uav_frames.yaml; params:
    dict of config/environment.yaml; rng: numpy.random.Generator, the only randomness.
    """

    def __init__(self, static_boxes, bricks, channels, border, uav_names, frames, params, rng):
        self.params = params
        self.rng = rng
        self.g = float(params.get('gravity', 9.81))
        bp = params['broad_phase']
        self.grid = G.Grid(bp['cell'], bp['margin'])
        self.static = [_as_box(b) for b in static_boxes]
        self.static = [b for b in self.static if b.kind not in NOT_OBSTACLES]
        for b in self.static:
            self.grid.insert(b)
        self.channels = [_as_channel(c, i) for i, c in enumerate(channels)]
        inits = [b if isinstance(b, BrickInit) else BrickInit(b.id, b.colour, b.center, b.heading)
                 for b in bricks]
        bparams = dict(params['bricks'], gravity=self.g)
        self.field = BrickField(inits, self.channels, self.grid, bparams, rng)
        cparams = dict(params['contacts'])
        travel = frames.get('gripper', {}).get('spring_travel', 0.05)
        cparams['face'] = dict(cparams['face'], travel=travel)     # one source: uav_frames.yaml
        self.contacts = ContactModel(cparams, G.penetration)
        self.brick_spacing = float(cparams['brick_point_spacing'])
        ev = params['events']
        self.crash_speed = float(ev['crash_impact_speed'])
        self.prop_speed = float(ev['prop_strike_speed'])
        self.border = None if border is None else np.asarray(border, dtype=float)
        self.monitor = EventMonitor(uav_names, self.border, ev)
        rc = params.get('raycast', {})
        self.ray_uav_radius = float(rc.get('uav_radius', 0.0))
        self.ray_max = float(rc.get('max_length', 100.0))
        gparams = dict(params['gripper'], gravity=self.g)
        pts = uav_points(frames, cparams)
        self.uavs = {}
        for name in uav_names:
            u = _Uav()
            u.name, u.gripper, u.mem = name, Gripper(name, frames, gparams), ContactMemory()
            u.kin, u.pos, u.crashed, u.crash = None, None, False, None
            u.points = pts
            u.points_held = [p for p in pts if p[1] != 'face']
            u.reach = max(math.sqrt(x * x + y * y + z * z) for _, _, (x, y, z) in pts) + 0.05
            u.brick_scale = 1.0
            self.uavs[name] = u
        self._reach0 = {n: u.reach for n, u in self.uavs.items()}
        self._own2 = max(self._reach0.values(), default=0.6) ** 2
        self._static_bodies = [self._static_body(b) for b in self.static]
        self._brick_cache = {}
        self.version = 0            # bumped by every step() in which any body moved

    # --- construction from the arena model -------------------------------------------------
    @classmethod
    def from_arena(cls, arena, uav_names, frames, params, rng):
        """Environment of a ``wall_building.arena.Arena``: its static_boxes() (no take-off area),
        uav_bricks() + ugv_bricks(), channels and border."""
        boxes = list(arena.static_boxes()) if hasattr(arena, 'static_boxes') else []
        bricks = []
        for fn in ('uav_bricks', 'ugv_bricks'):
            if hasattr(arena, fn):
                bricks += [BrickInit(b.id, b.colour, b.center, b.heading)
                           for b in getattr(arena, fn)()]
        chans = [_as_channel(c, i) for i, c in enumerate(getattr(arena, 'channels', []))]
        return cls(boxes, bricks, chans, getattr(arena, 'border', None), uav_names, frames, params,
                   rng)

    def place_on_wall(self, bricks):
        """Bricks already in the wall at the start (a restarted trial): [{'id', 'channel',
        'layer', 'along'}] (layer [1, 2], along [m] from the channel start); layer 1 first.
        Raises ValueError naming the brick when one cannot be placed."""
        for w in sorted(bricks, key=lambda w: int(w['layer'])):
            self.field.place_on_wall(w['id'], w['channel'], w['layer'], w['along'])
        self.version += 1

    # --- gripper ---------------------------------------------------------------------------
    def set_magnet(self, uav, on):
        """Switch the magnet of ``uav``; returns (success, message).  Switching off releases a held
        brick in the next step()."""
        u = self.uavs.get(uav)
        if u is None:
            return False, 'unknown UAV %r' % uav
        if u.crashed and on:
            return False, '%s has crashed' % uav
        g = u.gripper
        g.magnet_on = bool(on)
        if on:
            return True, 'magnet on'
        if g.brick is not None:
            return True, 'magnet off, releasing %s' % g.brick.id
        return True, 'magnet off'

    def gripper_state(self, uav):
        return self.uavs[uav].gripper.state()

    def crashed(self, uav):
        return self.uavs[uav].crashed

    # --- per-UAV wrench --------------------------------------------------------------------
    def interact(self, uav, t, state, dt):
        """Interaction of ``uav`` at time t [s] with its true state (types.RigidState)."""
        u = self.uavs[uav]
        g = u.gripper
        b = g.brick
        p = state.position
        px, py, pz = p.tolist() if hasattr(p, 'tolist') else p
        reach, grid = u.reach, self.grid
        zlow = pz - reach
        if zlow > 0.0:
            top = grid.top_at(px, py) if reach <= grid.margin else \
                grid.max_top(px - reach, px + reach, py - reach, py + reach)
            if zlow > top:                                   # far from everything
                if u.mem.anchors:
                    u.mem.anchors = {}
                if b is None:
                    return Interaction()
                kin = Kin(state)
                return self._weight_only(kin, g, b)
        kin = Kin(state)
        if reach <= grid.margin:
            cand = grid.at(px, py)
        else:
            cand = grid.query(px - reach, px + reach, py - reach, py + reach)
        x0, x1, y0, y1, z0, z1 = px - reach, px + reach, py - reach, py + reach, zlow, pz + reach
        boxes = [c for c in cand if c.xmin < x1 and c.xmax > x0 and c.ymin < y1 and c.ymax > y0
                 and c.zmin < z1 and c.zmax > z0]
        pts = u.points if b is None else u.points_held + g.points
        res = self.contacts.wrench(u.mem, kin, pts, boxes, u.brick_scale)
        if res.impacts and not u.crashed and u.crash is None:
            why = crash_reason(res.impacts, self.crash_speed, self.prop_speed)
            if why is not None:
                u.crash = (t, why[0], why[1])
        fx, fy, fz, mx, my, mz = res.fx, res.fy, res.fz, res.mx, res.my, res.mz
        extra = 0.0
        if b is not None:
            w = -b.mass * self.g
            rx, ry, _ = kin.to_world_vec(g.offset)
            fz += w
            mx += ry * w
            my -= rx * w
            extra = b.mass
            bf, bm = res.brick_force, res.brick_torque
            frx, fry, frz = kin.to_world_vec(g.face)           # moment about the face centre
            g.contact_force = bf
            g.contact_moment = (bm[0] - (fry * bf[2] - frz * bf[1]),
                                bm[1] - (frz * bf[0] - frx * bf[2]),
                                bm[2] - (frx * bf[1] - fry * bf[0]))
        tb = kin.to_body_vec((mx, my, mz))
        return Interaction(np.array((fx, fy, fz)), np.array(tb), extra, res.contact)

    def _weight_only(self, kin, g, b):
        w = -b.mass * self.g
        rx, ry, _ = kin.to_world_vec(g.offset)
        g.contact_force = g.contact_moment = (0.0, 0.0, 0.0)
        tb = kin.to_body_vec((ry * w, -rx * w, 0.0))
        return Interaction(np.array((0.0, 0.0, w)), np.array(tb), b.mass, False)

    # --- the world step --------------------------------------------------------------------
    def step(self, t, dt, uav_states):
        """Gripper logic, falling bricks and events after the UAVs integrated; returns the list of
        SimEvents stamped t [s].  uav_states: {name: RigidState}."""
        events = []
        pos = {}
        moved = False
        for name, u in self.uavs.items():
            st = uav_states.get(name)
            if st is None:
                continue
            g = u.gripper
            if g.brick is None and not g.magnet_on and (u.crash is None or u.crashed):
                p = st.position
                u.pos = pos[name] = p.tolist() if hasattr(p, 'tolist') else tuple(p)
                u.kin = None
                continue
            kin = u.kin = Kin(st)
            u.pos = pos[name] = (kin.px, kin.py, kin.pz)
            if u.crash is not None and not u.crashed:
                tc, speed, text = u.crash
                events.append(self._crash(u, t, speed, '', text))
            if g.brick is not None:
                moved = True
                self._held(u, kin, t, dt, events)
            elif g.magnet_on and not u.crashed:
                fx, fy, fz = kin.to_world(g.face)
                brick, hall = g.find_attach(kin, self.grid.at(fx, fy))
                if brick is not None:
                    moved = True
                    self._attach(u, brick, hall, kin, t, events)
        fallen = self.field.step(t, dt)
        if fallen or self.field.falling:
            moved = True
            events += fallen
        mon, collided = self.monitor.step(t, pos, {n for n, u in self.uavs.items() if u.crashed})
        events += mon
        for a, b, d in collided:
            for n, o in ((a, b), (b, a)):
                u = self.uavs[n]
                if not u.crashed:
                    events.append(self._crash(u, t, d, o,
                                              'collision with %s (%.2f m apart)' % (o, d)))
                    if u.gripper.brick is not None and u.kin is not None:
                        self._held(u, u.kin, t, dt, events)
        if moved:
            self.version += 1
        return events

    def _crash(self, u, t, value, other, text):
        u.crashed, u.crash = True, (t, value, text)
        u.gripper.magnet_on = False
        return SimEvent(t, 'CRASH', u.name, other, float(value), text)

    def _attach(self, u, brick, hall, kin, t, events):
        g = u.gripper
        g.attach(brick, hall, kin)
        self.field.take(brick, u.name)
        c, rot = g.brick_pose(kin)
        brick.rot = rot
        brick.set_pose(c, G.yaw_of(rot))
        local, n_bottom = brick_points(brick.length, brick.width, brick.height, self.brick_spacing)
        cy, sy = math.cos(g.rel_yaw), math.sin(g.rel_yaw)
        ox, oy, oz = g.offset
        g.points = [(('brick', i), 'brick', (ox + cy * x - sy * y, oy + sy * x + cy * y, oz + z))
                    for i, (x, y, z) in enumerate(local)]
        u.brick_scale = 4.0 / n_bottom
        u.reach = max(self._reach0[u.name],
                      max(math.sqrt(x * x + y * y + z * z) for _, _, (x, y, z) in g.points) + 0.05)
        off = g.grasp_offset_from_com()
        events.append(SimEvent(t, 'BRICK_ATTACHED', u.name, brick.id, off,
                               'grasped %.3f m from its centre of mass, hall %s'
                               % (off, ''.join('1' if h else '0' for h in hall))))

    def _held(self, u, kin, t, dt, events):
        g = u.gripper
        b = g.brick
        c, rot = g.brick_pose(kin)
        if not g.magnet_on or u.crashed:
            kind, why = ('BRICK_DROPPED', 'UAV crashed') if u.crashed else ('BRICK_RELEASED',
                                                                         'magnet off')
            self._let_go(u, kin, c, rot)
            events.append(SimEvent(t, kind, u.name, b.id, c[2],
                                   '%s at (%.2f, %.2f, %.2f)' % (why, c[0], c[1], c[2])))
            return
        b.rot = rot
        b.set_pose(c, G.yaw_of(rot))
        util = g.utilisation(kin, dt)
        lam = g.drop_hazard(util)
        if lam * dt > 1e-12 and self.rng.random() < 1.0 - math.exp(-lam * dt):
            self._let_go(u, kin, c, rot)
            events.append(SimEvent(t, 'BRICK_DROPPED', u.name, b.id, util,
                                   'detached in flight (magnet utilisation %.2f, grasped %.3f m '
                                   'off centre)' % (util, math.hypot(g.offset[0], g.offset[1]))))

    def _let_go(self, u, kin, c, rot):
        g = u.gripper
        b = g.detach()
        u.reach, u.brick_scale = self._reach0[u.name], 1.0
        rx, ry, rz = c[0] - kin.px, c[1] - kin.py, c[2] - kin.pz
        vx = kin.vx + kin.wy * rz - kin.wz * ry
        vy = kin.vy + kin.wz * rx - kin.wx * rz
        vz = kin.vz + kin.wx * ry - kin.wy * rx
        b.set_pose(c, G.yaw_of(rot))
        self.field.release(b, vx, vy, vz)

    # --- sensing ---------------------------------------------------------------------------
    def raycast(self, origin, direction, max_range):
        """Distance [m] from origin (3,) along direction (3,) (normalised here) to the first hit
        of the ground, a static box, a brick (also carried and falling ones) or another UAV's
        sphere (``raycast.uav_radius``; a UAV whose origin is within its own reach, ~0.6 m, of the
        ray's origin carries the sensor and is skipped); inf if none within max_range [m]."""
        ox, oy, oz = float(origin[0]), float(origin[1]), float(origin[2])
        dx, dy, dz = float(direction[0]), float(direction[1]), float(direction[2])
        n = math.sqrt(dx * dx + dy * dy + dz * dz)
        if n == 0.0:
            return math.inf
        dx, dy, dz = dx / n, dy / n, dz / n
        best = G.ray_ground(oz, dz, max_range)
        length = min(best, max_range, self.ray_max)
        ex, ey, ez = ox + dx * length, oy + dy * length, oz + dz * length
        x0, x1 = (ox, ex) if ex >= ox else (ex, ox)
        y0, y1 = (oy, ey) if ey >= oy else (ey, oy)
        z0, z1 = (oz, ez) if ez >= oz else (ez, oz)
        ray_box = G.ray_box
        for box in self.grid.along_ray(ox, oy, dx, dy, length):
            if (box.xmin > x1 or box.xmax < x0 or box.ymin > y1 or box.ymax < y0
                    or box.zmin > z1 or box.zmax < z0):
                continue
            d = ray_box(box, ox, oy, oz, dx, dy, dz, best)
            if d < best:
                best = d
        for b in self.field.falling:
            d = ray_box(b.box, ox, oy, oz, dx, dy, dz, best)
            if d < best:
                best = d
        r = self.ray_uav_radius
        for u in self.uavs.values():
            b = u.gripper.brick
            if b is not None and b.rot is not None:
                rot = b.rot
                axes = ((rot[0][0], rot[1][0], rot[2][0]), (rot[0][1], rot[1][1], rot[2][1]),
                        (rot[0][2], rot[1][2], rot[2][2]))
                d = G.ray_obb(b.box.center, axes, (b.box.hx, b.box.hy, b.box.hz),
                              ox, oy, oz, dx, dy, dz, best)
                if d < best:
                    best = d
            if r > 0.0 and u.pos is not None:
                p = u.pos
                ex, ey, ez = ox - p[0], oy - p[1], oz - p[2]
                if ex * ex + ey * ey + ez * ez < self._own2:
                    continue                  # the sensor is mounted on this UAV
                d = G.ray_sphere(p[0], p[1], p[2], r, ox, oy, oz, dx, dy, dz, best)
                if d < best:
                    best = d
        return best if best <= max_range else math.inf

    # --- ground truth ----------------------------------------------------------------------
    def bodies(self, include_uavs=False):
        """Every static box and brick as dict(name, type, state, center, rotation (x, y, z, w),
        size, attached_to) with msg/Body.msg TYPE_/STATE_ names.  The dicts are cached: do not
        modify them.  include_uavs adds a 'UAV' body (state FLYING or CRASHED) per UAV seen."""
        out = list(self._static_bodies)
        cache = self._brick_cache
        for b in self.field.bricks:
            hit = cache.get(b.id)
            if hit is None or hit[0] != b.version:
                hit = (b.version, _brick_body(b))
                cache[b.id] = hit
            out.append(hit[1])
        if include_uavs:
            for u in self.uavs.values():
                if u.pos is not None:
                    out.append({'name': u.name, 'type': 'UAV',
                                'state': 'CRASHED' if u.crashed else 'FLYING',
                                'center': tuple(u.pos), 'rotation': (0.0, 0.0, 0.0, 1.0),
                                'size': (0.65, 0.65, 0.42), 'attached_to': ''})
        return out

    def brick_poses(self):
        """[(id, colour, center (x, y, z) [m], heading [rad], state)] of every brick; state one of
        RESTING, FALLING, ATTACHED, ON_WALL."""
        return [(b.id, b.colour, b.box.center, b.box.heading, b.state) for b in self.field.bricks]

    def brick(self, brick_id):
        """The bricks.Brick of an id (ground truth; channel/layer/along once ON_WALL)."""
        return self.field.by_id[brick_id]

    @staticmethod
    def _static_body(b):
        q = G.quat_from_yaw(b.heading)
        if b.rolled:
            hr, (qx, qy, qz, qw) = 0.5 * b.roll, q
            cr, sr = math.cos(hr), math.sin(hr)
            q = (qw * sr + qx * cr, qy * cr + qz * sr, qz * cr - qy * sr, qw * cr - qx * sr)
        return {'name': b.name, 'type': KIND_TYPE.get(b.kind, b.kind.upper()), 'state': 'STATIC',
                'center': b.center, 'rotation': q, 'size': b.size, 'attached_to': ''}


def _brick_body(b):
    state = 'ATTACHED' if b.state == ATTACHED else ('FALLING' if b.state == FALLING else 'RESTING')
    q = G.quat_from_matrix(b.rot) if b.state == ATTACHED and b.rot is not None \
        else G.quat_from_yaw(b.box.heading)
    return {'name': b.id, 'type': 'BRICK_' + b.colour, 'state': state, 'center': b.box.center,
            'rotation': q, 'size': b.box.size, 'attached_to': b.attached_to}


def _as_box(b):
    if isinstance(b, G.Box):
        return b
    colour = getattr(b, 'colour_name', None) or getattr(b, 'colour', '')
    return G.Box(b.name, b.kind, tuple(b.center), float(b.heading), tuple(b.size), colour,
                 roll=float(getattr(b, 'roll', 0.0) or 0.0))


def _as_channel(c, i):
    if isinstance(c, ChannelGeom):
        return c
    try:
        from ..arena import constants as K
        d = (K.CHANNEL_LENGTH, K.WALL_HEIGHT, K.CHANNEL_FLOOR_WIDTH, K.CHANNEL_MOUTH_WIDTH,
             K.CHANNEL_WING_HEIGHT)
    except ImportError:                                       # pragma: no cover
        d = (4.0, 1.7, 0.24, 0.39, 0.10)
    return ChannelGeom(getattr(c, 'index', i), tuple(c.center)[:2], float(c.heading),
                       float(getattr(c, 'length', d[0])), float(getattr(c, 'floor_z', d[1])),
                       float(getattr(c, 'floor_width', d[2])),
                       float(getattr(c, 'mouth_width', d[3])),
                       float(getattr(c, 'wing_height', d[4])))
