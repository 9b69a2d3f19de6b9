"""The grasping sub-machine, state S10 of the mission (paper Sec. 6.2-6.4, Fig. 16), ROS-free.

    FLY_TO_GRASP -> AREA_LOCK -> ALIGN_GPS -> DESCEND_GPS -> ALIGN_BRICK -> DESCEND_MAGNET
        -> ASCEND -> grasped

* FLY_TO_GRASP: the mapped grasp position of the brick's colour in the UAV's stack part, at the
  transit altitude; AREA_LOCK (coordination.py) before leaving it.
* ALIGN_GPS (GPS): the detector set to GRASP the colour; down to ``search_height`` above the
  closest detected brick of the colour, body x along the brick, until within ``align_tolerance``
  (0.2 m).
* DESCEND_GPS (GPS): slowly to ``descend_height`` (0.8 m) following the detection.  A detection lost
  for ``lost_timeout`` or farther than ``break_distance`` breaks the alignment -> REALIGN: ascend to
  the search height and align again; after ``max_alignment_failures`` (2) broken alignments the
  brick is abandoned and its location banned (PlanState.report_grasp).  At 0.8 m the estimator is
  switched to BRICK (visual servoing: the UAV pose in the brick frame, eq. 6-7).
* ALIGN_BRICK (BRICK): over the brick's origin with a criterion of 3 cm that relaxes with time.
* DESCEND_MAGNET (BRICK): magnet on, down at 0.25 m/s (the 'slow' constraints) to below the touch
  height; the Hall sensors confirm the grasp.  A mass-estimate drop without Hall (the weight rests
  on the brick: the magnet did not attach) or a growing attitude error (the landing gear on the
  ground, Sec. 6.3), or the bottom reached without a grasp, aborts: magnet off, ascend, align
  again, at most ``max_grasp_attempts`` descents.
* ASCEND: up in the BRICK frame, back to GPS, up to the transit altitude.
With ``grasp.brick_estimator`` false (the GPS-only ablation) the estimator stays GPS: ALIGN_BRICK
and DESCEND_MAGNET servo in the GPS frame on the detected brick position (as after a rejected
BRICK frame, docs/mission.md "Close range").
Failures go through RECOVER (magnet off, GPS, transit altitude) and end 'failed' (or 'abandoned').
"""
import functools
import math

from .base import HARD, PREEMPTED, MissionState, add_state, closest_axis_heading, dist2, wrap
from .common_states import AreaLock
from .coordination import busy_near, landed_points
from .place_rules import held_offset
from .port import BRICK, DET_GRASP, DET_OFF, GPS
from .smach_compat import smach

BRICK_TYPE = {'RED': 1, 'GREEN': 2, 'BLUE': 3, 'ORANGE': 4}


def axis_offset(a):
    """|a| folded onto [0, pi/2]: how far heading difference ``a`` is from a brick axis (the
    brick is symmetric under a turn by pi)."""
    return abs(math.remainder(a, math.pi))


class _GraspState(MissionState):
    def fresh_brick(self, max_age):
        """The latest detection if younger than max_age [s] and within search_radius of the grasp
        target, else None."""
        ctx = self.ctx
        b = ctx.port.brick()
        if b is None or ctx.port.now() - b.stamp > max_age:
            return None
        t = ctx.grasp_target
        if t is not None and math.hypot(b.position[0] - t.x, b.position[1] - t.y) > \
                ctx.p.grasp.search_radius:
            return None
        if t is not None:
            busy = busy_near(b.position, ctx.port.team(), ctx.team_rules())   # team rule 6 (e)
            if busy:
                ctx.warn_throttled('busy', 5.0, 'the %s brick at (%.1f, %.1f) is in the area of '
                                   '%s: not followed' % (ctx.item.colour, b.position[0],
                                                         b.position[1], ', '.join(busy)))
                return None
        return b

    def frame_is(self, frame, timeout=1.0):
        """Wait up to timeout [s] (the odometry of a new estimator may lag its switch by a
        message) until the odometry is in ``frame``; True when it is."""
        port = self.ctx.port
        t0 = port.now()
        while True:
            od = port.odometry()
            if od is not None and od.frame == frame:
                return True
            if port.now() - t0 >= timeout or self.interrupted():
                return False
            self.ctx.tick()

    def axis_heading(self, b, od):
        """Body-x heading along the brick for detection ``b``: the axis locked at the search
        height (ctx.grasp['axis']) unless ``b`` agrees with it within ``axis_gate`` (mod pi), in
        which case its own (the real detector's heading flips by pi/2 below ~0.8 m, docs/mission.md
        "Close range")."""
        axis = self.ctx.grasp.get('axis')
        if axis is not None and axis_offset(b.heading - axis) > self.ctx.p.grasp.axis_gate:
            return closest_axis_heading(axis, od.heading)
        return closest_axis_heading(b.heading, od.heading)

    def brick_frame_corrupt(self, od):
        """True when the UAV's heading in the BRICK frame is off the brick's axis by more than
        ``axis_gate``: the UAV was aligned along the brick in GPS, so the detector's brick
        heading (eq. 6) has flipped to the wrong axis and the frame's x/y are rotated with it."""
        return od.frame == BRICK and axis_offset(od.heading) > self.ctx.p.grasp.axis_gate

    def origin(self, od):
        """(x, y, z, axis) of the brick centre in the frame flown: the BRICK frame's origin, or in
        the GPS frame (ctx.grasp['gps_servo'], after a corrupt BRICK frame) the latest detection
        within ``break_distance`` of the last origin (GPS drift cancels: both are in the GPS
        frame of the same instant)."""
        g = self.ctx.grasp
        if od.frame == BRICK:
            return 0.0, 0.0, 0.0, 0.0
        b = self.fresh_brick(self.ctx.p.grasp.lost_timeout)
        o = g.get('origin')
        if b is not None and (o is None or dist2(b.position, o) < self.ctx.p.grasp.break_distance):
            axis = g.get('axis', b.heading)
            g['origin'] = o = (b.position[0], b.position[1], b.position[2], axis)
        return o

    def follow(self, xy, z, heading, last):
        """goto (xy, z, heading) unless it differs from the last command by < 2 cm / 0.05 rad."""
        cmd = (float(xy[0]), float(xy[1]), float(z), float(heading))
        if last is not None and math.hypot(cmd[0] - last[0], cmd[1] - last[1]) < 0.02 and \
                abs(cmd[2] - last[2]) < 0.02 and abs(wrap(cmd[3] - last[3])) < 0.05:
            return last
        ok, _ = self.ctx.goto(cmd[:3], cmd[3])
        return cmd if ok else last


class FlyToGrasp(_GraspState):
    def __init__(self, ctx):
        MissionState.__init__(self, ctx, ['arrived', 'failed'])

    def run(self):
        ctx = self.ctx
        port, p = ctx.port, ctx.p
        # gps_servo: the grasp is flown in the GPS frame (after a rejected BRICK frame, or the
        # whole grasp with grasp.brick_estimator false: the GPS-only ablation)
        ctx.grasp = {'alignment_failures': 0, 'attempts': 0,
                     'gps_servo': not p.grasp.brick_estimator}
        ctx.status.count('grasps_tried')
        down = landed_points(port.team())              # team rule 8: not next to a landed UAV
        t = ctx.grasp_target = ctx.plan_state.grasp_target(ctx.item, port.now(), down,
                                                           p.team.lock_radius)
        if t is None:
            # (a failure of the brick, after a hover: without them the UAV retried at once, 211
            # times, full trial seed 1, session 14)
            ctx.warn_throttled('no_grasp_position', 10.0, 'no grasp position for %s%s: waiting %.0f s' % (
                ctx.item.colour, ' clear of the UAV(s) landed at %s' % ', '.join(
                    '(%.1f, %.1f)' % d for d in down) if down else '', p.grasp.no_target_wait))
            ctx.plan_state.report_no_target(ctx.item.id)
            return self.wait(lambda: False, p.grasp.no_target_wait, 'failed')
        ctx.target = (t.x, t.y, 0.0)
        port.set_constraints(p.grasp.transfer_constraints)
        goal = (t.x, t.y, ctx.transit_altitude())
        od = port.odometry()
        heading = t.heading if od is None else closest_axis_heading(t.heading, od.heading)
        ctx.info('S10: %s to grasp %s at (%.2f, %.2f)%s' % (
            ctx.item.id, t.colour, t.x, t.y,
            '' if p.grasp.brick_estimator else ' (GPS-only: no BRICK estimator)'))
        return self.transfer(goal, heading) or 'arrived'      # team rules 2, 4, 5


class AlignGps(_GraspState):
    def __init__(self, ctx):
        MissionState.__init__(self, ctx, ['aligned', 'failed'])

    def run(self):
        ctx = self.ctx
        port, g = ctx.port, ctx.p.grasp
        port.set_constraints(g.transfer_constraints)
        # (re)start the detector's tracking here, above the grasp position: it locks on the brick
        # of the colour closest to the UAV
        port.set_detector(DET_GRASP, colour=BRICK_TYPE[ctx.item.colour])
        z = ctx.p.altitudes.search_height
        last, t_seen = None, port.now()
        while True:
            r = self.interrupted()
            if r:
                return r
            od, b = port.odometry(), self.fresh_brick(g.lost_timeout)
            if b is not None:
                t_seen = port.now()
                h = self.axis_heading(b, od)
                last = self.follow(b.position, z, h, last)
                if dist2(od.position, b.position) < g.align_tolerance and \
                        abs(wrap(od.heading - h)) < g.align_heading_tolerance and \
                        abs(od.position[2] - z) < 0.3:
                    # the brick's axis seen from the search height: kept for the descent
                    ctx.grasp['axis'] = wrap(b.heading)
                    ctx.grasp['origin'] = None
                    return 'aligned'
            elif last is None and port.now() - t_seen < g.detection_timeout:
                # nothing seen yet: come down to the search height over the grasp position
                t = ctx.grasp_target
                last = self.follow((t.x, t.y), z, od.heading, last)
            if port.now() - t_seen > g.detection_timeout:
                ctx.warn('no %s brick seen for %.0f s' % (ctx.item.colour, g.detection_timeout))
                return 'failed'
            ctx.tick()


class DescendGps(_GraspState):
    def __init__(self, ctx):
        MissionState.__init__(self, ctx, ['reached', 'broken'])

    def run(self):
        ctx = self.ctx
        port, g = ctx.port, ctx.p.grasp
        port.set_constraints(g.grasp_constraints)
        last = None
        while True:
            r = self.interrupted()
            if r:
                return r
            od, b = port.odometry(), self.fresh_brick(g.lost_timeout)
            if b is None:
                ctx.warn('alignment broken: brick not seen for %.1f s' % g.lost_timeout)
                return 'broken'
            e = dist2(od.position, b.position)
            if e > g.break_distance:
                ctx.warn('alignment broken: %.2f m off the brick' % e)
                return 'broken'
            h = self.axis_heading(b, od)
            last = self.follow(b.position, g.descend_height, h, last)
            if od.position[2] < g.descend_height + 0.05 and e < g.align_tolerance:
                if ctx.grasp.get('gps_servo'):
                    ctx.grasp['origin'] = None
                    return 'reached'
                ok, msg = port.set_estimator(BRICK)
                if not ok:
                    ctx.warn('alignment broken: BRICK estimator refused (%s)' % msg)
                    return 'broken'
                return 'reached'
            ctx.tick()


class Realign(_GraspState):
    """A broken alignment: back to GPS, up to the search height; 'retry' or 'abandoned'."""

    def __init__(self, ctx):
        MissionState.__init__(self, ctx, ['retry', 'abandoned'])

    def run(self):
        ctx = self.ctx
        port, g = ctx.port, ctx.p.grasp
        port.set_magnet(False)
        port.set_estimator(GPS)
        ctx.grasp['alignment_failures'] += 1
        ctx.status.count('alignment_failures')
        if ctx.grasp['alignment_failures'] >= g.max_alignment_failures:
            return 'abandoned'
        if not self.frame_is(GPS):
            ctx.warn('the odometry is not in the GPS frame after the switch')
        od = port.odometry()
        goal = (od.position[0], od.position[1], ctx.p.altitudes.search_height)
        ctx.goto(goal, od.heading)
        r = self.wait(lambda: ctx.arrived(goal), ctx.flight_timeout(goal), None)
        return r or 'retry'


class AlignBrick(_GraspState):
    """Over the brick's origin in the BRICK frame, or in the GPS frame over the detected brick
    (ctx.grasp['gps_servo']).  A BRICK frame whose heading leaves the brick's axis
    (brick_frame_corrupt) is left for GPS at once: ``gps_servo`` for the rest of this grasp."""

    def __init__(self, ctx):
        MissionState.__init__(self, ctx, ['aligned', 'lost'])

    def leave_brick_frame(self, why):
        ctx = self.ctx
        ctx.warn('BRICK frame rejected (%s): visual servoing in the GPS frame' % why)
        ctx.grasp['gps_servo'] = True
        ctx.grasp['origin'] = None
        ctx.port.set_estimator(GPS)
        return self.frame_is(GPS)

    def run(self):
        ctx = self.ctx
        port, g = ctx.port, ctx.p.grasp
        port.set_constraints(g.grasp_constraints)
        want = GPS if ctx.grasp.get('gps_servo') else BRICK
        if not self.frame_is(want):
            ctx.warn('the odometry is not in the %s frame' % want)
            return 'lost'
        od = port.odometry()
        if self.brick_frame_corrupt(od):
            if not self.leave_brick_frame('heading %.2f rad off the brick axis' % od.heading):
                return 'lost'
            od = port.odometry()
        o = self.origin(od)
        if o is None:
            return 'lost'
        z_rel = max(od.position[2] - o[2], g.touch_height + 0.2)
        h = closest_axis_heading(o[3], od.heading)
        t0 = port.now()
        last = self.follow(o[:2], o[2] + z_rel, h, None)
        while True:
            r = self.interrupted()
            if r:
                return r
            od = port.odometry()
            if od.frame != BRICK and not ctx.grasp.get('gps_servo'):
                ctx.warn('BRICK estimator lost during the alignment')
                return 'lost'
            if self.brick_frame_corrupt(od):
                if not self.leave_brick_frame('heading %.2f rad off the brick axis' % od.heading):
                    return 'lost'
                od = port.odometry()
                last = None
            o = self.origin(od)
            if o is None or (od.frame == GPS and self.fresh_brick(g.lost_timeout) is None):
                ctx.warn('brick lost during the alignment in the GPS frame')
                return 'lost'
            if last is None:                # the frame changed: the axis in the new frame
                h = closest_axis_heading(o[3], od.heading)
            last = self.follow(o[:2], o[2] + z_rel, h, last)
            el = port.now() - t0
            tol = min(g.brick_align_max, g.brick_align_tolerance + g.brick_align_relax * el)
            if dist2(od.position, o) < tol and abs(wrap(od.heading - h)) < g.align_heading_tolerance:
                return 'aligned'
            if el > g.brick_align_timeout:
                ctx.warn('BRICK alignment not reached in %.0f s' % g.brick_align_timeout)
                return 'lost'
            ctx.tick()


class DescendMagnet(_GraspState):
    def __init__(self, ctx):
        MissionState.__init__(self, ctx, ['gripped', 'retry', 'failed', 'lost'])

    def run(self):
        ctx = self.ctx
        port, g = ctx.port, ctx.p.grasp
        ctx.grasp['attempts'] += 1
        ctx.grasp['held_offset'] = None
        port.set_constraints(g.grasp_constraints)
        port.set_magnet(True)
        od = port.odometry()
        frame = od.frame
        o = self.origin(od)
        if o is None:
            port.set_magnet(False)
            return 'lost'
        bottom = g.touch_height - g.descend_overshoot
        # the controller refuses GPS references below its floor
        floor = g.gps_min_height + 0.01 if frame == GPS else -math.inf

        def z_ref(o):
            return max(o[2] + bottom, floor)
        h = closest_axis_heading(o[3], od.heading)
        last = self.follow(o[:2], z_ref(o), h, None)
        t_hall, t_bottom, why = None, None, None
        # an abort other than the attitude one waits up to abort_hall_grace for the Hall sensors:
        # the plate is hidden (BRICK frame rotated or timed out) at the very instant the magnet
        # engages, before the gripper state says so (ROS trial seed 31: 2 of 12 grasps let a
        # just-attached brick go that way)
        pending, t_pending, corrupt = None, None, False
        tilt0 = port.tilt_error() or 0.0
        while why is None:
            r = self.interrupted()
            if r:
                port.set_magnet(False)
                return r
            od, gr, now = port.odometry(), port.gripper(), port.now()
            if gr is not None and any(gr.hall):
                # the held brick hides its plate from the camera: the BRICK estimator may time out
                # now, which is no reason to let go
                pending = None
                if t_hall is None and od is not None and od.frame == BRICK:
                    # where on the brick the magnet took it: the placing aims the brick, not the
                    # body, at the spot (place_rules.held_offset)
                    off = ctx.grasp['held_offset'] = held_offset(od.position, od.heading)
                    ctx.info('S10: %s held with its centre at (%+.3f, %+.3f) m from the body (body '
                             'frame, BRICK estimate; the placing aims it)' % (ctx.item.id, off[0], off[1]))
                t_hall = now if t_hall is None else t_hall
                if now - t_hall >= g.hall_confirm_time:
                    return 'gripped'
            elif pending is not None:
                t_hall = None
                tilt = port.tilt_error()
                if tilt is not None and tilt - tilt0 > g.grasp_tilt_abort:
                    why = 'attitude error %.2f rad: landing gear on the ground' % tilt
                elif now - t_pending >= g.abort_hall_grace:
                    why = pending
            elif od.frame != frame:
                pending, t_pending = 'lost', now
            else:
                t_hall = None
                m = port.mass()
                tilt = port.tilt_error()
                if od.frame == GPS:         # follow the detection while the plate is in view
                    o = self.origin(od) or o
                    last = self.follow(o[:2], z_ref(o), h, last)
                off = dist2(od.position, o)
                corrupt = self.brick_frame_corrupt(od)
                if tilt is not None and tilt - tilt0 > g.grasp_tilt_abort:
                    why = 'attitude error %.2f rad: landing gear on the ground' % tilt
                elif corrupt:
                    pending = 'BRICK heading %.2f rad off the brick axis' % od.heading
                elif off > g.descend_break_distance:
                    pending = '%.2f m off the brick' % off
                elif m is not None and m[0] < g.mass_drop_factor * m[1]:
                    pending = 'mass dropped to %.2f kg (nominal %.2f): the magnet did not attach' % m
                elif od.position[2] < z_ref(o) + 0.03:
                    t_bottom = now if t_bottom is None else t_bottom
                    if now - t_bottom > g.bottom_timeout:
                        pending = 'bottom of the descent reached without a grasp'
                if pending is not None:
                    t_pending = now
                    if g.abort_hall_grace <= 0.0:
                        why = pending
                        break
            ctx.tick()
        port.set_magnet(False)
        if corrupt and why != 'lost':       # the rest of this grasp in the GPS frame
            ctx.grasp['gps_servo'] = True
        if why == 'lost':
            ctx.warn('%s estimator lost during the descent' % frame)
            return 'lost'
        ctx.status.count('grasp_aborts')
        ctx.warn('grasp aborted (%s)' % why)
        port.set_constraints(g.transfer_constraints)
        if ctx.grasp.get('gps_servo') and od.frame == BRICK:
            z_rel = od.position[2]
            port.set_estimator(GPS)
            ctx.grasp['origin'] = None
            if not self.frame_is(GPS):
                return 'lost'
            od = port.odometry()
            goal = (od.position[0], od.position[1], od.position[2] + g.ascend_height - z_rel)
            h = od.heading
        else:
            goal = (o[0], o[1], o[2] + g.ascend_height)
        ctx.goto(goal, h)
        r = self.wait(lambda: ctx.arrived(goal, 0.15), 15.0, None)
        if r:
            return r
        if port.odometry().frame != (GPS if ctx.grasp.get('gps_servo') else BRICK):
            return 'lost'
        return 'retry' if ctx.grasp['attempts'] < g.max_grasp_attempts else 'failed'


class Ascend(_GraspState):
    def __init__(self, ctx):
        MissionState.__init__(self, ctx, ['grasped', 'failed'])

    def run(self):
        ctx = self.ctx
        port, g = ctx.port, ctx.p.grasp
        port.set_constraints(g.grasp_constraints)
        # no brick measurements any more: with the brick held the detector can only lock on a
        # neighbour of the same colour, and the BRICK frame jumps to it (full trial seed 1,
        # session 14: uav1 0.5 m and 0.9 rad off 2 s into the climb, tilted 0.74 rad, elanded in
        # the stack); the estimator falls back to the optic flow, then GPS below
        port.set_detector(DET_OFF)
        od = port.odometry()
        if od.frame == BRICK:
            goal = (0.0, 0.0, g.ascend_height)
            ctx.goto(goal, od.heading)
            r = self.wait(lambda: ctx.arrived(goal, 0.15) or port.odometry().frame != BRICK,
                          15.0, None)
            if r:
                return r
        port.set_estimator(GPS)
        port.set_constraints(g.transfer_constraints)
        if not self.frame_is(GPS):
            ctx.warn('the odometry is not in the GPS frame after the switch')
        od = port.odometry()
        goal = (od.position[0], od.position[1], ctx.transit_altitude())
        r = self.climb_out(goal, od.heading)           # team rule 4b: never into a peer above
        if r:
            return r
        gr = port.gripper()
        if gr is None or not any(gr.hall):
            ctx.warn('brick lost while ascending')
            ctx.status.count('dropped')
            return 'failed'
        ctx.status.count('grasped')
        ctx.plan_state.report_grasp(ctx.item.id, True, port.now(), ctx.grasp_target.index)
        ctx.info('S10: grasped %s' % ctx.item.id)
        return 'grasped'


class Recover(_GraspState):
    """After a failed or abandoned grasp: magnet off, GPS, transit altitude; report to the plan
    (the candidate is banned, PlanState.report_grasp)."""

    def __init__(self, ctx, outcome):
        MissionState.__init__(self, ctx, [outcome])
        self.outcome = outcome

    def run(self):
        ctx = self.ctx
        port = ctx.port
        port.set_magnet(False)
        port.set_estimator(GPS)
        port.set_constraints(ctx.p.grasp.transfer_constraints)
        port.set_detector(DET_OFF)
        if self.outcome == 'abandoned':
            ctx.status.count('abandoned')
        t = ctx.grasp_target
        if t is not None:
            ctx.plan_state.report_grasp(ctx.item.id, False, port.now(), t.index)
        ctx.warn('S10: grasp of %s %s' % (ctx.item.id, self.outcome))
        self.frame_is(GPS)
        od = port.odometry()
        goal = (od.position[0], od.position[1], ctx.transit_altitude())
        r = self.climb_out(goal, od.heading)           # team rule 4b, as in ASCEND
        return r if r and r != 'failed' else self.outcome


def grasping_machine(ctx, prefix='S10_GRASPING'):
    """The S10 StateMachine: outcomes grasped, failed, abandoned, hard_failure, preempted."""
    sm = smach.StateMachine(outcomes=['grasped', 'failed', 'abandoned', HARD, PREEMPTED])
    end = {HARD: HARD, PREEMPTED: PREEMPTED}
    add = functools.partial(add_state, prefix, end)
    with sm:
        add('FLY_TO_GRASP', FlyToGrasp(ctx), {'arrived': 'AREA_LOCK', 'failed': 'RECOVER_FAILED'})
        add('AREA_LOCK', AreaLock(ctx), {'free': 'ALIGN_GPS', 'failed': 'RECOVER_FAILED'})
        add('ALIGN_GPS', AlignGps(ctx), {'aligned': 'DESCEND_GPS', 'failed': 'RECOVER_FAILED'})
        add('DESCEND_GPS', DescendGps(ctx), {'reached': 'ALIGN_BRICK', 'broken': 'REALIGN'})
        add('REALIGN', Realign(ctx), {'retry': 'ALIGN_GPS', 'abandoned': 'RECOVER_ABANDONED'})
        add('ALIGN_BRICK', AlignBrick(ctx), {'aligned': 'DESCEND_MAGNET', 'lost': 'REALIGN'})
        add('DESCEND_MAGNET', DescendMagnet(ctx), {'gripped': 'ASCEND', 'retry': 'ALIGN_BRICK',
                                                   'failed': 'RECOVER_FAILED', 'lost': 'REALIGN'})
        add('ASCEND', Ascend(ctx), {'grasped': 'grasped', 'failed': 'RECOVER_FAILED'})
        add('RECOVER_FAILED', Recover(ctx, 'failed'), {'failed': 'failed'})
        add('RECOVER_ABANDONED', Recover(ctx, 'abandoned'), {'abandoned': 'abandoned'})
    return sm
