"""Test helper (not shipped): a MissionPort on the ROS-free simulator World as the plant.

The detector is replaced by a model of its output built from ground truth plus noise at the
detector's accuracy (issue 4 acceptance, src/vision bench ``bench_detect.py``: median position
error <= 0.03 m at 2.0 and 0.8 m, heading <= 0.05 rad; place spot <= 0.05 m along the channel):
a per-axis sigma of 0.025 m gives a median 2-D error of 0.029 m (Rayleigh median 1.18 sigma), the
paper's measured spread (Sec. 8.2: 0.029 / 0.077 m, 0.077 rad) is of the same order.

* GRASP mode: the tracked brick of the wanted colour (the closest RESTING one to the UAV at the
  first detection, then the same brick, like the detector's tracker) while it is within the
  fish-eye's view (horizontal distance < 1.5 x height above it + 0.5 m); its position in the GPS
  frame (truth + the GPS error of the UAV: the detector places it with the GPS pose) and the UAV
  pose in its frame (eq. 6-7, z above the brick centre) fed to the BRICK estimator at 20 Hz.
* PLACE mode: the free wall of the channel layer begins after its ON_WALL bricks (or at the
  channel's start end).  When that border and the spot are in the depth camera's view along the
  channel (from 0.23 m forward of the body, 0.744 x its height above the wall forward and 1.226 x
  backward: the 87 deg axis tilted 7.1 deg toward the body, uav_frames.yaml; mission.yaml
  check_view_tan_*) the spot is the
  carried brick's centre next to it; when the free wall extends beyond the view's left edge, the leftmost visible point
  (incomplete: move left); nothing when no free wall is in view.
``optflow`` (default true): the optic-flow estimator's position is offered (MissionPort.
optflow_position).
Faults for tests: ``magnet_failures`` (the first N magnet-on commands do nothing), ``blind(port)``
(no detections while true), ``drop(port)`` (the brick is let go once when true), ``battery``,
``flip_left`` (share of place detections measured from the channel's end, heading reversed: the
detector's left/right ambiguity when the channel lies across the camera's x axis),
``spot_lateral_bias`` [m] (place spots shifted across the channel: the brick lands on its edge),
``close_heading_flip`` [m] (below this height above the brick centre the brick heading is off by
pi/2, on either side at random per frame, and eq. 6 keeps no axis: the real detector's plate
heading at close range, ROS trial seed 31), ``right_is_front`` (as the real detector was seen to do with this D435 mount: its image right is
the UAV's front, so the free wall is measured from the channel's end while the UAV faces the
channel's start), ``right_is_back`` (the opposite mount: measured from the end while the UAV faces
it), ``occlusion`` (the place detector as the ROS trials showed it while a brick is carried: the
wall under the body up to HIDDEN_AHEAD ahead of it is unseen, and unseen is taken for free
(place.strict_unseen false): complete spots only while the row's end is in view ahead of the body,
else spots short of the row's end, incomplete; the free wall beyond the view is taken for free),
``low_spot_creep`` ((lo, hi) [m] or None: complete place spots seen with a brick carried below
the alignment height lie uniform(lo, hi) beyond the right one along the channel: the ROS full trial
seed 31, session 6, uav3 on the empty channel 2, DESCEND: 0.18-0.60 m for a 0.20 m slot centre),
``out_of_view`` (no place detection with the body more than OUT_OF_VIEW x the camera's height
above the wall across the channel), ``edge_view`` (the wall is at the image's edge when the body is more than EDGE_VIEW x the camera's
height above it across the channel: incomplete spots on the wall's axis only),
``spot_outliers`` (share of complete place spots 0.2-0.7 m beyond the right one along the channel:
the free stretch's start misread, ROS trial seed 31, uav3 at 600-608 s: 8 of 40),
``start_when_full`` (no free wall in view but the channel's start: an incomplete spot there with
``free`` False, the wall's leftmost visible point, as the detector nodelet publishes it),
``aside_creep`` [m] (complete place spots seen with the body more than ASIDE across the channel lie
this much too far along it).
"""
import math

import numpy as np

from wall_building.arena import constants as K
from wall_building.mission.port import (DET_GRASP, DET_OFF, DET_PLACE, BrickSeen, Gripper,
                                        Health, MissionPort, Odom, PlaceSpot, UavStatus)
from wall_building.mission.params import load_mission_params
from wall_building.planning.task_split import map_from_arena
from wall_building.sim.world import World

COLOURS = {1: 'RED', 2: 'GREEN', 3: 'BLUE', 4: 'ORANGE'}
SIGMA_POS = 0.025       # [m] per axis (see the module docstring)
SIGMA_HEADING = 0.04    # [rad]
DETECT_PERIOD = 0.05    # [s] 20 Hz (the fish-eye rate, config/cameras.yaml)
SPOT_GAP = 0.05         # [m] the spot after its left neighbour (detection.yaml place.end_gap)
_PP = load_mission_params().place
VIEW_FORWARD = _PP.check_view_tan_forward     # [-] the depth view along body x (mission.yaml)
VIEW_BACKWARD = _PP.check_view_tan_backward
HIDDEN_BELOW = 1.1      # [m] body above the layer surface below which a carried brick hides the
                        # wall from the depth camera (gtest: wrong spots from 1.1 m down)
LOW_SPOTS_BELOW = 1.3   # [m] ``low_spot_creep`` (below mission.yaml place.spot_min_height): body above the layer surface below which (the
                        # alignment height is 1.5 m, mission.yaml) the spots are the low ones
EDGE_VIEW = 0.2         # [m/m] ``edge_view``: the body this far across the channel per metre of the
                        # camera's height above the wall puts the wall at the image's edge (ROS trial
                        # seed 31, session 7: 0.4 m off at 1.3 m, only incomplete spots; complete at
                        # <= 0.15 m; the 58 deg axis across the channel, the camera 0.23 m to the right)
ASIDE = 0.2             # [m] ``aside_creep``: complete place spots seen with the body farther than this
                        # across the channel lie ``aside_creep`` [m] too far along it (full trial seed 4,
                        # session 13, replayed: 0.28 m aside, 0.29 m too far)
OUT_OF_VIEW = 0.55      # [m/m] ``out_of_view``: the body this far across the channel per metre of the
                        # camera's height above the wall puts the wall outside the depth image (the
                        # D435's 58 deg axis across the channel: tan 29 deg = 0.55; full trial seed 1,
                        # session 11: 0.5-1.1 m off at 1.4 m with a BLUE brick, no place detection)
HIDDEN_AHEAD = 0.2      # [m] ``occlusion``: the carried brick's and the front leg's shadows hide the
                        # wall from behind the view to this far ahead of the body (ROS trial seed 31,
                        # uav3 600-608 s: complete spots with the row's end 0.2-0.25 m ahead of the
                        # body, short incomplete ones with it 0.1 m behind)


def wrap(a):
    return math.remainder(a, 2 * math.pi)


class SimPort(MissionPort):
    def __init__(self, arena, name='uav1', seed=1, names=None, given_map=True, stop=None,
                 time_limit=600.0, world=None):
        names = names or [name]
        self.arena = arena
        self.world = world or World(arena, names, seed=seed)
        self.name = name
        self.uav = self.world.uavs[name]
        self.env = self.world.env
        self.rng = np.random.default_rng(seed + 1000)
        self.map = map_from_arena(arena) if given_map else None
        self.stop, self.time_limit = stop, time_limit
        self.mode = (DET_OFF, 0, 0, 1, 0)
        self.mode_heading = None
        self.detector_requests = []   # [(t, mode tuple, heading)]
        self.tracked = None           # brick id
        self.eta = None               # eq. 6 memory
        self._brick = self._spot = None
        self._t_det = -math.inf
        self.magnet_failures = 0
        self.blind = None
        self.drop = None
        self.battery = None
        self.flip_left = 0.0
        self.spot_lateral_bias = 0.0
        self.right_is_front = False
        self.right_is_back = False
        self.close_heading_flip = 0.0
        self.occlusion = False
        self.optflow = True
        self.spot_outliers = 0.0
        self.low_spot_creep = None
        self.edge_view = False
        self.out_of_view = False
        self.start_when_full = False
        self.aside_creep = 0.0
        self.released_centres = {}
        self.published = []
        self.commands = []
        self.magnet_calls = 0
        self.peers = {}

    # --- time ---------------------------------------------------------------------------------
    def now(self):
        return self.world.t

    def sleep(self, dt):
        w = self.world
        end = w.t + dt
        while w.t < end - 1e-9:
            w.step()
            if w.t - self._t_det >= DETECT_PERIOD - 1e-9:
                self._t_det = w.t
                self._detect()
            if self.drop is not None and self.drop(self):
                self.env.set_magnet(self.name, False)
                self.drop = None

    def shutdown_requested(self):
        return self.world.t > self.time_limit or (self.stop is not None and self.stop(self))

    # --- reads --------------------------------------------------------------------------------
    def odometry(self):
        e = self.uav.estimate()
        return Odom(tuple(e['position'].tolist()), tuple(e['velocity'].tolist()), e['heading'],
                    e['frame'], self.world.t)

    def optflow_position(self):
        if not self.optflow:
            return None
        return tuple(self.uav.estimate_of('OPTFLOW')['position'].tolist()), self.world.t

    def uav_status(self):
        d = self.uav.diagnostics()
        return UavStatus(d['state'], d['flying_normally'], d['has_goal'], d['active_estimator'])

    def gripper(self):
        g = self.env.gripper_state(self.name)
        return Gripper(g.magnet_on, tuple(g.hall), g.gripping)

    def mass(self):
        return self.uav.mass_estimate(), self.uav.nominal_mass

    def tilt_error(self):
        return float(self.uav.control_error()[1])

    def brick(self):
        return self._brick

    def place_spot(self):
        return self._spot

    def health(self):
        v = self.uav.battery_voltage() if self.battery is None else self.battery
        return Health(0.0, 0.0, 0.0, True, v)

    def arena_map(self):
        return self.map

    def arena_border(self):
        return np.asarray(self.arena.border, float)

    def team(self):
        return dict(self.peers)

    # --- commands -----------------------------------------------------------------------------
    def _cmd(self, what, result):
        self.commands.append((self.world.t, what, result[0]))
        return result

    def takeoff(self):
        return self._cmd('takeoff', self.uav.takeoff())

    def goto(self, position, heading):
        return self._cmd('goto', self.uav.goto(np.asarray(position, float), heading))

    def trajectory(self, dt, points):
        return self._cmd('trajectory', self.uav.set_trajectory(dt, points))

    def hover(self):
        return self._cmd('hover', self.uav.hover())

    def land_home(self):
        return self._cmd('land_home', self.uav.land_home())

    def eland(self):
        return self._cmd('eland', self.uav.eland())

    def set_magnet(self, on):
        bid = self.env.gripper_state(self.name).brick_id
        if not on and bid:
            # where the held brick's centre was let go (ground truth, for the tests)
            self.released_centres[bid] = tuple(float(v) for v in self.env.brick(bid).box.center)
        if on:
            self.magnet_calls += 1
            if self.magnet_calls <= self.magnet_failures:
                return self._cmd('magnet_on_failed', (True, 'magnet on (faulty: nothing happens)'))
        return self._cmd('magnet', self.env.set_magnet(self.name, on))

    def set_estimator(self, name):
        return self._cmd('estimator ' + name, self.uav.change_estimator(name))

    def set_constraints(self, name):
        return self._cmd('constraints', self.uav.set_constraints(name))

    def set_detector(self, mode, colour=0, channel=0, layer=1, carried=0, heading=None):
        self.mode = (mode, colour, channel, layer, carried)
        self.mode_heading = heading
        self.detector_requests.append((self.world.t, self.mode, heading))
        self.tracked, self.eta, self._brick, self._spot = None, None, None, None
        return True, 'mode %d' % mode

    def publish(self, status, target, plan_progress, predicted):
        self.published.append((self.world.t, status.path, target))
        del self.published[:-1000]

    # --- the detector model -------------------------------------------------------------------
    def _detect(self):
        mode = self.mode[0]
        if mode == DET_OFF or (self.blind is not None and self.blind(self)):
            return
        if mode == DET_GRASP:
            self._detect_brick()
        elif mode == DET_PLACE:
            self._detect_place()

    def _gps_offset(self):
        p, _, h = self.uav.est.pose('GPS')
        tr = self.uav.truth
        R = tr.rotation
        return np.asarray(p) - tr.position, wrap(h - math.atan2(R[1, 0], R[0, 0]))

    def _detect_brick(self):
        colour = COLOURS.get(self.mode[1])
        tr = self.uav.truth
        up = tr.position
        best = None
        for bid, c, centre, heading, state in self.env.brick_poses():
            if c != colour or state != 'RESTING':
                continue
            d = math.hypot(centre[0] - up[0], centre[1] - up[1])
            if d > 1.5 * max(0.0, up[2] - centre[2]) + 0.5:
                continue
            if self.tracked is not None:
                if bid == self.tracked:
                    best = (d, bid, centre, heading)
                continue
            if best is None or d < best[0]:
                best = (d, bid, centre, heading)
        if best is None:
            return
        _, bid, centre, heading = best
        self.tracked = bid
        t = self.world.t
        off, hoff = self._gps_offset()
        n = self.rng.normal(0.0, SIGMA_POS, 3)
        hn = heading + self.rng.normal(0.0, SIGMA_HEADING)
        flip = up[2] - centre[2] < self.close_heading_flip
        if flip:
            hn += math.pi / 2 * (1.0 if self.rng.random() < 0.5 else -1.0)
            self.eta = None
        pos = np.asarray(centre) + off + n
        self._brick = BrickSeen(tuple(pos.tolist()), wrap(hn + hoff), t)
        # eq. 6: keep the brick frame's axis choice across frames
        eta = wrap(hn)
        if self.eta is not None and abs(wrap(self.eta - eta)) > abs(wrap(self.eta - eta - math.pi)):
            eta = wrap(eta + math.pi)
        self.eta = eta
        c, s = math.cos(eta), math.sin(eta)
        d = up - np.asarray(centre) + self.rng.normal(0.0, SIGMA_POS, 3) * 0.4
        rel = (c * d[0] + s * d[1], -s * d[0] + c * d[1], d[2])
        R = tr.rotation
        self.uav.feed_brick_measurement(t, rel, wrap(math.atan2(R[1, 0], R[0, 0]) - eta))

    def _detect_place(self):
        _, _, ch_i, layer, carried = self.mode
        ch = self.env.channels[ch_i]
        tr = self.uav.truth
        up = tr.position
        a_uav = ch.local(up[0], up[1])[0] + ch.half          # [m] from the channel's start end
        # the depth camera's view along the channel (uav_frames.yaml rgbd): 0.23 m forward of the
        # body, 0.08 m below it, its 87 deg axis along body x tilted 7.1 deg back toward the body
        R = tr.rotation
        fwd = math.cos(math.atan2(R[1, 0], R[0, 0]) - ch.heading) >= 0.0
        hc = max(0.0, up[2] - 0.08 - ch.floor_z)
        cam = a_uav + (0.23 if fwd else -0.23)
        view_lo, view_hi = (cam - VIEW_BACKWARD * hc, cam + VIEW_FORWARD * hc) if fwd else \
            (cam - VIEW_FORWARD * hc, cam + VIEW_BACKWARD * hc)
        free = max([o.along + 0.5 * o.length for o in ch.layers[layer]] + [self._lying_on(ch)],
                   default=0.0)
        length = K.BRICK_TYPES[COLOURS[carried]].length if carried in COLOURS else 0.3
        surface = ch.floor_z + K.BRICK_HEIGHT * (layer - 1)
        if self.low_spot_creep and self.env.gripper_state(self.name).brick_id and \
                HIDDEN_BELOW < up[2] - surface < LOW_SPOTS_BELOW and free + length <= ch.length:
            # the ROS detector seen from below the alignment height with the row's start under the
            # carried brick: complete spots too far along the channel
            a = free + 0.5 * length + SPOT_GAP + self.rng.uniform(*self.low_spot_creep)
            off, _ = self._gps_offset()
            x, y = ch.point(a - ch.half, self.rng.normal(0.0, 0.5 * SIGMA_POS))
            self._spot = PlaceSpot((x + off[0], y + off[1], surface), ch.heading, True, self.world.t)
            return
        lat_uav = ch.local(up[0], up[1])[1]
        if self.out_of_view and abs(lat_uav) > OUT_OF_VIEW * hc:
            self._spot = None                  # the wall beside the image across the channel
            return
        if self.edge_view and abs(lat_uav) > EDGE_VIEW * hc and free + length <= ch.length:
            # the wall at the image's edge across the channel (its 58 deg axis): the strip's
            # cross-section is cut, the spot incomplete (ROS trial seed 31, session 7)
            off, _ = self._gps_offset()
            x, y = ch.point(max(0.5 * length, free) - ch.half, self.rng.normal(0.0, SIGMA_POS))
            self._spot = PlaceSpot((x + off[0], y + off[1], surface), ch.heading, False, self.world.t)
            return
        if self.occlusion and self.env.gripper_state(self.name).brick_id:
            self._detect_place_occluded(ch, layer, free, length, a_uav, fwd, view_lo, view_hi)
            return
        if free + length > ch.length + 0.02 or free > view_hi:
            # no free wall of the layer in view (beyond the view it is taken for free, as the
            # detector does with place.strict_unseen false)
            self._spot = None
            if self.start_when_full and view_lo <= 0.0 <= view_hi:
                off, _ = self._gps_offset()
                x, y = ch.point(-ch.half, self.rng.normal(0.0, 0.5 * SIGMA_POS))
                self._spot = PlaceSpot((x + off[0], y + off[1], ch.floor_z + K.BRICK_HEIGHT * (layer - 1)),
                                       ch.heading, False, self.world.t, free=False)
            return
        off, _ = self._gps_offset()
        z = ch.floor_z + K.BRICK_HEIGHT * (layer - 1)
        if self.env.gripper_state(self.name).brick_id and up[2] - z < HIDDEN_BELOW:
            # the carried brick hides the wall's cross-section from the camera (gtest PlacePipeline.
            # SpotsDuringTheDescentDownToTheMinimumHeight): no complete spot this low
            self._spot = PlaceSpot((up[0] + off[0], up[1] + off[1], z), ch.heading, False,
                                   self.world.t)
            return
        if free >= view_lo:                    # the free wall's left border is in view
            a = free + 0.5 * length + SPOT_GAP + self.rng.normal(0.0, SIGMA_POS)
            if abs(lat_uav) > ASIDE:
                a += self.aside_creep
            lat = self.rng.normal(0.0, 0.5 * SIGMA_POS)
            complete = True
        else:                                 # free wall beyond the view's left edge: move left
            a = view_lo + 0.05
            lat, complete = 0.0, False
        lat += self.spot_lateral_bias
        heading = ch.heading
        R = tr.rotation
        uav_heading = math.atan2(R[1, 0], R[0, 0])
        facing_end = math.cos(uav_heading - ch.heading) > 0.0
        backwards = (self.right_is_front and not facing_end) or (self.right_is_back and facing_end)
        if backwards or (self.flip_left and self.rng.random() < self.flip_left):
            # the detector's left/right ambiguity: the free wall measured from the channel's end
            a, heading = ch.length - a, wrap(ch.heading + math.pi)
        x, y = ch.point(a - ch.half, lat)
        self._spot = PlaceSpot((x + off[0], y + off[1], z), heading, complete, self.world.t)

    def _lying_on(self, ch):
        """[m] along ch (from its start) of the far end of the bricks that lie on the wall without
        being in it (bounced, resting on its top or on each other): the depth detector sees them
        above the channel's floor, no free wall there (a brick's centre within 0.25 m of the axis,
        0.05-1 m above the floor)."""
        end = 0.0
        for bid, c, centre, _, state in self.env.brick_poses():
            if state != 'RESTING' or not 0.05 < centre[2] - ch.floor_z < 1.0:
                continue
            a, lat = ch.local(centre[0], centre[1])
            if abs(lat) < 0.25 and -ch.half <= a <= ch.half:
                end = max(end, a + ch.half + 0.5 * K.BRICK_TYPES[c].length)
        return end

    def _detect_place_occluded(self, ch, layer, free, length, a_uav, fwd, view_lo, view_hi):
        """PLACE mode with ``occlusion`` (the module docstring); facing along the channel only."""
        self._spot = None
        up = self.uav.truth.position
        z = ch.floor_z + K.BRICK_HEIGHT * (layer - 1)
        if free + length > ch.length + 0.02 or up[2] - z < HIDDEN_BELOW:
            return
        if fwd:
            seen_lo = a_uav + HIDDEN_AHEAD
            if free > view_hi:
                return                           # no free wall in view
            if free >= seen_lo:
                a = free + 0.5 * length + SPOT_GAP + self.rng.normal(0.0, SIGMA_POS)
                if self.rng.random() < self.spot_outliers:
                    a += self.rng.uniform(0.2, 0.7)
                complete = True
            else:
                # the row's end is unseen, taken for free: the stretch begins short of it
                a = max(0.5 * length, free + 0.5 * length + SPOT_GAP - self.rng.uniform(0.2, 0.5))
                complete = False
        else:
            # facing the channel's start: the view behind the body is hidden
            if free < view_lo or free > a_uav - HIDDEN_AHEAD:
                return
            a = free + 0.5 * length + SPOT_GAP + self.rng.normal(0.0, SIGMA_POS)
            complete = True
        lat = self.rng.normal(0.0, 0.5 * SIGMA_POS) + self.spot_lateral_bias
        off, _ = self._gps_offset()
        x, y = ch.point(a - ch.half, lat)
        self._spot = PlaceSpot((x + off[0], y + off[1], z), ch.heading, complete, self.world.t)


def until(port, cond, limit):
    """Step the plant until cond() or sim time limit [s]."""
    while not cond():
        assert port.world.t < limit, 'timeout at t = %.1f s' % port.world.t
        port.sleep(0.1)


def quiet_smach():
    """smach logs every transition at info level: keep the test output to errors."""
    from wall_building.mission.smach_compat import smach
    smach.set_loggers(lambda *a: None, lambda *a: None, lambda *a: None, print)


def make_context(port, overrides=None, **kw):
    """MissionContext with the package parameters (+ overrides) and a log kept on the port."""
    from wall_building.mission.base import MissionContext
    from wall_building.mission.params import load_mission_params
    quiet_smach()
    port.log = []
    ctx = MissionContext(port, load_mission_params(overrides=overrides),
                         log=lambda level, text: port.log.append((port.now(), level, text)), **kw)
    return ctx


def with_plan(ctx):
    """Give the context uav1's plan of the ground-truth map (what S6 does) and the first item."""
    from wall_building.planning import PlanState, split_tasks
    ctx.team_plan = split_tasks(ctx.port.map)
    ctx.plan = ctx.team_plan.uavs[ctx.name]
    ctx.plan_state = PlanState(ctx.plan)
    ctx.item = ctx.plan_state.next_item(ctx.port.now())
    return ctx


def airborne(port):
    ok, msg = port.takeoff()
    assert ok, msg
    until(port, lambda: port.uav_status().state == 'FLYING', 30.0)


def visited(ctx):
    """State paths in the order they were entered."""
    return [p for _, p in ctx.status.history]
