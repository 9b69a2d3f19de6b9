"""The placing sub-machine, state S12 of the mission (paper Sec. 7.2, Fig. 19), ROS-free.

    FLY_TO_WAIT -> AREA_LOCK -> ABOVE_CHANNEL -> ALIGN -> DESCEND -> RELEASE -> CHECK -> placed

* FLY_TO_WAIT: at the transit altitude, heading along the flight direction (the brick, held with
  its long axis along body x, then meets the air end-on: the least drag), to the wait position
  ``wait_offset`` beside the brick's place on the channel, on the side of the UAV.
* ABOVE_CHANNEL: to the planned place's view point (place_rules.view_point: the row's end ahead
  of the body, where the depth camera sees the wall past the carried brick) at the alignment
  height, heading along the channel; the detector is set to PLACE (channel, layer, carried); the
  placing frame starts (place_rules.FrameWatch: the GPS frame's motion measured against the optic
  flow, so the placing's points do not move with the GPS).
* ALIGN: hover at the view point of the median complete spot (AlignPlace); while the channel's
  free part begins beyond the view, to the leftmost visible wall point (move left, Sec. 7.1);
  nothing in view: farther along.  Without a complete spot for ``spot_timeout`` back to the
  planned place to align again, at most ``spot_retries`` times; then the placing fails
  (DISCARD): a brick is never released over the channel without a confirmed spot.
* DESCEND: along onto the spot and down to the release height (brick bottom ``release_gap`` above
  the layer surface), aiming the carried brick's centre (where the magnet took it) at the spot
  (ALIGN's along the channel, low-passed complete detections across it: ``descend_along``) until within ``release_tolerance`` along and
  ``release_lateral_tolerance`` across the channel, slower than ``release_speed``.
* RELEASE: magnet off; CHECK: place detection confirms that the free wall now begins after the
  brick (it stayed), else it bounced: 'bad_place' (CheckPlace); then up to the place height.
The brick lost (Hall sensors) before the release -> 'dropped'.  Any other failure: the brick is
let go at the wait position beside the wall and the UAV goes for a fresh one ('failed'; Sec. 7.2:
"the held brick is dropped and the UAV continues above the brick area").
"""
import functools
import math

from .base import HARD, PREEMPTED, add_state, dist2, wrap
from .common_states import AreaLock
from .place_check import CheckPlace, Discard
from .placing_base import _PlaceState, other_channels, wait_position  # noqa: F401
from .grasping import BRICK_TYPE
from .port import DET_PLACE, OPTFLOW
from .place_rules import (FrameWatch, align_height, along, check_height, check_verdict,  # noqa: F401
                          DescendSpot, realign_reason,
                          AxisWatch, SpeedWatch, brick_shift, check_viewpoint, filter_spot,
                          nearer_peer, robust_spot, view_point)
from .smach_compat import smach


class FlyToWait(_PlaceState):
    OUTCOMES = ['arrived', 'dropped', 'failed']

    def run(self):
        ctx = self.ctx
        port, it = ctx.port, ctx.item
        port.set_constraints(ctx.p.grasp.transfer_constraints)
        od = port.odometry()
        w = wait_position(it, od.position, ctx.p.altitudes.wait_offset, other_channels(ctx),
                          ctx.p.team.lock_radius)
        ctx.place = {'wait': w}
        ctx.target = (it.place[0], it.place[1], it.place[2])
        goal = (w[0], w[1], ctx.transit_altitude())
        heading = math.atan2(w[1] - od.position[1], w[0] - od.position[0]) \
            if dist2(w, od.position) > 1.0 else od.heading
        ctx.info('S12: %s to the wait position (%.1f, %.1f)' % (it.id, w[0], w[1]))
        return self.fly(goal, heading) or 'arrived'


class AboveChannel(_PlaceState):
    OUTCOMES = ['above', 'dropped', 'failed']

    def run(self):
        ctx = self.ctx
        port, it = ctx.port, ctx.item
        # the mapped direction from the channel's start end: the detector orients its spot along
        # it and measures from that end (docs/detectors.md), so no detection runs the wrong way
        port.set_detector(DET_PLACE, channel=it.channel, layer=it.layer,
                          carried=BRICK_TYPE[it.colour], heading=it.place_heading)
        port.set_constraints(ctx.p.grasp.grasp_constraints)
        # facing away from the channel's start end: the depth camera (forward of the body) looks
        # at the free wall after the spot, so the release check sees it without a climb
        h = wrap(it.place_heading)
        ctx.place['heading'] = h
        # level on the layer to above the place's view point (the detector sees the spot from
        # there: view_point), then vertically to the alignment height (rule 2)
        v = view_point(it.place, it.length, h, it.place_heading, ctx.p.place)
        r = self.fly((v[0], v[1], ctx.transit_altitude()), h)
        if r:
            return r
        z = ctx.place['align_z'] = align_height(it, ctx.p)
        r = self.fly((v[0], v[1], z), h)
        if r:
            return r
        # from here on the placing's points are kept in the GPS frame of now (FrameWatch)
        fw = ctx.place['frame'] = FrameWatch(port, smoothing=ctx.p.place.frame_smoothing)
        if not fw.start():
            ctx.warn('S12: no optic-flow estimate beside the GPS: the placing flies in the '
                     'drifting GPS frame')
        return 'above'


class AlignPlace(_PlaceState):
    """Hover at the spot's ``view_point`` (the row's end ahead of the body, where the detector
    sees it) until the median of the complete spots of the last ``align_window`` is steady
    (``align_min_spots`` within ``align_spread``) and the UAV is within ``align_tolerance`` of
    its view point.  No complete spot for ``search_dwell``: the view point moves along the channel
    by ``search_step``, alternately on and back (``search_steps`` times), first back when
    incomplete spots came; across the channel instead (each view point reached, the last one
    given 2 x ``search_dwell``) when no place detection came at all (the wall beside the depth
    image: the map's GPS frame off across); an incomplete spot more than ``incomplete_behind`` behind the body (the
    leftmost visible wall point: the left end is farther back) moves the view point to it.  Without a complete spot for
    ``spot_timeout``: back to the mapped place's view point (``spot_retries`` times), then failed:
    no blind release."""
    OUTCOMES = ['aligned', 'dropped', 'failed']

    def run(self):
        ctx = self.ctx
        port, pp, it = ctx.port, ctx.p.place, ctx.item
        z, h = ctx.place['align_z'], ctx.place['heading']
        fw = ctx.place['frame']
        t0 = t_complete = t_any = port.now()
        t_free = -math.inf                          # the last spot with a free stretch in view
        last, turns, wrong0, retries, t_seen = None, 0, 0, 0, -math.inf
        steps, t_step, first, blocked, partial = 0, t0, 1.0, None, None
        seen, across, step_goal = False, False, None  # any place detection; searching across
        recent = []                                 # [(stamp, (x, y))] complete spots
        # the channel's axis across it from every detection: the search's view points lie on it
        axis = AxisWatch(it.place[:2], it.place_heading, pp.axis_gain)
        base, base_lat = view_point(it.place, it.length, h, it.place_heading, pp), 0.0

        def view(spot):
            """The view point of a spot of the placing frame, in the GPS frame of now."""
            v = view_point(spot, it.length, h, it.place_heading, pp)
            return fw.to_gps((v[0], v[1], z))

        def search(v):
            """A search view point v (placing frame) on the detected axis, in the GPS frame of now."""
            w = axis.place(v)
            return fw.to_gps((w[0], w[1], z))
        while True:
            r = self.stopped()
            if r:
                return r
            od, s, now = port.odometry(), self.spot(), port.now()
            new = s is not None and now - s.stamp < 1.0 and s.stamp > t_seen
            if new:
                t_seen = t_any = s.stamp
                if s.complete or s.free:
                    t_free = s.stamp
                seen = True
                axis.add(fw.to_placing(s.position[:2]))
            wrong = len(ctx.place.get('rejected', {}).get('heading', ()))
            turning = abs(math.remainder(od.heading - h, 2.0 * math.pi)) > 0.2
            goal = None
            if turning:
                wrong0, t_complete = wrong, now        # still turning: count from the new heading
            elif now - t_any > 1.0 and wrong - wrong0 >= pp.turn_after and turns < 2:
                # the detector measures from the channel's end at this heading: turn around
                turns, wrong0, t_complete = turns + 1, wrong, now
                h = ctx.place['heading'] = math.remainder(h + math.pi, 2.0 * math.pi)
                recent = []
                ctx.info('S12: place detections run the wrong way: turning to heading %.2f' % h)
                g = last or (od.position[0], od.position[1], z)
                ctx.goto(g, h)
                last = g
            if new and self.along_ok(s, od):
                t_complete = now
                recent.append((s.stamp, fw.to_placing(s.position[:2])))
            recent = [(t, p) for t, p in recent if now - t <= pp.align_window]
            spot, steady = robust_spot([p for _, p in recent], pp.align_spread, pp.align_min_spots)
            if steady:
                goal = view(spot)
                if dist2(od.position, goal) < pp.align_tolerance and not turning:
                    ctx.place['spot'] = spot
                    g = fw.to_gps(spot)
                    ctx.info('S12: aligned on the spot (%.3f, %.3f) (GPS now; %d complete spots)'
                             % (g[0], g[1], len(recent)))
                    return 'aligned'
            elif new and not s.complete and s.free and spot is None and \
                    along(h, od.position, s.position) > pp.incomplete_behind:
                # the leftmost visible wall point well behind the body: the free wall's left end
                # is farther back (Sec. 7.1 "move left").  Incomplete spots near the body are not
                # flown to: with unseen bins taken as free they lie wherever the carried brick's
                # shadow ends (ROS trial seed 31, session 6).  Nor is the wall's left end when no free
                # stretch is in view (``free`` False): the bricks run on beyond the view (full trial
                # seed 2, session 12: uav1 drawn back 2.8 m to channel 0's start, twice a RED brick
                # let go there onto the first GREEN)
                base = view_point(fw.to_placing(s.position[:2]), it.length, h, it.place_heading, pp)
                goal, t_step, base_lat = search(base), now, axis.lateral
            elif spot is None and now - max(t_complete, t_step) > pp.search_dwell and \
                    steps < pp.search_steps and not (
                        across and step_goal is not None and dist2(od.position, step_goal) > 0.2 and
                        now - t_step < 4.0 * pp.search_dwell):
                # (across, each view point is reached before the next: the moves there are up
                # to 1.6 m, and no wall came into view in the first try's 2 s ones)
                # no complete spot in view: look along the channel, alternately farther on and
                # back, first back when incomplete spots came (the free wall's left end is not in
                # view: Sec. 7.1 "move left"), else farther on (no free wall in view: the row ends
                # beyond the view, the map's GPS frame has moved since the scan)
                if steps == 0:
                    first = -1.0 if now - t_free < pp.search_dwell else 1.0
                    # no wall seen at all in this alignment: the channel lies beside the view
                    # across it (the D435's 58 deg axis; the map's GPS frame 0.5-1.1 m off across,
                    # a BLUE brick's shadow: full trial seed 1, session 11, uav1 twice 0 place
                    # detections over 20 s, both bricks let go): look across first
                    # (on the re-alignment, still nothing: along, the map's GPS frame is as
                    # far off along the channel: full trial seed 2, session 12, uav3's BLUE
                    # 1.1 m short of channel 2's start, twice let go after the across search)
                    across = not seen and retries == 0
                steps, t_step = steps + 1, now
                d = first * (1.0 if steps % 2 else -1.0) * ((steps + 1) // 2) * pp.search_step
                v = view_point(it.place, it.length, h, it.place_heading, pp)
                if across:
                    base = (v[0] - d * math.sin(it.place_heading),
                            v[1] + d * math.cos(it.place_heading))
                    goal, base_lat = fw.to_gps((base[0], base[1], z)), axis.lateral
                    step_goal = goal
                else:
                    base = (v[0] + d * math.cos(h), v[1] + d * math.sin(h))
                    goal, base_lat = search(base), axis.lateral
                ctx.info('S12: no complete place spot for %.0f s: looking %+.1f m %s the '
                         'channel from the planned place'
                         % (pp.search_dwell, d, 'across' if across else 'along'))
            elif spot is None and now - t_complete > pp.spot_timeout and \
                    (not across or now - t_step > 2.0 * pp.search_dwell):
                # (across, the last view point gets its time too: it is the farthest)
                # never released blind at the mapped place: the map is in the GPS frame of the
                # scan, the GPS has drifted since (docs/mission.md "No blind release")
                if retries >= pp.spot_retries:
                    ctx.warn('S12: no usable place spot (%s) after %d re-alignments: %s is not '
                             'released over the channel' % (self.rejections(), retries, it.id))
                    return 'failed'
                retries += 1
                ctx.warn('S12: no place spot for %.0f s (%s): back over the mapped place, '
                         'aligning again (%d/%d)' % (pp.spot_timeout, self.rejections(), retries,
                                                     pp.spot_retries))
                base = view_point(it.place, it.length, h, it.place_heading, pp)
                goal, base_lat = search(base), axis.lateral
                t_complete = t_step = now
                steps, last, step_goal = 0, None, None
            elif not steady and abs(axis.lateral - base_lat) > pp.axis_step:
                # the detected axis has moved across the channel: the search view point follows
                goal, base_lat = search(base), axis.lateral
            if goal is not None and (last is None or dist2(goal, last) > 0.03):
                who, edge = nearer_peer(od.position, goal, port.team(), ctx.p.team.lock_radius,
                                        ctx.p.team.vertical_clearance)
                if who is not None:
                    if blocked != who:
                        ctx.info('S12: moving along the channel toward %s only to %.1f m from it'
                                 % (who, ctx.p.team.lock_radius))
                        blocked = who
                    if last is not None or partial is None or dist2(edge, partial) > 0.1:
                        ctx.goto(edge, h)              # on to the edge R from it, or hold here
                        partial = edge
                    last = None
                elif ctx.goto(goal, h)[0]:
                    last, blocked, partial = goal, None, None
            if now - t0 > pp.align_timeout:
                ctx.warn('S12: alignment with the channel not reached in %.0f s (%d complete spots '
                         'in the last %.0f s)' % (pp.align_timeout, len(recent), pp.align_window))
                return 'failed'
            ctx.tick()


class DescendPlace(_PlaceState):
    OUTCOMES = ['reached', 'realign', 'dropped', 'failed']

    def run(self):
        ctx = self.ctx
        port, pp, it = ctx.port, ctx.p.place, ctx.item
        surface = it.place[2] - 0.1                   # layer surface: place z is the brick centre
        z = surface + pp.release_gap + pp.carried_drop
        ctx.place['release_z'] = z
        spot = ctx.place['spot']                      # in the placing frame (FrameWatch)
        h = ctx.place['heading']
        fw = ctx.place['frame']
        # the body aims so that the brick's centre (where the magnet took it) meets the spot
        off = (getattr(ctx, 'grasp', None) or {}).get('held_offset') if pp.aim_brick else None
        sh = ctx.place['brick_shift'] = brick_shift(off, h)
        # first along the channel onto the spot above spot_min_height (the spots still seen), then
        # straight down to the release height: the last, blind part is short
        z_hold = max(z, surface + pp.spot_min_height + pp.hold_margin)
        goal = fw.to_gps((spot[0] - sh[0], spot[1] - sh[1], z_hold))
        ctx.goto(goal, h)
        r = self._descend(fw, sh, surface, z_hold, z, h, goal)
        if r != 'reached':
            self.leave_optflow()
        return r

    def _descend(self, fw, sh, surface, z_hold, z, h, goal):
        ctx = self.ctx
        port, pp, it = ctx.port, ctx.p.place, ctx.item
        t0 = t_last = port.now()
        mean, t_low, blind, over = list(ctx.place['spot']), None, False, z_hold <= z
        speed = SpeedWatch()
        est = DescendSpot(mean, it.place_heading, pp.lateral_gate, pp.align_spread, pp.align_window,
                          pp.align_min_spots, lateral_any=pp.lateral_from_incomplete and
                          it.length <= pp.spot_lateral_max_length)
        while True:
            r = self.stopped()
            if r:
                return r
            s, od, now = self.spot(), port.odometry(), port.now()
            lateral_only = False
            if od.position[2] < surface + pp.spot_min_height:
                # the carried brick hides the row's end from the camera: along the channel the
                # spots go wrong; across it they hold down to spot_lateral_min_height (under the
                # release height: the GPS frame's wander, ~0.1 m within 3 s, is followed)
                lateral_only = s is not None and it.length <= pp.spot_lateral_max_length and \
                    od.position[2] >= surface + pp.spot_lateral_min_height
                if not lateral_only:
                    s = None
                if not blind:
                    # the rest is flown on the last spot: quickly, the GPS frame moves ~0.06 m/s
                    blind = True
                    port.set_constraints(ctx.p.grasp.transfer_constraints)
                    if pp.blind_estimator == OPTFLOW and fw.measured() and \
                            port.set_estimator(OPTFLOW)[0]:
                        # the GPS estimate's wander (~0.1 m within seconds) moves the UAV and the
                        # tracker lags the goal that follows it: the last metres in the optic flow
                        fw.use(OPTFLOW)
                        od = port.odometry()
                    goal = fw.to_active((mean[0] - sh[0], mean[1] - sh[1], z))
                    ctx.goto(goal, h)
                    over = True
            if s is not None and s.stamp > t_last:
                t_last = s.stamp
                p = fw.to_placing(s.position[:2])
                # (not gated by place.spot_body_gate: DESCEND flies the body onto the spot, and the
                # placing bench's along error went -0.021 -> -0.050 m with the gate here, not understood)
                mean = est.add(s.stamp, p, s.complete, along_ok=pp.descend_along and not lateral_only)
                ctx.place['spot'] = (mean[0], mean[1])
            # the body in the placing frame (None: not measurable, the GPS frame is all there is)
            here = fw.from_active(od.position) if fw.active == OPTFLOW or fw.measured() else None
            if not over:
                over = dist2(here or fw.to_placing(od.position),
                             (mean[0] - sh[0], mean[1] - sh[1])) < pp.over_radius
            g = fw.to_active((mean[0] - sh[0], mean[1] - sh[1], z if over else z_hold))
            if dist2(g, goal) > 0.5 * pp.release_lateral_tolerance or abs(g[2] - goal[2]) > 0.01:
                goal = g
                ctx.goto(goal, h)
            # the brick leaves with the UAV's velocity (0.3 m/s over the ~0.7 s fall: 0.2 m): its
            # true one, so measured in the placing frame (the optic flow) when it is measured
            if here is not None:
                speed.add(now, here)
            v = speed.speed() if here is not None else None
            slow = math.hypot(od.velocity[0], od.velocity[1]) < pp.release_speed and \
                (v is None or v < pp.release_speed)
            if here is not None:
                target = (mean[0] - sh[0], mean[1] - sh[1])
            else:
                here, target = od.position, goal
            if abs(od.position[2] - z) < 0.05 and slow and \
                    dist2(here, target) < pp.release_settle_radius:
                t_low = now if t_low is None else t_low
                e_along = along(it.place_heading, here, target)
                e_lat = along(it.place_heading + 0.5 * math.pi, here, target)
                if abs(e_along) < pp.release_tolerance and abs(e_lat) < pp.release_lateral_tolerance:
                    g = fw.to_gps(mean)
                    ctx.info('S12: releasing %s %+.3f m along / %+.3f m across the channel from '
                             'its spot (placing frame, %s; brick shift %+.3f, %+.3f m; spot '
                             '(%.3f, %.3f) GPS now, last corrected %.1f s ago)'
                             % (it.id, e_along, e_lat, fw.active, sh[0], sh[1], g[0], g[1],
                                now - t_last))
                    return 'reached'
                if now - t_low > pp.release_settle_timeout:
                    n = ctx.place.get('realigns', 0)
                    why = realign_reason(e_along, e_lat, pp)
                    if why is not None and n < pp.max_realigns:
                        # across the channel the brick would bounce off, along it it would land
                        # on its neighbour or a slot on: align again from above
                        ctx.place['realigns'] = n + 1
                        ctx.warn('S12: %.2f m %s the channel off the spot after %.1f s: '
                                 'aligning again' % (abs(e_lat) if why == 'across' else abs(e_along),
                                                     why, pp.release_settle_timeout))
                        port.set_constraints(ctx.p.grasp.grasp_constraints)
                        return 'realign'
                    ctx.warn('S12: %.2f m off the spot after %.1f s: releasing anyway'
                             % (dist2(here, target), pp.release_settle_timeout))
                    return 'reached'
            if now - t0 > ctx.flight_timeout(goal) + 10.0:
                return 'failed'
            ctx.tick()


class Release(_PlaceState):
    OUTCOMES = ['released']

    def run(self):
        ctx = self.ctx
        port = ctx.port
        port.set_magnet(False)
        t0 = port.now()
        ctx.place['release_t'] = t0
        od = port.odometry()
        sh = ctx.place.get('brick_shift', (0.0, 0.0))        # the brick's centre, let go
        fw = ctx.place['frame']
        ctx.place['release_xy'] = fw.from_active((od.position[0] + sh[0], od.position[1] + sh[1]))
        r = self.wait(lambda: port.now() - t0 >= ctx.p.place.release_wait, None, None)
        self.leave_optflow()                      # back to the GPS frame for the check
        return r or 'released'


def placing_machine(ctx, prefix='S12_PLACING'):
    """The S12 StateMachine: outcomes placed, dropped, bad_place, failed, hard_failure,
    preempted."""
    sm = smach.StateMachine(outcomes=['placed', 'dropped', 'bad_place', 'failed', HARD, PREEMPTED])
    end = {HARD: HARD, PREEMPTED: PREEMPTED, 'dropped': 'dropped', 'failed': 'DISCARD'}
    add = functools.partial(add_state, prefix, end)
    with sm:
        add('FLY_TO_WAIT', FlyToWait(ctx), {'arrived': 'AREA_LOCK'})
        add('AREA_LOCK', AreaLock(ctx), {'free': 'ABOVE_CHANNEL'})
        add('ABOVE_CHANNEL', AboveChannel(ctx), {'above': 'ALIGN'})
        add('ALIGN', AlignPlace(ctx), {'aligned': 'DESCEND'})
        add('DESCEND', DescendPlace(ctx), {'reached': 'RELEASE', 'realign': 'ALIGN'})
        add('RELEASE', Release(ctx), {'released': 'CHECK'})
        add('CHECK', CheckPlace(ctx), {'placed': 'placed', 'bad_place': 'bad_place'})
        add('DISCARD', Discard(ctx), {'failed': 'failed'})
    return sm
