"""The placing sub-machine's shared state base and helpers (mission/placing.py, place_check.py):
the brick held or dropped, the place spot gated against the plan, the flights by the team rules."""
import math

from .base import MissionState
from .coordination import clear_point
from .port import OPTFLOW, GPS, PlaceSpot
from .place_rules import along


class _PlaceState(MissionState):
    def holding(self):
        g = self.ctx.port.gripper()
        return g is not None and any(g.hall)

    def stopped(self):
        """PREEMPTED / HARD (interrupted), 'dropped' when the brick is lost, else None."""
        return self.interrupted() or (None if self.holding() else self.dropped())

    def dropped(self):
        """Count and report a brick lost before its release; returns 'dropped'."""
        ctx = self.ctx
        ctx.status.count('dropped')
        ctx.warn('S12: %s dropped before its release' % ctx.item.id)
        ctx.port.set_magnet(False)
        ctx.plan_state.report_place(ctx.item.id, False)
        return 'dropped'

    def spot(self, aim=True):
        """The latest place detection if it can belong to this brick's channel, else None.
        aim: a complete spot is moved to where the brick is aimed (``aim_gap`` after the left
        neighbour instead of the detector's ``spot_gap``, and past abandoned slots); False: as
        detected (the release check).

        The detector measures the free wall from the image's left (``PlaceSpot.heading`` points
        to the image's right); the spot is used only when that direction runs along the mapped
        channel from its start end (cos > 0.5: the detector's "left" is the channel's start;
        its sign is ill-defined when the channel lies across the camera's x axis) and when it
        lies within ``spot_gate`` of the planned place and ``spot_lateral_gate`` of the mapped
        channel line (GPS drift since the scan is allowed for; another channel is not)."""
        ctx = self.ctx
        s = ctx.port.place_spot()
        if s is None:
            return None
        it, pp = ctx.item, ctx.p.place
        skip = self.skipped() + pp.aim_gap - pp.spot_gap if aim else 0.0
        if skip != 0.0 and s.complete:
            # aim_gap, and the free spot after the row's last brick is the gap of abandoned slots
            # before this brick's own (PlanState.skipped_before)
            s = PlaceSpot((s.position[0] + skip * math.cos(it.place_heading),
                           s.position[1] + skip * math.sin(it.place_heading), s.position[2]),
                          s.heading, s.complete, s.stamp)
        rejected = ctx.place.setdefault('rejected', {'heading': set(), 'distance': set()})
        if math.cos(s.heading - it.place_heading) < 0.5:
            rejected['heading'].add(s.stamp)
            return None
        a = along(it.place_heading, s.position, it.place)
        lat = along(it.place_heading + 0.5 * math.pi, s.position, it.place)
        if abs(lat) > pp.spot_lateral_gate or not -pp.spot_gate <= a <= it.length + pp.spot_gate:
            rejected['distance'].add(s.stamp)
            ctx.place['rejected_last'] = (a, lat)
            return None
        return s

    def along_ok(self, s, od):
        """Whether complete place spot ``s`` measures along the channel: the body (odometry ``od``,
        the GPS frame like the spot) stands within ``spot_body_gate`` across its axis.  Seen from
        farther aside the row and the carried brick shadow the cross-sections the channel's start
        and the row's end are found from (full trial seed 4: 0.28 m aside, spots 0.29 m too far)."""
        return s.complete and abs(along(s.heading + 0.5 * math.pi, od.position, s.position)) <= \
            self.ctx.p.place.spot_body_gate

    def skipped(self):
        """[m] the abandoned slots' length right before this brick in its row
        (PlanState.skipped_before), 0 without a plan state."""
        ps = getattr(self.ctx, 'plan_state', None)
        return ps.skipped_before(self.ctx.item) if ps is not None else 0.0

    def leave_optflow(self):
        """Back to the GPS estimator if DESCEND flew its blind part on the optic flow."""
        fw = self.ctx.place.get('frame')
        if fw is not None and fw.active == OPTFLOW:
            self.ctx.port.set_estimator(GPS)
            fw.use(GPS)

    def rejections(self):
        r = self.ctx.place.get('rejected', {})
        last = self.ctx.place.get('rejected_last')
        return '%d place detections with the wrong heading, %d too far from the plan%s' % (
            len(r.get('heading', ())), len(r.get('distance', ())),
            ' (the last %+.2f m along, %+.2f m across from the planned place)' % last if last else '')

    def fly(self, goal, heading, tol=None, watch=True):
        """A transfer by the team rules (MissionState.transfer); None, 'dropped', 'failed' or
        PREEMPTED / HARD."""
        each = (lambda: None if self.holding() else self.dropped()) if watch else None
        return self.transfer(goal, heading, tol, each)


def other_channels(ctx):
    """[(start, end)] (x, y) [m] of the mapped channels other than this UAV's (the places the
    other UAVs work at)."""
    m = ctx.port.arena_map()
    own = ctx.item.channel if ctx.item is not None else None
    out = []
    for i, ch in enumerate(getattr(m, 'channels', None) or ()):
        if i != own:
            out.append((tuple(ch.point(-0.5 * ch.length)), tuple(ch.point(0.5 * ch.length))))
    return out


def wait_position(item, uav_xy, offset, avoid=(), clearance=0.0):
    """(x, y) ``offset`` [m] beside the item's place, perpendicular to the channel, on the side of
    ``uav_xy`` unless that side is closer than ``clearance`` to a segment of ``avoid`` (another
    UAV's channel: coordination rule 7), then the other side, then farther out."""
    return clear_point(item.place, item.place_heading, uav_xy, offset, avoid, (), clearance)
