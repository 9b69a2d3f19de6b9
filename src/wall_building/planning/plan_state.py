"""Execution state of one UAV's brick plan (paper Sec. 4.1, states S7, S10, S11, S12), ROS-free,
persisted to a YAML file so that a restarted mission resumes with the bricks already placed.

Rules:
* ``next_item``: the brick being handled (grasped, or dropped / badly placed: "the same brick
  again", S11) first; else the first pending brick of the plan that is eligible (a layer-2 brick
  once the layer-1 bricks of its channel are done; an ORANGE brick once its ``after_channels``
  are finished) and not deferred; a brick whose grasp failed is deferred ("next brick of the
  plan", S7) until some brick is placed, or until nothing else is eligible.
* ``grasp_target``: the first grasp candidate of the colour in the UAV's stack part that was
  neither used by a successful grasp nor banned; a failed grasp bans its candidate for
  ``ban_time`` [s].  When every remaining candidate is banned, the one whose ban ends first is
  returned; when all are used, the part is searched again from its start.
* A brick that failed ``max_attempts`` times (grasp or placement failures) is abandoned.

Times ``now`` [s] are in the caller's clock (the mission's ROS time); bans are stored as
absolute times of that clock.
"""
import math
import os
import tempfile

import yaml

FILE_VERSION = 1
PENDING, PLACED, ABANDONED = 'pending', 'placed', 'abandoned'


class GraspTarget:
    """Where to grasp: candidate index, x, y [m], heading [rad], altitude [m] of the transfer
    flight, colour; banned is True when only banned candidates were left."""
    __slots__ = ('index', 'x', 'y', 'heading', 'altitude', 'colour', 'banned')

    def __init__(self, index, x, y, heading, altitude, colour, banned=False):
        self.index, self.x, self.y, self.heading = index, x, y, heading
        self.altitude, self.colour, self.banned = altitude, colour, banned

    def __repr__(self):
        return 'GraspTarget(%s #%d at (%.2f, %.2f)%s)' % (self.colour, self.index, self.x, self.y,
                                                           ' banned' if self.banned else '')


class PlanState:
    """State of a UavPlan's execution.

    :param plan: the UavPlan (task_split.split_tasks(...).uavs[name])
    :param ban_time: [s] how long a candidate whose grasp failed is avoided (> 0)
    :param max_attempts: failures of a brick before it is abandoned (>= 1)
    :param path: YAML file written after every change ('' or None: not persisted)"""

    def __init__(self, plan, ban_time=30.0, max_attempts=5, path=None):
        if not ban_time > 0.0:
            raise ValueError('ban_time must be > 0 s, got %r' % ban_time)
        if int(max_attempts) < 1:
            raise ValueError('max_attempts must be >= 1, got %r' % max_attempts)
        self.plan, self.ban_time, self.max_attempts = plan, float(ban_time), int(max_attempts)
        self.path = path or None
        self.status = {it.id: PENDING for it in plan.items}
        self.attempts = {it.id: 0 for it in plan.items}
        self.deferred = set()
        self.current = None          # id of the brick being handled (held or to be re-grasped)
        self.holding = False
        self.used = {c: set() for c in plan.candidates}
        self.bans = {}               # (colour, index) -> until [s]
        self.events = []             # bounded log of notable events (strings)
        self.warnings = []

    # --- queries ----------------------------------------------------------------------------
    def _log(self, text):
        self.events.append(text)
        del self.events[:-200]

    def pending(self):
        return [it for it in self.plan.items if self.status[it.id] == PENDING]

    @property
    def done(self):
        return not self.pending()

    def channels_done(self):
        """Channels of this plan with no pending brick."""
        chans = {it.channel for it in self.plan.items}
        return {c for c in chans if all(self.status[it.id] != PENDING
                                        for it in self.plan.items if it.channel == c)}

    def eligible(self, item, finished_channels=()):
        """True when item may be started (layer rule, ORANGE prerequisites)."""
        if self.status[item.id] != PENDING:
            return False
        # a row is filled in order from the channel's start: the place detector puts any brick
        # into the leftmost free slot, so a later brick of the row would take this one's slot
        if any(self.status[o.id] == PENDING for o in self.plan.items
               if o.channel == item.channel and o.layer == item.layer and o.slot < item.slot):
            return False
        if item.layer > 1 and any(self.status[o.id] == PENDING for o in self.plan.items
                                  if o.channel == item.channel and o.layer < item.layer):
            return False
        finished = set(finished_channels) | self.channels_done()
        return set(item.after_channels) <= finished

    def skipped_before(self, item):
        """[m] along the channel from the start of the leftmost of the abandoned slots right
        before ``item`` in its row (same channel and layer), to item's start; 0.0 when the slot
        before it is placed or pending (or there is none).  The place detector finds the free spot
        after the last brick in view (detection.yaml ``place.after_last_run``), which is then that
        many metres before item's slot (the gap abandoned bricks leave).  A brick placed after the
        gap ends it: the spot after it is the next brick's own.  (Session 12 let a placed brick
        continue the gap, for the leftmost free spot the detector gave then; full trial seed 3:
        the detector saw the spot after the placed brick, the brick went 1.4 m past its slot.)"""
        row = sorted((o for o in self.plan.items if o.channel == item.channel and o.layer == item.layer),
                     key=lambda o: o.slot)
        first = None
        for o in reversed([o for o in row if o.slot < item.slot]):
            if self.status[o.id] != ABANDONED:
                break
            first = o
        if first is None:
            return 0.0
        u = (math.cos(item.place_heading), math.sin(item.place_heading))

        def start(o):
            return o.place[0] * u[0] + o.place[1] * u[1] - 0.5 * o.length
        return max(0.0, start(item) - start(first))

    def next_item(self, now=None, finished_channels=()):
        """The PlanItem to work on, or None (plan done, or only blocked bricks left: see
        ``blocked``).  finished_channels: channels other UAVs finished (or gave up)."""
        if self.current is not None and self.status[self.current] == PENDING:
            return self.plan.item(self.current)
        ok = [it for it in self.plan.items if self.eligible(it, finished_channels)]
        fresh = [it for it in ok if it.id not in self.deferred]
        return (fresh or ok or [None])[0]

    def blocked(self, finished_channels=()):
        """Pending bricks that are not eligible yet."""
        return [it for it in self.pending() if not self.eligible(it, finished_channels)]

    def grasp_target(self, item, now, avoid=(), radius=0.0):
        """GraspTarget for item's colour at time now [s] (see the module docstring), never within
        ``radius`` [m] of a point of ``avoid`` [(x, y)] (e.g. where a UAV came down); None when no
        candidate is left."""
        colour = item.colour
        cands = self.plan.candidates.get(colour, [])
        if not cands:
            return None
        used = self.used.setdefault(colour, set())
        if len(used) >= len(cands):
            used.clear()
            self._log('stack part of %s exhausted: searching it again' % colour)
        free = [j for j in range(len(cands)) if j not in used and
                all(math.hypot(cands[j][0] - a[0], cands[j][1] - a[1]) >= radius for a in avoid)]
        if not free:
            return None
        open_ = [j for j in free if self.bans.get((colour, j), -1e300) <= now]
        banned = not open_
        j = open_[0] if open_ else min(free, key=lambda k: (self.bans[(colour, k)], k))
        x, y = cands[j]
        return GraspTarget(j, x, y, self.plan.grasp_heading[colour], self.plan.altitude, colour,
                           banned)

    # --- reports ----------------------------------------------------------------------------
    def _fail(self, item_id, why):
        self.attempts[item_id] += 1
        if self.attempts[item_id] >= self.max_attempts:
            self.status[item_id] = ABANDONED
            self.deferred.discard(item_id)
            if self.current == item_id:
                self.current, self.holding = None, False
            self._log('%s abandoned after %d failures (%s)' % (item_id, self.attempts[item_id], why))

    def report_grasp(self, item_id, ok, now, index):
        """Result of a grasp of item_id at candidate index (GraspTarget.index) at time now [s]."""
        item = self.plan.item(item_id)
        if ok:
            self.used.setdefault(item.colour, set()).add(int(index))
            self.current, self.holding = item_id, True
            self.deferred.discard(item_id)
        else:
            self.bans[(item.colour, int(index))] = float(now) + self.ban_time
            self.current, self.holding = None, False
            self.deferred.add(item_id)
            self._fail(item_id, 'grasp failed at %s #%d' % (item.colour, index))
        self.save()

    def report_no_target(self, item_id):
        """No grasp position for item's colour (e.g. every candidate next to a landed UAV): a
        failure of the brick (abandoned after ``max_attempts`` like any other, so the row goes
        on without it); no candidate is banned."""
        item = self.plan.item(item_id)
        self.current, self.holding = None, False
        self.deferred.add(item_id)
        self._fail(item_id, 'no grasp position for %s' % item.colour)
        self.save()

    def report_place(self, item_id, ok):
        """Result of a placement: ok, or the brick was dropped / badly placed (the same brick is
        planned again)."""
        self.plan.item(item_id)
        self.holding = False
        if ok:
            self.status[item_id] = PLACED
            self.current = None
            self.deferred.clear()
        else:
            self.current = item_id
            self._fail(item_id, 'dropped or badly placed')
        self.save()

    def mark_placed(self, item_id):
        """Record a brick known to be in place (e.g. from an earlier run)."""
        self.status[self.plan.item(item_id).id] = PLACED
        if self.current == item_id:
            self.current, self.holding = None, False
        self.save()

    def progress(self):
        """{'placed': [ids], 'abandoned': [ids], 'current': id or '', 'remaining': n}."""
        return {'placed': [i for i, s in self.status.items() if s == PLACED],
                'abandoned': [i for i, s in self.status.items() if s == ABANDONED],
                'current': self.current or '', 'remaining': len(self.pending())}

    # --- persistence ------------------------------------------------------------------------
    def to_dict(self):
        return {'version': FILE_VERSION, 'uav': self.plan.uav,
                'map_fingerprint': self.plan.map_fingerprint,
                'placed': [i for i, s in self.status.items() if s == PLACED],
                'abandoned': [i for i, s in self.status.items() if s == ABANDONED],
                'attempts': {i: n for i, n in self.attempts.items() if n},
                'current': self.current, 'holding': bool(self.holding),
                'deferred': sorted(self.deferred),
                'used': {c: sorted(v) for c, v in sorted(self.used.items()) if v},
                'bans': [{'colour': c, 'index': j, 'until': float(t)}
                         for (c, j), t in sorted(self.bans.items())]}

    def save(self, path=None):
        """Write the state atomically to path (default self.path; nothing when neither is set)."""
        path = path or self.path
        if not path:
            return
        d = os.path.dirname(os.path.abspath(path))
        os.makedirs(d, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix='.plan_', dir=d)
        try:
            with os.fdopen(fd, 'w') as f:
                yaml.safe_dump(self.to_dict(), f, sort_keys=False)
            os.replace(tmp, path)
        except BaseException:
            if os.path.exists(tmp):
                os.unlink(tmp)
            raise

    @classmethod
    def resume(cls, plan, path, **kw):
        """PlanState for plan, restored from path when the file exists: placed and abandoned
        bricks and attempts are kept by id; the grasp bookkeeping (used candidates, bans) only
        when the map fingerprint is unchanged.  Ids not in the plan are reported in warnings.
        Raises ValueError for a file of another UAV or format."""
        st = cls(plan, path=path, **kw)
        if not path or not os.path.exists(path):
            return st
        with open(path) as f:
            d = yaml.safe_load(f) or {}
        if not isinstance(d, dict) or d.get('version') != FILE_VERSION:
            raise ValueError('%s: not a plan state file of version %d' % (path, FILE_VERSION))
        if d.get('uav') != plan.uav:
            raise ValueError('%s: plan state of %r, not of %r' % (path, d.get('uav'), plan.uav))
        for key, status in (('placed', PLACED), ('abandoned', ABANDONED)):
            for i in d.get(key) or []:
                if i in st.status:
                    st.status[i] = status
                else:
                    st.warnings.append('%s: %s brick %r is not in the plan' % (path, key, i))
        for i, n in (d.get('attempts') or {}).items():
            if i in st.attempts:
                st.attempts[i] = int(n)
        st.deferred = {i for i in d.get('deferred') or [] if st.status.get(i) == PENDING}
        cur = d.get('current')
        if cur in st.status and st.status[cur] == PENDING:
            st.current = cur          # a held brick is not held any more after a restart
        if d.get('map_fingerprint') == plan.map_fingerprint:
            for c, idx in (d.get('used') or {}).items():
                st.used.setdefault(c, set()).update(int(j) for j in idx)
            for b in d.get('bans') or []:
                st.bans[(b['colour'], int(b['index']))] = float(b['until'])
        else:
            st.warnings.append('%s: map changed (%s -> %s): grasp bookkeeping reset'
                               % (path, d.get('map_fingerprint'), plan.map_fingerprint))
        return st
