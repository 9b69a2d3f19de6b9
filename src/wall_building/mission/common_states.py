"""States used by both sub-machines (ROS-free): the area lock of coordination.py."""
from .base import MissionState, dist2
from .coordination import (clear_point, deferring, in_the_way, lock_blockers, path_blockers,
                           tie_partners, work_top)


class AreaLock(MissionState):
    """Wait on the transit layer until no peer blocks working at ``ctx.target`` (coordination.py
    rule 6) nor the level leg there (rule 5: the lock is not held hovering on the way) for
    ``team.lock_confirm`` when a peer has a target within R (that peer has seen this UAV waiting
    before either takes the lock: the tie of rule 6 b); while refused, step out of the column a
    blocker will sweep (rule 7).  'free', or 'failed' after ``team.lock_timeout``
    (``team.place_lock_timeout`` in S12: the UAV holds a brick, which a failure lets go)."""

    def __init__(self, ctx):
        MissionState.__init__(self, ctx, ['free', 'failed'])

    def run(self):
        ctx = self.ctx
        p = ctx.p.team
        if ctx.target is None:
            return 'free'
        rules = ctx.team_rules()
        z = ctx.transit_altitude()
        band = (0.0, work_top(self.path, z, rules))                # rule 6 (c)
        t0 = t_free = ctx.port.now()
        shown, aside = None, None
        while True:
            r = self.interrupted()
            if r:
                return r
            peers = ctx.port.team()
            od = ctx.port.odometry()
            blockers = lock_blockers(ctx.index, ctx.target, peers, rules, band)
            ignore = deferring(ctx.index, self.path, ctx.target, peers, rules, od.position)
            blockers += [n for n in path_blockers(od.position, ctx.target, z, peers, rules,
                                                  ignore=ignore) if n not in blockers]
            now = ctx.port.now()
            if blockers:
                t_free = None
            elif t_free is None:
                t_free = now
            if not blockers and (now - t_free >= p.lock_confirm or
                                 not tie_partners(ctx.target, peers, rules)):
                if self.path.startswith('S10_') and \
                        dist2(od.position, ctx.target) > ctx.p.altitudes.arrive_tolerance:
                    # stepped aside (rule 7): back above the grasp target first, then ask again
                    # (ALIGN_GPS descends toward the brick from where the UAV is: seed 31, uav2
                    # descended from its aside point 2 m toward uav1)
                    r = self.transfer((ctx.target[0], ctx.target[1], z), od.heading)
                    if r in ('preempted', 'hard_failure'):
                        return r
                    aside, t_free = None, None
                    continue
                return 'free'
            if not blockers:
                ctx.tick()
                continue
            if blockers != shown:
                ctx.info('waiting for the area of (%.1f, %.1f): %s' % (
                    ctx.target[0], ctx.target[1], ', '.join(blockers)))
                shown = blockers
            way = in_the_way(od.position, z, blockers, peers, rules)
            if way and way != aside:
                aside = way
                r = self.step_aside(way, peers, rules, z)
                if r:
                    return r
            timeout = p.place_lock_timeout if self.path.startswith('S12_') else p.lock_timeout
            if ctx.port.now() - t0 > timeout:
                ctx.warn('area lock not obtained within %.0f s' % timeout)
                return 'failed'
            ctx.tick()

    def step_aside(self, way, peers, rules, z):
        """Level leg to a point R + H clear of the positions and targets of ``way`` (rule 7)."""
        ctx = self.ctx
        od = ctx.port.odometry()
        avoid = [q for n in way for q in (peers[n].position, peers[n].target) if q is not None]
        heading = getattr(ctx.item, 'place_heading', od.heading) if ctx.item is not None \
            else od.heading
        p = clear_point(ctx.target, heading, od.position, ctx.p.altitudes.wait_offset, [], avoid,
                        rules.radius + rules.hold, extra=(0.0, 1.0, 2.0, 3.0, 4.0, 5.0))
        ctx.info('out of the way of %s: to (%.1f, %.1f)' % (', '.join(way), p[0], p[1]))
        if getattr(ctx, 'place', None) and 'wait' in ctx.place:
            ctx.place['wait'] = p
        r = self.transfer((p[0], p[1], z), od.heading)
        return r if r in ('preempted', 'hard_failure') else None
