"""The record of one trial (ROS-free, JSON round trip): what the evaluation needs, nothing more.

Times are sim time [s]; positions world frame [m]; headings [rad].  The ROS adapter
(wall_building.trial.recorder) calls the ``add_*`` methods from its callbacks; tests build records
directly.  Downsampling keeps a 25-minute trial small: trajectories every ``traj_dt`` [s], brick
snapshots every ``snapshot_dt`` [s] (the latest snapshot is always kept), at most
``max_detections`` detections per UAV (evenly thinned when full), control / mission states and
magnet switches only when they change.
"""
import copy
import json
import math

COLOURS = ('RED', 'GREEN', 'BLUE', 'ORANGE')


def _f(v, nd=4):
    return round(float(v), nd)


class TrialRecord:
    """Accumulated trial data.  uavs: names in order (uav1, uav2, ...); meta: free dict (seed,
    arena file, ...), stored as is."""

    def __init__(self, uavs, meta=None, traj_dt=0.2, snapshot_dt=5.0, max_detections=20000):
        self.uavs = list(uavs)
        self.meta = dict(meta or {})
        self.traj_dt, self.snapshot_dt = float(traj_dt), float(snapshot_dt)
        self.max_detections = int(max_detections)
        self.events = []
        self.trajectories = {u: [] for u in self.uavs}
        self.control_states = {u: [] for u in self.uavs}
        self.mission_states = {u: [] for u in self.uavs}
        self.mission_status = {}
        self.magnet = {u: [] for u in self.uavs}
        self.bricks = None                 # latest snapshot: {'t': s, 'bricks': [...]}
        self.brick_snapshots = []          # [(t, bricks)] every snapshot_dt
        self.detections = {u: [] for u in self.uavs}
        self._det_stride = {u: 1 for u in self.uavs}
        self._det_seen = {u: 0 for u in self.uavs}
        self.detection_map = {}
        self.maps = {}
        self.t_last = 0.0

    # --- accumulation ----------------------------------------------------------------------
    def _known(self, uav):
        if uav not in self.trajectories:
            raise KeyError('unknown UAV %r (record of %s)' % (uav, self.uavs))

    def _tick(self, t):
        if t > self.t_last:
            self.t_last = float(t)

    def add_event(self, t, kind, uav='', other='', value=0.0, text=''):
        """A simulator event (msg/SimEvent.msg kinds)."""
        self._tick(t)
        self.events.append({'t': _f(t), 'kind': str(kind), 'uav': str(uav), 'other': str(other),
                            'value': _f(value, 6) if math.isfinite(value) else None,
                            'text': str(text)})

    def add_pose(self, uav, t, x, y, z):
        """Ground-truth position of a UAV; kept when traj_dt [s] after the previous kept one."""
        self._known(uav)
        if not all(math.isfinite(v) for v in (t, x, y, z)):
            return False
        self._tick(t)
        tr = self.trajectories[uav]
        if tr and t < tr[-1][0] + self.traj_dt - 1e-9:
            return False
        tr.append([_f(t, 3), _f(x), _f(y), _f(z)])
        return True

    def _change(self, table, uav, t, value):
        self._known(uav)
        self._tick(t)
        rows = table[uav]
        if not rows or rows[-1][1] != value:
            rows.append([_f(t, 3), value])

    def add_control_state(self, uav, t, state):
        """control_manager state (LANDED, TAKING_OFF, FLYING, LANDING, ELAND, CRASHED)."""
        self._change(self.control_states, uav, t, str(state))

    def add_mission_state(self, uav, t, state):
        """Mission state path (e.g. 'BUILD/GRASPING'); only changes are stored."""
        self._change(self.mission_states, uav, t, str(state))

    def add_magnet(self, uav, t, on):
        self._change(self.magnet, uav, t, bool(on))

    def set_mission_status(self, uav, t, counters):
        """Latest mission counters of a UAV: {name: number or str}."""
        self._known(uav)
        self._tick(t)
        self.mission_status[uav] = {'t': _f(t, 3), 'counters': dict(counters)}

    def set_bricks(self, t, bricks):
        """Brick snapshot: [{'id', 'colour', 'state', 'center' (3), 'heading', 'attached_to'}]."""
        self._tick(t)
        rows = [{'id': str(b['id']), 'colour': str(b['colour']), 'state': str(b.get('state', '')),
                 'center': [_f(c) for c in b['center']], 'heading': _f(b['heading'], 5),
                 'attached_to': str(b.get('attached_to', ''))} for b in bricks]
        self.bricks = {'t': _f(t, 3), 'bricks': rows}
        if not self.brick_snapshots or t >= self.brick_snapshots[-1][0] + self.snapshot_dt - 1e-9:
            self.brick_snapshots.append([_f(t, 3), rows])

    def add_detections(self, uav, t, dets):
        """Raw detections of one image: [(type (Detection.BRICK_* / WALL), x, y, z)]."""
        self._known(uav)
        self._tick(t)
        for d in dets:
            self._det_seen[uav] += 1
            if (self._det_seen[uav] - 1) % self._det_stride[uav]:
                continue
            if not all(math.isfinite(v) for v in d[1:4]):
                continue
            rows = self.detections[uav]
            rows.append([_f(t, 3), int(d[0]), _f(d[1], 3), _f(d[2], 3), _f(d[3], 3)])
            if len(rows) >= self.max_detections:       # thin evenly, keep every other
                self.detections[uav] = rows[::2]
                self._det_stride[uav] *= 2

    def set_detection_map(self, uav, t, hyps):
        """Latest detection-map hypotheses: [(type, x, y, z, heading, length, corrections)]."""
        self._known(uav)
        self.detection_map[uav] = {'t': _f(t, 3), 'objects': [list(h) for h in hyps]}

    def set_map(self, uav, t, amap):
        """Latest topological map of a UAV, a dict in arena_map_io.map_to_dict format."""
        self._known(uav)
        self.maps[uav] = dict(copy.deepcopy(amap), received=_f(t, 3))

    # --- queries ---------------------------------------------------------------------------
    def events_of(self, *kinds):
        return [e for e in self.events if e['kind'] in kinds]

    def control_state(self, uav):
        rows = self.control_states.get(uav) or []
        return rows[-1][1] if rows else ''

    def mission_state(self, uav):
        rows = self.mission_states.get(uav) or []
        return rows[-1][1] if rows else ''

    # --- persistence -----------------------------------------------------------------------
    FIELDS = ('uavs', 'meta', 'traj_dt', 'snapshot_dt', 'max_detections', 'events', 'trajectories',
              'control_states', 'mission_states', 'mission_status', 'magnet', 'bricks',
              'brick_snapshots', 'detections', 'detection_map', 'maps', 't_last')

    def to_dict(self):
        return {k: getattr(self, k) for k in self.FIELDS}

    @classmethod
    def from_dict(cls, d):
        missing = [k for k in ('uavs', 'events', 'trajectories') if k not in d]
        if missing:
            raise ValueError('trial record: missing keys %s' % missing)
        r = cls(d['uavs'], d.get('meta'), d.get('traj_dt', 0.2), d.get('snapshot_dt', 5.0),
                d.get('max_detections', 20000))
        for k in cls.FIELDS[5:]:
            if k in d and d[k] is not None:
                setattr(r, k, d[k])
        for table in (r.trajectories, r.control_states, r.mission_states, r.magnet, r.detections):
            for u in r.uavs:
                table.setdefault(u, [])
        return r

    def save(self, path):
        with open(path, 'w') as f:
            json.dump(self.to_dict(), f, separators=(',', ':'))
        return path

    @classmethod
    def load(cls, path):
        with open(path) as f:
            return cls.from_dict(json.load(f))
