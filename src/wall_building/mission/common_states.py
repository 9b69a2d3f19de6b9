"""States used by both sub-machines (ROS-free): the area lock of coordination.py."""
from .base import MissionState
from .coordination import lock_blockers


class AreaLock(MissionState):
    """Wait at the transit altitude until no peer blocks working low at ``ctx.target``
    (coordination.py); 'free' or 'failed' after ``team.lock_timeout``."""

    def __init__(self, ctx):
        MissionState.__init__(self, ctx, ['free', 'failed'])

    def run(self):
        ctx = self.ctx
        p = ctx.p.team
        if ctx.target is None:
            return 'free'
        alts = {}
        if ctx.team_plan is not None:
            for name, plan in ctx.team_plan.uavs.items():
                alts[name] = (plan.index, plan.altitude)
        shown = [False]

        def free():
            blockers = lock_blockers(ctx.index, ctx.target, ctx.port.team(), alts, p.lock_radius,
                                     p.low_margin, ctx.transit_altitude())
            if blockers and not shown[0]:
                ctx.info('waiting for the area of (%.1f, %.1f): %s' % (ctx.target[0], ctx.target[1],
                                                                   ', '.join(blockers)))
                shown[0] = True
            return not blockers
        r = self.wait(free, p.lock_timeout, 'failed')
        if r == 'failed':
            ctx.warn('area lock not obtained within %.0f s' % p.lock_timeout)
        return r or 'free'
