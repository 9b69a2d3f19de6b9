"""Shared pieces of the mission's SMACH states (ROS-free): the context every state holds, the
status (active state path and counters) and the base state with its decision loop.

Every state runs a loop at ``timing.decision_period``: read the port, decide, command, then
``MissionContext.tick()`` (publishes the status, lets time pass).  Two outcomes exist in every
state besides its own: ``preempted`` (the port asks to stop, or SMACH preemption) and
``hard_failure`` (paper Sec. 4.1: lost estimator, attitude error beyond limits, a crashed or
emergency-landing UAV), after which the top machine lands where the UAV is.
"""
import math

from .smach_compat import smach

PREEMPTED, HARD = 'preempted', 'hard_failure'
COUNTERS = ('grasps_tried', 'grasped', 'placed', 'dropped', 'bounced', 'grasp_aborts',
            'alignment_failures', 'abandoned')


class MissionStatus:
    """Active state path (e.g. ``S10_GRASPING/DESCEND_GPS``), its entry time, counters, the
    current brick and the last notable message."""

    def __init__(self):
        self.path = ''
        self.since = 0.0
        self.counters = {k: 0 for k in COUNTERS}
        self.item = ''
        self.message = ''
        self.history = []            # [(t, path)], bounded

    def enter(self, path, t):
        self.path, self.since = path, t
        self.history.append((t, path))
        del self.history[:-500]

    def count(self, key, n=1):
        self.counters[key] += n

    @property
    def top(self):
        """Top-level state name (S1_PREPARE ... S12_PLACING, LANDED, ...)."""
        return self.path.split('/')[0]


class MissionContext:
    """What every state shares: the port, the parameters, the UAV's name and index, the plan
    (set by S6), the brick being handled and the status."""

    def __init__(self, port, params, uav_names=('uav1', 'uav2', 'uav3'), split_params=None,
                 plan_state_kw=None, plan_path=None, log=None):
        self.port, self.p = port, params
        self.name = port.name
        self.uav_names = tuple(uav_names)
        if self.name not in self.uav_names:
            raise ValueError('mission: UAV %r is not one of %r' % (self.name, self.uav_names))
        self.index = self.uav_names.index(self.name)
        self._warned = {}                    # warn_throttled: key -> sim time of the last warning
        self.split_params = split_params
        self.plan_state_kw = dict(plan_state_kw or {})
        self.plan_path = plan_path
        self.team_plan = None
        self.plan = None             # UavPlan
        self.plan_state = None       # PlanState
        self.item = None             # PlanItem being handled
        self.grasp_target = None     # planning.plan_state.GraspTarget
        self.target = None           # (3,) world: current grasp / place position (shared)
        self.predicted = None        # (dt, [(pos, heading)]) of the last reference
        self.status = MissionStatus()
        self.log = log or (lambda level, text: None)
        self.home = None             # (3,) GPS frame: where the UAV took off
        self.last_odom_t = None
        self._tilt_since = None      # [s] since when the attitude error is beyond the limit

    # --- time ---------------------------------------------------------------------------------
    def publish(self):
        """Hand the status, target, plan progress and predicted path to the port."""
        prog = None
        if self.plan_state is not None:
            prog = dict(self.plan_state.progress(), channel=self.plan.channel)
        self.port.publish(self.status, self.target, prog, self.predicted)

    def tick(self):
        """Publish and let one decision period pass."""
        self.publish()
        self.port.sleep(self.p.timing.decision_period)

    def info(self, text):
        self.status.message = text
        self.log('info', '%s: %s' % (self.name, text))

    def warn(self, text):
        self.status.message = text
        self.log('warn', '%s: %s' % (self.name, text))

    def warn_throttled(self, key, period, text):
        """:meth:`warn` at most once every ``period`` [s] (sim time) per ``key``."""
        now = self.port.now()
        if now - self._warned.get(key, -math.inf) >= period:
            self._warned[key] = now
            self.warn(text)

    # --- checks -------------------------------------------------------------------------------
    def hard_failure(self):
        """Reason for an emergency landing now, or None."""
        port, p = self.port, self.p
        st = port.uav_status()
        if st is not None and st.state in ('CRASHED', 'ELAND'):
            return 'UAV state %s' % st.state
        od = port.odometry()
        now = port.now()
        if od is not None:
            self.last_odom_t = od.stamp
        if st is not None and st.state != 'LANDED':
            age = math.inf if self.last_odom_t is None else now - self.last_odom_t
            if age > p.timing.odom_timeout:
                return 'lost estimator: no odometry for %.1f s' % age
        tilt = port.tilt_error()
        if tilt is not None and tilt > p.safety.hard_tilt_error:
            self._tilt_since = now if self._tilt_since is None else self._tilt_since
            if now - self._tilt_since >= p.safety.hard_tilt_time:
                return 'attitude error %.2f rad > %.2f rad for %.1f s' % (
                    tilt, p.safety.hard_tilt_error, now - self._tilt_since)
        else:
            self._tilt_since = None
        return None

    def goto(self, position, heading):
        """Command a reference (active frame) and remember the predicted straight-line path."""
        ok, msg = self.port.goto(tuple(float(v) for v in position), float(heading))
        if ok:
            od = self.port.odometry()
            if od is not None:
                self.predicted = _straight(od.position, position, heading,
                                           self.p.timing.goto_speed_estimate)
        else:
            self.warn('goto refused: %s' % msg)
        return ok, msg

    def arrived(self, position, tol=None):
        """The estimate is within tol (default altitudes.arrive_tolerance) of position and the
        controller has no goal left."""
        od, st = self.port.odometry(), self.port.uav_status()
        if od is None or st is None:
            return False
        tol = self.p.altitudes.arrive_tolerance if tol is None else tol
        return dist3(od.position, position) < tol and not st.has_goal

    def flight_timeout(self, position):
        od = self.port.odometry()
        d = 0.0 if od is None else dist3(od.position, position)
        return d / self.p.timing.goto_speed_estimate + self.p.timing.goto_margin

    def team_rules(self):
        """coordination.Team of this mission: the layers of the team plan (else the split's
        altitudes by UAV index) and the ``team`` parameters."""
        from .coordination import Team
        tp = self.p.team
        if self.team_plan is not None:
            layers = {n: (pl.index, pl.altitude) for n, pl in self.team_plan.uavs.items()}
        else:
            alts = getattr(self.split_params, 'altitudes', (3.0, 4.0, 5.0))
            layers = {n: (i, float(alts[i])) for i, n in enumerate(self.uav_names)}
        return Team(layers, tp.lock_radius, tp.vertical_clearance, tp.layer_margin,
                    tp.hold_margin, self.p.altitudes.place_height, self.p.grasp.search_radius)

    def transit_altitude(self):
        if self.plan is not None:
            return self.plan.altitude
        alts = getattr(self.split_params, 'altitudes', (3.0, 4.0, 5.0))
        return float(alts[self.index])


class MissionState(smach.State):
    """Base of every mission state: ``outcomes`` (default: the class's ``OUTCOMES``) + preempted +
    hard_failure; ``path`` is set by the machine builder; subclasses implement :meth:`run` (not
    execute)."""

    OUTCOMES = ()

    def __init__(self, ctx, outcomes=None):
        outcomes = self.OUTCOMES if outcomes is None else outcomes
        smach.State.__init__(self, outcomes=list(outcomes) + [PREEMPTED, HARD])
        self.ctx = ctx
        self.path = type(self).__name__

    def execute(self, userdata):
        ctx = self.ctx
        ctx.status.enter(self.path, ctx.port.now())
        ctx.publish()                    # every state entered is seen on mission/state
        return self.run()

    def run(self):
        raise NotImplementedError

    def interrupted(self):
        """PREEMPTED / HARD when the state must stop now, else None."""
        if self.preempt_requested() or self.ctx.port.shutdown_requested():
            self.service_preempt()
            return PREEMPTED
        why = self.ctx.hard_failure()
        if why:
            self.ctx.warn('hard failure in %s: %s' % (self.path, why))
            return HARD
        return None

    def transfer(self, goal, heading, tol=None, each=None):
        """Fly to ``goal`` by the team rules 2, 4 and 5 (coordination.py): altitude changed only
        vertically (to the transit layer at the start, to the goal's altitude at the end), level
        on the layer; before and during each leg the UAV
        hovers where it is while a peer blocks it (at most team.hold_timeout in all).  ``each()``
        is called every tick and may return an outcome that ends the flight (e.g. 'dropped').
        None on arrival; 'failed' (refused, blocked too long, flight timeout), PREEMPTED / HARD."""
        from .coordination import transfer_legs
        ctx = self.ctx
        od = ctx.port.odometry()
        if od is None:
            return 'failed'
        legs = transfer_legs(od.position, goal, ctx.p.team.layer_margin,
                             ctx.p.altitudes.arrive_tolerance, ctx.transit_altitude())
        held = [0.0]
        for attempt in range(4):
            for k, leg in enumerate(legs):
                r = self._leg(leg, heading, tol if k == len(legs) - 1 else None, each, held,
                              may_yield=attempt < 3)
                if r == 'yielded':
                    break                      # (backed away from a working peer: new legs)
                if r:
                    return r
            else:
                return None
            od = ctx.port.odometry()
            legs = transfer_legs(od.position, goal, ctx.p.team.layer_margin,
                                 ctx.p.altitudes.arrive_tolerance, ctx.transit_altitude())
        return 'failed'                        # (not reached: the last attempt does not yield)

    def climb_out(self, goal, heading):
        """The vertical climb out of a grasp to ``goal`` (team rule 4b): hover while a peer is
        above in the column, then climb; None on arrival, 'failed' (blocked for
        team.hold_timeout, refused, flight timeout), PREEMPTED / HARD."""
        from .coordination import above_blockers
        ctx, port = self.ctx, self.ctx.port
        rules = ctx.team_rules()
        moving, shown, held, t_last = False, None, 0.0, port.now()
        t_end = port.now() + ctx.flight_timeout(goal)
        while True:
            r = self.interrupted()
            if r:
                return r
            od, now = port.odometry(), port.now()
            who = above_blockers(od.position, od.position[2], goal[2], port.team(), rules)
            if who:
                held += now - t_last
                t_end += now - t_last
                if moving or shown is None:
                    ctx.goto(od.position, heading)
                    moving = False
                if shown != who:
                    ctx.info('holding the climb at (%.1f, %.1f, %.1f) for %s above' % (
                        od.position[0], od.position[1], od.position[2], ', '.join(who)))
                    shown = who
                if held > ctx.p.team.hold_timeout:
                    ctx.warn('climb blocked for %.0f s by %s' % (held, ', '.join(who)))
                    return 'failed'
            elif not moving:
                if not ctx.goto(goal, heading)[0]:
                    return 'failed'
                moving, shown = True, []
            elif ctx.arrived(goal):
                return None
            if now > t_end:
                return 'failed'
            t_last = now
            ctx.tick()

    def _leg(self, leg, heading, tol, each, held, detours=True, reach=None, may_yield=False):
        """One leg of :meth:`transfer`: a vertical one waits (hovers) while a claim is in its
        column (rule 4); a level one flies on while blocked to the last point R + H outside the
        blocking claims and holds there, or backs away from a claim it stands in (rule 5,
        coordination.level_leg), unless it can fly round them (coordination.detour: a via
        point, at most 3 per leg).  A vertical one held longer than team.yield_after by a working
        peer whose column it stands in backs away from it (rule 4c, coordination.yield_point;
        ``may_yield``) and returns 'yielded': the transfer plans its legs again from there.
        Blocked time counts toward team.hold_timeout."""
        from .coordination import column_blockers, deferring, detour, level_leg, yield_point
        ctx, port = self.ctx, self.ctx.port
        rules = ctx.team_rules()
        od = port.odometry()
        vertical = dist2(od.position, leg) < ctx.p.altitudes.arrive_tolerance
        cmd, shown, t_last = None, None, port.now()     # cmd: the point commanded now
        n_detours, t_held, back_to = 0, None, None
        t_end = port.now() + ctx.flight_timeout(leg)
        while True:
            r = self.interrupted() or (each() if each is not None else None)
            if r:
                return r
            od = port.odometry()
            now = port.now()
            peers = port.team()
            if vertical:
                # what is left of the move: a climb held at 4.95 m of 5 m for a peer hovering
                # on the 3 m layer under its start waited 180 s (full trial seed 1, session 11)
                who = column_blockers(leg, min(od.position[2], leg[2]),
                                      max(od.position[2], leg[2]), peers, rules)
                point = None
                t_held = (t_held if t_held is not None else now) if who else None
                back = yield_point(od.position, od.position[2], who, peers, rules) \
                    if who and may_yield and now - t_held > ctx.p.team.yield_after else None
                if back is not None:           # rule 4c: out of the working peer's column
                    ctx.info('yielding to %s: backing away to (%.1f, %.1f) at %.1f m' % (
                        ', '.join(who), back[0], back[1], od.position[2]))
                    held[0] += now - t_last
                    r = self._leg((back[0], back[1], od.position[2]), heading, None, each, held,
                                  False)
                    return r or 'yielded'
            else:
                ignore = deferring(ctx.index, self.path, ctx.target, peers, rules, od.position)
                who, xy = level_leg(od.position, leg, leg[2], peers, rules, reach, ignore)
                via = detour(od.position, leg, leg[2], who, peers, rules, ignore=ignore) \
                    if who and n_detours < 3 and detours else None
                if via is not None:            # round the blocking claims (at most 3 times)
                    n_detours += 1
                    ctx.info('round %s: via (%.1f, %.1f) at %.1f m' % (
                        ', '.join(who), via[0], via[1], leg[2]))
                    r = self._leg((via[0], via[1], leg[2]), heading, None, each, held, False,
                                  rules.radius + 0.5 * rules.hold)
                    if r:
                        return r
                    t_end += port.now() - now
                    cmd, shown, t_last = None, None, port.now()
                    continue
                # a backing away (a claim came within R + H/2) goes on to its point R + H out
                # whatever its step: with a 1 m step a claim 3.0-3.5 m away never moved it, and
                # stopped at R + H/2 it held 3.5 m from the claim; a peer's ALIGN that moves only
                # to R from it waited for it (full trial seed 1, session 11: 30 s, then the
                # brick was let go beside the wall)
                if not who:
                    back_to = None
                elif dist2(xy, od.position) >= 0.2 and dist2(xy, leg) >= dist2(od.position, leg):
                    back_to = xy
                elif back_to is not None and dist2(xy, od.position) < 0.2:
                    if dist2(od.position, back_to) > 0.15:
                        xy = back_to
                    else:
                        back_to = None
                # hovering, fly on only for a step worth it (the claims jitter with GPS noise)
                step = 0.2 if back_to is not None or cmd != 'hover' else 1.0
                point = None if not who or dist2(xy, od.position) < step else (xy[0], xy[1], leg[2])
            if who:
                held[0] += now - t_last
                t_end += now - t_last
                if point is None:
                    what = 'holding'
                elif dist2(point, leg) < dist2(od.position, leg):
                    what = 'flying on to (%.1f, %.1f)' % point[:2]
                else:
                    what = 'backing away to (%.1f, %.1f)' % point[:2]
                if point is None and cmd != 'hover':
                    ctx.goto(od.position, od.heading if cmd is not None else heading)
                    cmd = 'hover'
                elif point is not None and (not isinstance(cmd, tuple) or dist2(cmd, point) > 0.2):
                    ctx.goto(point, heading)
                    cmd = point
                msg = (what.split(' to ')[0], tuple(who))
                if shown != msg:
                    ctx.info('%s at (%.1f, %.1f, %.1f) for %s (%s leg)' % (
                        what, od.position[0], od.position[1], od.position[2], ', '.join(who),
                        'vertical' if vertical else 'level'))
                    shown = msg
                if held[0] > ctx.p.team.hold_timeout:
                    ctx.warn('transfer blocked for %.0f s by %s' % (held[0], ', '.join(who)))
                    return 'failed'
            else:
                if cmd != 'leg':
                    if not ctx.goto(leg, heading)[0]:
                        return 'failed'
                    if shown:
                        ctx.info('leg free: on to (%.1f, %.1f, %.1f)' % tuple(leg))
                    cmd, shown = 'leg', None
                elif ctx.arrived(leg, tol):
                    return None
            if now > t_end:
                return 'failed'
            t_last = now
            ctx.tick()

    def wait(self, cond, timeout, on_timeout):
        """Tick until cond() is truthy (returns None) or timeout [s] (returns on_timeout);
        PREEMPTED / HARD as :meth:`interrupted`."""
        t0 = self.ctx.port.now()
        while True:
            r = self.interrupted()
            if r:
                return r
            if cond():
                return None
            if timeout is not None and self.ctx.port.now() - t0 > timeout:
                return on_timeout
            self.ctx.tick()


def add_state(prefix, end, label, state, transitions):
    """Add ``state`` as ``label`` to the StateMachine being built (inside its ``with``): its path
    ``prefix/label``, the transitions ``end`` (common to the machine) updated by ``transitions``,
    only those of outcomes the state has."""
    state.path = '%s/%s' % (prefix, label)
    trans = dict(end, **transitions)
    own = state.get_registered_outcomes()
    smach.StateMachine.add(label, state, transitions={k: v for k, v in trans.items() if k in own})


def dist2(a, b):
    return math.hypot(a[0] - b[0], a[1] - b[1])


def dist3(a, b):
    return math.sqrt((a[0] - b[0]) ** 2 + (a[1] - b[1]) ** 2 + (a[2] - b[2]) ** 2)


def wrap(a):
    return math.remainder(a, 2.0 * math.pi)


def closest_axis_heading(brick_heading, current):
    """The heading along the brick's axis (brick_heading or +pi) closest to ``current`` [rad]."""
    a = wrap(brick_heading)
    b = wrap(brick_heading + math.pi)
    return a if abs(wrap(a - current)) <= abs(wrap(b - current)) else b


def _straight(a, b, heading, speed, dt=0.5, max_points=50):
    d = dist3(a, b)
    n = max(2, min(max_points, int(d / (speed * dt)) + 2))
    pts = [(tuple(a[i] + (b[i] - a[i]) * k / (n - 1) for i in range(3)), heading) for k in range(n)]
    return (max(dt, d / speed / (n - 1)) if d > 0 else dt, pts)
