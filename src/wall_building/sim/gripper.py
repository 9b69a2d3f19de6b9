"""The magnet gripper of one UAV: two YJ-40/20 electromagnets with Hall sensors (ROS-free).

Frames: body = ``uavN/fcu`` (FLU), world = ``world``; SI units.  The magnet face is at
``frames.gripper.xyz`` in the body frame (uncompressed spring), the two magnets side by side along
body x at +-(magnet_size[0] - magnet_diameter) / 2 (config/uav_frames.yaml).

Attach rule: with the magnet on, a brick attaches when the centre of at least one magnet lies
over one of its plates (plate rectangle grown by ``plate_margin``) with its face within
[-(spring_travel + 0.01), attach_gap] m of the plate top (touching it, up to a fully compressed
spring).  The plate is then pulled flush against the face, and Hall sensor i is true for each
magnet i whose centre lies over a plate (and stays so while the brick is held).  A grasp off the
plate (e.g. 0.2 m beyond its end) or with the magnet off never attaches.  ON_WALL bricks cannot be
grasped unless ``grasp_from_wall``.  The two Hall sensors are false whenever nothing is held.

The brick then hangs rigidly at the pose it was grasped at, flush against the face: its centre at
``offset`` (body frame, lateral offset as grasped), its length axis at ``rel_yaw`` in the body xy
plane.  Its mass is ``Interaction.extra_mass`` and its weight acts at its centre of mass, so an
off-centre grasp tilts the UAV.

In-flight drop (paper Sec. 8: long bricks detach more often, "pendulum effect"): the magnet force
F_m and moment M_m (about the face centre) needed to hold the brick follow from its acceleration
(the UAV's, filtered with ``hazard_filter_tau``), gravity, the rotational load I alpha of the brick
about the face and the contact forces the surfaces put on it.  With capacity
F_cap = n_hall * holding_force * holding_efficiency and M_cap = F_cap * peel_arm, the
utilisation is u = max(pull, 0) / F_cap + |M_m horizontal| / M_cap and the brick drops with hazard
rate lambda = drop_rate_at_capacity * u ** drop_exponent [1/s] (seeded Bernoulli per step).

The hazard is an *in-flight* one (its source, paper Sec. 8, is the pendulum effect of a carried
brick; it is calibrated to Table 2, where no RED/GREEN brick was lost in flight): it is zero while a
surface carries part of the held brick's weight (an upward contact force on it: the brick still
rests on the ground, the stack or the wall under the face).  A brick supported there cannot fall,
and the load the rigid hold computes there is an artefact: the plate is pulled flush against the
face at the attach, so a UAV tilted by 0.03 rad presses one end of a GREEN brick 9 mm into the
ground, and the ground's reaction at that end (0.3 m from the face) reads as a peeling moment of
several N m (u > 1).  Before this rule the simulator "dropped" such bricks at the grasp and the
attach rule grasped them again within 10-50 ms: every one of the 13 "in-flight drops" of the
654 s ROS trial seed 31 (10 of them GREEN) was such a detach-reattach at z = 0.10 m during the
magnet descent, none happened in flight (issue 7, docs/trial.md "In-flight drops").
"""
import math

from .bricks import PLATE_THICKNESS as PLATE_T
from .types import GripperState


class Gripper:
    """Magnet state, the held brick and its grasp offset for one UAV (``uav`` name)."""

    def __init__(self, uav, frames, params):
        self.uav = uav
        g = frames.get('frames', {}).get('gripper', {}).get('xyz', (0.0, 0.0, -0.32))
        gp = frames.get('gripper', {})
        self.face = (float(g[0]), float(g[1]), float(g[2]))
        self.travel = float(gp.get('spring_travel', 0.05))
        size = gp.get('magnet_size', (0.10, 0.06))
        dia = float(params.get('magnet_diameter', 0.04))
        dx = 0.5 * (float(size[0]) - dia)
        self.magnets = ((self.face[0] + dx, self.face[1], self.face[2]),
                        (self.face[0] - dx, self.face[1], self.face[2]))
        self.plate_margin = float(params['plate_margin'])
        self.attach_gap = float(params['attach_gap'])
        self.from_wall = bool(params.get('grasp_from_wall', False))
        self.f_hold = float(params['holding_force']) * float(params['holding_efficiency'])
        self.peel_arm = float(params['peel_arm'])
        self.rate1 = float(params['drop_rate_at_capacity'])
        self.expo = float(params['drop_exponent'])
        self.tau = float(params['hazard_filter_tau'])
        self.g = float(params.get('gravity', 9.81))
        self.magnet_on = False
        self.brick = None
        self.hall = (False, False)
        self.offset = (0.0, 0.0, 0.0)
        self.rel_yaw = 0.0
        self.points = []                        # contact points of the held brick (body frame)
        self.contact_force = (0.0, 0.0, 0.0)    # world [N] surfaces -> held brick (last interact)
        self.contact_moment = (0.0, 0.0, 0.0)   # world [N m] of it about the face centre
        self._prev = None                       # (v world, omega body) of the previous step
        self._acc = (0.0, 0.0, 0.0)
        self._alpha = (0.0, 0.0, 0.0)
        self.last_utilisation = 0.0

    def state(self):
        return GripperState(self.magnet_on, self.hall, self.brick is not None,
                            self.brick.id if self.brick is not None else None)

    # --- attach ----------------------------------------------------------------------------
    def find_attach(self, kin, candidates):
        """(brick, hall) the magnets engage now, or (None, (False, False)).

        kin: environment.Kin of the UAV; candidates: boxes near the face (broad phase)."""
        mags = [kin.to_world(m) for m in self.magnets]
        lo, hi = -(self.travel + 0.01), self.attach_gap
        fx, fy, fz = kin.to_world(self.face)
        best, best_hall, best_n = None, (False, False), 0
        for box in candidates:
            b = box.owner
            if (b is None or fx < box.xmin - 0.1 or fx > box.xmax + 0.1 or fy < box.ymin - 0.1
                    or fy > box.ymax + 0.1 or fz > box.zmax + 0.1 or fz < box.zmax - 0.1):
                continue
            if not (b.state == 'RESTING' or (b.state == 'ON_WALL' and self.from_wall)):
                continue
            top = box.zmax + PLATE_T
            hall, touch = [], False
            for (mx, my, mz) in mags:
                lx, ly, _ = box.to_local(mx, my, mz)
                over = b.plate_at(lx, ly, self.plate_margin) >= 0
                hall.append(over)
                touch = touch or (over and lo <= mz - top <= hi)
            n = hall[0] + hall[1]
            if touch and n > best_n:          # the plate is pulled flush against both magnets
                best, best_hall, best_n = b, (hall[0], hall[1]), n
        return best, best_hall

    def attach(self, brick, hall, kin):
        """Hold ``brick`` at its current offset from the face (flush against it)."""
        box = brick.box
        d = (box.cx - kin.px, box.cy - kin.py, box.cz - kin.pz)
        db = kin.to_body_vec(d)
        self.offset = (db[0], db[1], self.face[2] - PLATE_T - 0.5 * brick.height)
        ax = kin.to_body_vec((box.c, box.s, 0.0))
        self.rel_yaw = math.atan2(ax[1], ax[0])
        self.brick, self.hall = brick, hall
        self._prev = None
        self._acc = self._alpha = (0.0, 0.0, 0.0)

    def detach(self):
        b = self.brick
        self.brick, self.hall, self.points = None, (False, False), []
        self.contact_force = self.contact_moment = (0.0, 0.0, 0.0)
        return b

    def grasp_offset_from_com(self):
        """Horizontal distance [m] between the face centre and the held brick's centre of mass."""
        return math.hypot(self.offset[0] - self.face[0], self.offset[1] - self.face[1])

    # --- the held brick's pose -------------------------------------------------------------
    def brick_pose(self, kin):
        """(centre world (x, y, z) [m], rotation body->world of the brick, 3x3 nested lists)."""
        c = kin.to_world(self.offset)
        cy, sy = math.cos(self.rel_yaw), math.sin(self.rel_yaw)
        r = kin.r
        rot = [[r[0] * cy + r[1] * sy, -r[0] * sy + r[1] * cy, r[2]],
               [r[3] * cy + r[4] * sy, -r[3] * sy + r[4] * cy, r[5]],
               [r[6] * cy + r[7] * sy, -r[6] * sy + r[7] * cy, r[8]]]
        return c, rot

    # --- drop hazard -----------------------------------------------------------------------
    def utilisation(self, kin, dt):
        """Update the filtered accelerations from kin and return the magnet utilisation u [-]."""
        b = self.brick
        v, w = (kin.vx, kin.vy, kin.vz), kin.wb
        if self._prev is not None and dt > 0.0:
            k = dt / (self.tau + dt)
            pv, pw = self._prev
            self._acc = tuple(a + k * ((vi - pi) / dt - a) for a, vi, pi in zip(self._acc, v, pv))
            self._alpha = tuple(a + k * ((wi - pi) / dt - a)
                                for a, wi, pi in zip(self._alpha, w, pw))
        self._prev = (v, w)
        m = b.mass
        ax, ay, az = self._acc
        fc = self.contact_force
        fm = (m * ax - fc[0], m * ay - fc[1], m * (az + self.g) - fc[2])     # magnet -> brick
        fmb = kin.to_body_vec(fm)
        pull = fmb[2]
        # lever face centre -> brick CoM, body frame; moment the magnet supplies about the face
        rx, ry, rz = (self.offset[0] - self.face[0], self.offset[1] - self.face[1],
                      self.offset[2] - self.face[2])
        load = (m * ax, m * ay, m * (az + self.g))
        lb = kin.to_body_vec(load)
        mcb = kin.to_body_vec(self.contact_moment)
        mx = ry * lb[2] - rz * lb[1] - mcb[0]
        my = rz * lb[0] - rx * lb[2] - mcb[1]
        al = self._alpha
        ux, uy = math.cos(self.rel_yaw), math.sin(self.rel_yaw)
        dot = al[0] * ux + al[1] * uy
        perp = math.hypot(al[0] - dot * ux, al[1] - dot * uy)
        m_rot = m * (b.length ** 2 / 12.0 + rx * rx + ry * ry) * perp
        n = (1 if self.hall[0] else 0) + (1 if self.hall[1] else 0)
        f_cap = max(n, 1) * self.f_hold
        u = max(pull, 0.0) / f_cap + (math.hypot(mx, my) + m_rot) / (f_cap * self.peel_arm)
        self.last_utilisation = u
        return u

    def supported(self):
        """True while a surface pushes the held brick up (world z of the last contact force > 0):
        it rests on the ground, the stack or the wall, it is not in flight."""
        return self.contact_force[2] > 0.0

    def drop_hazard(self, u):
        """In-flight drop hazard rate [1/s] at utilisation u: 0 while the brick is supported."""
        if u <= 0.0 or self.supported():
            return 0.0
        return self.rate1 * u ** self.expo

