"""The placing's release check and its failure exit (S12 CHECK, DISCARD; mission/placing.py)."""
from .base import HARD, PREEMPTED, dist2
from ..arena import constants as K
from .grasping import BRICK_TYPE
from .port import DET_OFF, DET_PLACE
from .place_rules import along, check_height, check_verdict, check_viewpoint
from .placing_base import _PlaceState


class CheckPlace(_PlaceState):
    """Did the brick stay?  The detector's automatic mask uncovers the pixels of the brick let go
    (docs/detectors.md "The automatic mask"), so it sees the placed brick.  The detector is asked
    for the shortest (RED) brick's spot on the same layer (the same request otherwise: the mask is
    kept); the UAV climbs quickly to ``check_height`` and moves back along the channel to
    ``check_viewpoint`` (the front leg's shadow hides the wall under the body).  ``check_frames``
    complete spots vote: the free wall must begin ahead of where the brick was let go (stayed: L/2
    ahead; bounced: L/2 behind, where the brick should lie; ``stay_margin`` is the middle).  The
    spot and the release position are both in the GPS frame, which moves ~0.06 m/s in the sim
    (control.yaml gps), so the check is done at once (~2 s).  No complete spot (a long brick
    beyond the view at the place height, the layer full in view) counts as stayed, logged as
    unconfirmed.  Then up to ``place_height``."""

    OUTCOMES = ['placed', 'bad_place']

    def run(self):
        ctx = self.ctx
        port, pp, it = ctx.port, ctx.p.place, ctx.item
        h = it.place_heading
        rel = ctx.place['release_xy']                 # in the placing frame (FrameWatch)
        fw = ctx.place['frame']
        port.set_detector(DET_PLACE, channel=it.channel, layer=it.layer, carried=BRICK_TYPE['RED'],
                          heading=h)
        check_len = K.BRICK_TYPES['RED'].length
        surface = it.place[2] - 0.1
        z = min(check_height(surface, it.length, ctx.place['heading'], h, pp),
                ctx.p.altitudes.place_height)
        # up first (vertically), then back along the channel to the viewpoint; quickly: the GPS
        # frame moves
        port.set_constraints(ctx.p.grasp.transfer_constraints)
        od = port.odometry()
        up = (od.position[0], od.position[1], max(z, od.position[2]))
        ctx.goto(up, ctx.place['heading'])
        r = self.wait(lambda: port.odometry().position[2] >= up[2] - 0.03, ctx.flight_timeout(up),
                      None)
        if r:
            return r
        v = check_viewpoint(rel, it.length, h, pp)
        goal = fw.to_gps((v[0], v[1], up[2]))
        ctx.goto(goal, ctx.place['heading'])
        r = self.wait(lambda: dist2(port.odometry().position, goal) < 0.05,
                      ctx.flight_timeout(goal), None)
        if r:
            return r
        t_last = port.now()
        votes = []

        def enough():
            nonlocal t_last
            s = self.spot(aim=False)
            if s is not None and s.stamp > t_last:
                t_last = s.stamp
                # (every complete spot: the check does not align across, the body stands up to
                # ~0.2 m beside the axis as the placing frame moved; place.spot_body_gate would
                # leave a bounced brick without votes, taken as placed)
                if s.complete:
                    votes.append(along(h, fw.to_placing(s.position[:2]), rel) - pp.spot_gap -
                                 0.5 * check_len)
            return len(votes) >= pp.check_frames
        # (the spot is after the last brick in view, detection.yaml place.after_last_run: an
        # abandoned slots' gap before this brick does not hide where the free wall begins)
        r = self.wait(enough, pp.check_timeout, 'timeout')
        if r in (PREEMPTED, HARD):
            return r
        verdict = check_verdict(votes, pp.stay_margin, pp.check_dead_zone, pp.check_min_bounced,
                                it.length)
        stayed = verdict != 'bounced'
        ctx.place['check'] = votes
        od = port.odometry()
        goal = (od.position[0], od.position[1], max(ctx.p.altitudes.place_height, od.position[2]))
        ctx.goto(goal, ctx.place['heading'])
        r = self.wait(lambda: ctx.arrived(goal), ctx.flight_timeout(goal), None)
        if r:
            return r
        port.set_detector(DET_OFF)
        ctx.target = None
        free = ', '.join('%.2f' % v for v in votes)
        if not stayed:
            ctx.status.count('bounced')
            ctx.warn('S12: %s did not stay on the wall (free wall begins %s m from where it was '
                     'let go)' % (it.id, free))
            ctx.plan_state.report_place(it.id, False)
            return 'bad_place'
        if not votes:
            ctx.warn('S12: no complete place detection after the release (%s): %s taken as placed, '
                     'unconfirmed' % (self.rejections(), it.id))
        elif verdict == 'unconfirmed':
            ctx.warn('S12: the free wall begins %s m from where %s was let go, within the GPS '
                     'frame\'s motion of the middle: taken as placed, unconfirmed' % (free, it.id))
        ctx.status.count('placed')
        ctx.plan_state.report_place(it.id, True)
        ctx.info('S12: placed %s (free wall begins %s m after where it was let go)' % (it.id, free))
        return 'placed'


class Discard(_PlaceState):
    """A placing failure with the brick still held: let it go at the wait position beside the
    wall (not over the channel), report the brick to be planned again."""

    OUTCOMES = ['failed']

    def run(self):
        ctx = self.ctx
        port = ctx.port
        w = ctx.place.get('wait') if getattr(ctx, 'place', None) else None
        if w is not None and self.holding():
            od = port.odometry()
            r = self.fly((w[0], w[1], ctx.transit_altitude()), od.heading, watch=False)
            if r in (PREEMPTED, HARD):
                return r
        port.set_magnet(False)
        port.set_detector(DET_OFF)
        ctx.target = None
        ctx.plan_state.report_place(ctx.item.id, False)
        ctx.status.count('dropped')
        ctx.warn('S12: placing %s failed: brick let go beside the wall' % ctx.item.id)
        return 'failed'
