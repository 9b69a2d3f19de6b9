"""Live progress of a trial (ROS-free): when is it over, and the one-line status.

A UAV has *finished* when

* it crashed (control state CRASHED or a CRASH event), or
* it has been airborne and its control state has been LANDED for ``landed_hold`` [s sim]
  (a landing followed by a new take-off within that time is not an end), or
* its mission state (the last element of the state path, case-insensitive) is one of
  ``FINISHED_STATES`` (the outcomes of the mission's state machine).

The trial is over at ``duration`` [s sim] or when every UAV has finished.  The real-time factor
is sim time over wall time between two updates.
"""
FINISHED_STATES = ('FINISHED', 'DONE', 'ABORTED', 'FAILED', 'END', 'LANDED', 'ELANDED')


def last_state(path):
    """'GRASPING' of 'BUILD/GRASPING' (also '.' and ' > ' separators)."""
    s = str(path).strip()
    for sep in (' > ', '/', '.'):
        s = s.split(sep)[-1]
    return s.strip()


class ProgressTracker:
    """Per-UAV end detection.  update(t, control_states, mission_states, crashed) with dicts
    {uav: state}; ``finished`` is a dict {uav: reason or None}."""

    def __init__(self, uavs, duration, landed_hold=3.0):
        self.uavs = list(uavs)
        self.duration, self.landed_hold = float(duration), float(landed_hold)
        self.flew = {u: False for u in self.uavs}
        self.landed_since = {u: None for u in self.uavs}
        self.finished = {u: None for u in self.uavs}
        self.t = 0.0

    def update(self, t, control, mission=None, crashed=()):
        self.t = float(t)
        mission = mission or {}
        for u in self.uavs:
            c = control.get(u, '')
            if c in ('TAKING_OFF', 'FLYING', 'LANDING', 'ELAND'):
                self.flew[u] = True
                self.landed_since[u] = None
                if self.finished[u] and self.finished[u].startswith('landed'):
                    self.finished[u] = None          # took off again
            if u in crashed or c == 'CRASHED':
                self.finished[u] = 'crashed'
                continue
            if c == 'LANDED' and self.flew[u]:
                if self.landed_since[u] is None:
                    self.landed_since[u] = t
                if t - self.landed_since[u] >= self.landed_hold - 1e-9 and not self.finished[u]:
                    self.finished[u] = 'landed'
            m = last_state(mission.get(u, '')).upper()
            if m in FINISHED_STATES and not self.finished[u]:
                self.finished[u] = 'mission ' + m

    def all_finished(self):
        return all(self.finished[u] for u in self.uavs)

    def stop_reason(self):
        """Why the trial should stop now, or None."""
        if self.t >= self.duration - 1e-9:
            return 'duration of %.0f s sim reached' % self.duration
        if self.uavs and self.all_finished():
            return 'every UAV finished (%s)' % ', '.join('%s %s' % (u, self.finished[u])
                                                      for u in self.uavs)
        return None


def format_progress(t, duration, rtf, states, placed, on_wall, points, mistakes):
    """'[trial] t  123.4/1500 s  rtf  3.1x | uav1 SCANNING | uav2 ... | placed 4 (6 on wall) |
    score 32 (1 mistake)'.  states: [(uav, state text)]."""
    uav = ' | '.join('%s %s' % (u, last_state(s) or '-') for u, s in states)
    rtf_text = '%4.1fx' % rtf if rtf is not None else '  - '
    return ('[trial] t %6.1f/%.0f s  rtf %s | %s | placed %d (%d on wall) | score %d (%d mistake%s)'
            % (t, duration, rtf_text, uav, placed, on_wall, points, mistakes,
               '' if mistakes == 1 else 's'))
