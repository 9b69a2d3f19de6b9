"""The mission state machine of one UAV, S1-S12 (paper Sec. 4.1, Fig. 6), ROS-free.

    scanner (UAV1):  S1 -> S2 -> S5 -> S6 -> S7 -> S9 -> S10 -> S12 -> S7 ... -> S8
    others:          S1 -> S3 -> [S4 UAV2 when strategy.uav2_waits] -> S2 -> S6 -> S7 ...

S7 no brick left -> S8 (land at the take-off position).  S9 check failed -> S8.  S10 failed or
abandoned -> S7 (the plan offers the next brick; the grasp position is banned).  S12 dropped or
badly placed -> S11 (the same brick again) -> S9.  Soft failures of S5, S6 and S12 land at home
(S8); a hard failure anywhere (lost estimator, attitude error, crashed / emergency-landing UAV)
ends in ELAND: an emergency landing where the UAV is.  Outcomes: landed, elanded, preempted.
"""

from ..planning.plan_state import PlanState
from ..planning.task_split import split_tasks
from .base import HARD, PREEMPTED, MissionContext, MissionState
from .coordination import finished_channels
from .grasping import grasping_machine
from .placing import placing_machine
from .port import DET_OFF, DET_SCAN
from .smach_compat import smach


class Prepare(MissionState):
    """S1: wait for the start signal with the UAV landed and its systems answering."""

    def __init__(self, ctx):
        MissionState.__init__(self, ctx, ['scanner', 'builder'])

    def run(self):
        ctx = self.ctx
        port = ctx.port
        r = self.wait(lambda: port.uav_status() is not None and port.odometry() is not None and
                      (port.start_requested() or not ctx.p.strategy.wait_start), None, None)
        if r:
            return r
        port.set_detector(DET_OFF)
        return 'scanner' if ctx.name == ctx.p.strategy.scanner else 'builder'


class Takeoff(MissionState):
    """S2."""

    def __init__(self, ctx):
        MissionState.__init__(self, ctx, ['scan', 'plan', 'failed'])

    def run(self):
        ctx = self.ctx
        port = ctx.port
        st = port.uav_status()
        if st.state == 'LANDED':
            ok, msg = port.takeoff()
            if not ok:
                ctx.warn('S2: take-off refused: %s' % msg)
                return 'failed'
        od = port.odometry()
        ctx.home = tuple(od.position)
        r = self.wait(lambda: port.uav_status().state == 'FLYING', ctx.p.timing.takeoff_timeout,
                      'failed')
        if r:
            return r
        port.set_constraints(ctx.p.grasp.transfer_constraints)
        return 'scan' if ctx.name == ctx.p.strategy.scanner else 'plan'


class WaitMap(MissionState):
    """S3: wait for the map shared by the scanning UAV (strategy.scanner).  Fails (soft: the UAV
    stays or lands at home) after ``timing.map_timeout`` (0 = no limit) or when the scanner has
    given up without a map: landed, or gone after having been seen, for ``timing.map_grace`` [s]
    (the relay's latched map may still be on its way) - otherwise a failed scan would leave the
    builders waiting for the rest of the trial."""

    def __init__(self, ctx):
        MissionState.__init__(self, ctx, ['map', 'wait_finish', 'failed'])

    def run(self):
        ctx = self.ctx
        t = ctx.p.timing.map_timeout
        scanner = ctx.p.strategy.scanner
        seen, since = [False], [None]

        def done():
            if ctx.port.arena_map() is not None:
                return True
            peer = ctx.port.team().get(scanner)
            if peer is not None and peer.alive and not peer.landed:
                seen[0] = True
            gave_up = peer is not None and (peer.landed or (seen[0] and not peer.alive))
            if not gave_up:
                since[0] = None
                return False
            since[0] = ctx.port.now() if since[0] is None else since[0]
            return ctx.port.now() - since[0] > ctx.p.timing.map_grace
        r = self.wait(done, t if t > 0 else None, 'failed')
        if r == 'failed':
            ctx.warn('S3: no map after %.0f s' % t)
        if r:
            return r
        if ctx.port.arena_map() is None:
            ctx.warn('S3: the scanning UAV %s gave up without a map (%s)' % (
                scanner, 'landed' if ctx.port.team()[scanner].landed else 'gone'))
            return 'failed'
        if ctx.p.strategy.uav2_waits and ctx.index == 1:
            return 'wait_finish'
        return 'map'


class WaitFinish(MissionState):
    """S4 (strategy.uav2_waits): wait until every other UAV has landed or stopped responding
    (its heartbeat, Sec. 4.2)."""

    def __init__(self, ctx):
        MissionState.__init__(self, ctx, ['go'])

    def run(self):
        ctx = self.ctx
        seen = set()

        def finished():
            team = ctx.port.team()
            for name, peer in team.items():
                if peer.alive and not peer.landed:
                    seen.add(name)
                    return False
            return bool(seen) or not team
        r = self.wait(finished, None, None)
        return r or 'go'


class Scanning(MissionState):
    """S5: fly the coverage path (planning.scan_planner) and build / share the map; skipped when
    the map is already known (a restart, a given map) or strategy.scan is false."""

    def __init__(self, ctx, scan_params=None):
        MissionState.__init__(self, ctx, ['map', 'failed'])
        self.scan_params = scan_params

    def run(self):
        ctx = self.ctx
        port = ctx.port
        if port.arena_map() is not None:
            return 'map'
        if not ctx.p.strategy.scan:
            ctx.warn('S5: scanning disabled and no map given')
            return 'failed'
        border = port.arena_border()
        if border is None:
            ctx.warn('S5: the arena border is unknown: cannot plan the scan')
            return 'failed'
        from ..planning.scan_planner import plan_scan
        od = port.odometry()
        try:
            plan = plan_scan(border, self.scan_params, start=tuple(od.position[:2]))
        except ValueError as err:
            ctx.warn('S5: scan planning failed: %s' % err)
            return 'failed'
        dt = plan.params.dt
        _, xyz, hs = plan.sample(dt)
        pts = [((float(x), float(y), float(z)), float(h)) for (x, y, z), h in zip(xyz, hs)]
        r = self.fly_to(pts[0][0], pts[0][1])
        if r:
            return r
        n = ctx.p.strategy.scan_attempts
        for k in range(1, n + 1):
            # a map refused (e.g. a channel's walls not seen: full trial seed 1, session 11, "only
            # 3 wall clusters", every UAV landed at t = 238 s) flies the path again, back from its
            # end: the detection map keeps what the first pass saw and adds the second's
            port.set_detector(DET_SCAN)
            ok, msg = port.trajectory(dt, pts)
            if not ok:
                ctx.warn('S5: scan trajectory refused: %s' % msg)
                return 'failed'
            ctx.predicted = (dt, pts[::10])
            end = pts[-1][0]
            r = self.wait(lambda: ctx.arrived(end, 1.0), dt * len(pts) + ctx.p.timing.goto_margin,
                          None)
            if r:
                return r
            port.set_detector(DET_OFF)
            m, msg = port.build_map()
            if m is not None:
                return 'map'
            if k < n:
                ctx.warn('S5: no map after scan %d of %d (%s): scanning again' % (k, n, msg))
                pts = pts[::-1]
        ctx.warn('S5: no map: %s' % msg)
        return 'failed'

    def fly_to(self, goal, heading):
        ctx = self.ctx
        if not ctx.goto(goal, heading)[0]:
            return 'failed'
        return self.wait(lambda: ctx.arrived(goal, 0.5), ctx.flight_timeout(goal), 'failed')


class AssignPlan(MissionState):
    """S6: the deterministic split of the shared map (planning.task_split), this UAV's plan
    resumed from its state file (planning.plan_state)."""

    def __init__(self, ctx):
        MissionState.__init__(self, ctx, ['planned', 'failed'])

    def run(self):
        ctx = self.ctx
        m = ctx.port.arena_map()
        if m is None:
            return 'failed'
        try:
            ctx.team_plan = split_tasks(m, ctx.split_params)
            plan = ctx.team_plan.uavs[ctx.name]
            n = ctx.p.strategy.max_items
            if n:
                plan.items = plan.items[:n]
            ctx.plan = plan
            ctx.plan_state = PlanState.resume(plan, ctx.plan_path, **ctx.plan_state_kw)
        except (ValueError, KeyError) as err:
            ctx.warn('S6: no plan: %s' % err)
            return 'failed'
        for w in ctx.plan_state.warnings:
            ctx.warn(w)
        ctx.info('S6: channel %d, %d bricks, altitude %.1f m, stack part %s'
                 % (plan.channel, len(plan.items), plan.altitude, plan.part))
        return 'planned'


class AssignNext(MissionState):
    """S7: the next brick of the plan (PlanState.next_item); bricks waiting for other channels
    (ORANGE) are waited for while the other UAVs work."""

    def __init__(self, ctx):
        MissionState.__init__(self, ctx, ['brick', 'done'])

    def run(self):
        ctx = self.ctx
        ps = ctx.plan_state
        ctx.target = None
        while True:
            r = self.interrupted()
            if r:
                return r
            fin = finished_channels(ctx.port.team(), ctx.team_plan)
            it = ps.next_item(ctx.port.now(), fin)
            if it is not None:
                ctx.item = it
                ctx.status.item = it.id
                return 'brick'
            if not ps.blocked(fin):
                ctx.status.item = ''
                ctx.info('S7: plan finished')
                return 'done'
            ctx.tick()


class AssignCurrent(MissionState):
    """S11: the same brick again (after a drop or a bad placement); next_item returns it while it
    is pending, else (abandoned after too many failures) the next one."""

    def __init__(self, ctx):
        MissionState.__init__(self, ctx, ['brick', 'done'])

    def run(self):
        ctx = self.ctx
        it = ctx.plan_state.next_item(ctx.port.now(), finished_channels(ctx.port.team(),
                                                                        ctx.team_plan))
        if it is None:
            return 'done'
        ctx.item = it
        ctx.status.item = it.id
        return 'brick'


class CheckUav(MissionState):
    """S9: cameras, depth and altimeter streams alive, gripper answering, battery above the
    threshold (Sec. 4.1)."""

    def __init__(self, ctx):
        MissionState.__init__(self, ctx, ['ok', 'failed'])

    def run(self):
        ctx = self.ctx
        c = ctx.p.check
        h = ctx.port.health()
        bad = []
        if h is None:
            bad.append('no health information')
        else:
            for what, age in (('colour camera', h.colour_age), ('depth camera', h.depth_age),
                              ('altimeter', h.altimeter_age)):
                if not age <= c.stream_timeout:
                    bad.append('%s silent (%.1f s)' % (what, age))
            if not h.gripper_ok:
                bad.append('gripper not answering')
            if not h.battery_voltage >= c.min_battery_voltage:
                bad.append('battery %.2f V < %.2f V' % (h.battery_voltage, c.min_battery_voltage))
        if bad:
            ctx.warn('S9: UAV check failed: %s' % '; '.join(bad))
            return 'failed'
        return 'ok'


class Land(MissionState):
    """S8: land at the take-off position."""

    def __init__(self, ctx):
        MissionState.__init__(self, ctx, ['landed'])

    def run(self):
        ctx = self.ctx
        port = ctx.port
        ctx.target = None
        port.set_magnet(False)
        port.set_detector(DET_OFF)
        port.set_estimator('GPS')
        st = port.uav_status()
        if st.state != 'LANDED' and st.flying_normally and ctx.home is not None:
            # home on the transit layer by the team rules first (a UAV done with its plan crossed
            # a working peer's layer on its way down: mission plant, seed 41, 0.65 m apart), then
            # down; a refused or blocked flight goes straight to land_home
            od = port.odometry()
            heading = od.heading if od is not None else 0.0
            r = self.transfer((ctx.home[0], ctx.home[1], ctx.transit_altitude()), heading)
            if r in (PREEMPTED,):
                return r
        if port.uav_status().state != 'LANDED':
            ok, msg = port.land_home()
            if not ok:
                ctx.warn('S8: land_home refused (%s): landing here' % msg)
                port.hover()
                ok, msg = port.eland()
        r = self.wait(lambda: port.uav_status().state in ('LANDED', 'CRASHED'),
                      ctx.p.timing.land_timeout, 'landed')
        ctx.info('S8: landed')
        return r if r in (PREEMPTED,) else 'landed'

    def interrupted(self):            # landing must not be interrupted by a hard-failure check
        if self.preempt_requested() or self.ctx.port.shutdown_requested():
            self.service_preempt()
            return PREEMPTED
        return None


class Eland(Land):
    """Hard failure: emergency landing where the UAV is."""

    def __init__(self, ctx):
        MissionState.__init__(self, ctx, ['elanded'])

    def run(self):
        ctx = self.ctx
        port = ctx.port
        ctx.target = None
        port.set_magnet(False)
        st = port.uav_status()
        if st is not None and st.state not in ('LANDED', 'CRASHED', 'ELAND'):
            port.eland()
        r = self.wait(lambda: port.uav_status().state in ('LANDED', 'CRASHED'),
                      ctx.p.timing.land_timeout, 'elanded')
        return r if r in (PREEMPTED,) else 'elanded'


def mission_machine(ctx, scan_params=None):
    """The top-level StateMachine of one UAV (module docstring)."""
    sm = smach.StateMachine(outcomes=['landed', 'elanded', PREEMPTED])
    end = {HARD: 'ELAND', PREEMPTED: PREEMPTED}

    def add(label, state, transitions):
        if isinstance(state, MissionState):
            state.path = label
        trans = dict(end, **transitions)
        own = state.get_registered_outcomes()
        smach.StateMachine.add(label, state, transitions={k: v for k, v in trans.items() if k in own})
    with sm:
        add('S1_PREPARE', Prepare(ctx), {'scanner': 'S2_TAKEOFF', 'builder': 'S3_WAIT_MAP'})
        add('S2_TAKEOFF', Takeoff(ctx), {'scan': 'S5_SCANNING', 'plan': 'S6_ASSIGN_PLAN',
                                         'failed': 'S8_LAND'})
        add('S3_WAIT_MAP', WaitMap(ctx), {'map': 'S2_TAKEOFF', 'wait_finish': 'S4_WAIT_FINISH',
                                          'failed': 'S8_LAND'})
        add('S4_WAIT_FINISH', WaitFinish(ctx), {'go': 'S2_TAKEOFF'})
        add('S5_SCANNING', Scanning(ctx, scan_params), {'map': 'S6_ASSIGN_PLAN', 'failed': 'S8_LAND'})
        add('S6_ASSIGN_PLAN', AssignPlan(ctx), {'planned': 'S7_ASSIGN_NEXT', 'failed': 'S8_LAND'})
        add('S7_ASSIGN_NEXT', AssignNext(ctx), {'brick': 'S9_CHECK_UAV', 'done': 'S8_LAND'})
        add('S9_CHECK_UAV', CheckUav(ctx), {'ok': 'S10_GRASPING', 'failed': 'S8_LAND'})
        add('S10_GRASPING', grasping_machine(ctx), {'grasped': 'S12_PLACING',
                                                    'failed': 'S7_ASSIGN_NEXT',
                                                    'abandoned': 'S7_ASSIGN_NEXT'})
        add('S11_ASSIGN_CURRENT', AssignCurrent(ctx), {'brick': 'S9_CHECK_UAV', 'done': 'S8_LAND'})
        add('S12_PLACING', placing_machine(ctx), {'placed': 'S7_ASSIGN_NEXT',
                                                  'dropped': 'S11_ASSIGN_CURRENT',
                                                  'bad_place': 'S11_ASSIGN_CURRENT',
                                                  'failed': 'S11_ASSIGN_CURRENT'})
        add('S8_LAND', Land(ctx), {'landed': 'landed'})
        add('ELAND', Eland(ctx), {'elanded': 'elanded'})
    return sm


def build_mission(port, params, **ctx_kw):
    """(StateMachine, MissionContext) of one UAV; ctx_kw: MissionContext keywords (uav_names,
    split_params, plan_state_kw, plan_path, log) and scan_params."""
    scan_params = ctx_kw.pop('scan_params', None)
    ctx = MissionContext(port, params, **ctx_kw)
    return mission_machine(ctx, scan_params), ctx


__all__ = ['build_mission', 'mission_machine']
