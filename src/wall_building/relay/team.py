"""Liveness of the team from heartbeats (paper Sec. 4.2: the MPC diagnostics used as a
"heartbeat", e.g. to start UAV2 once the others have finished or stopped responding), ROS-free.

A UAV is ``alive`` while its last heartbeat is younger than ``timeout`` [s] of the monitor's own
(monotonic, wall) clock: receipt times are used, so the UAVs' clocks need not agree and the
simulation clock plays no role (a link is alive in real time).
"""


class TeamMonitor:
    """:param names: the other UAVs to watch; :param timeout: [s] > 0"""

    def __init__(self, names, timeout):
        if not timeout > 0.0:
            raise ValueError('heartbeat timeout must be > 0 s, got %r' % timeout)
        self.timeout = float(timeout)
        self.last = {n: None for n in names}
        self.info = {n: {} for n in names}
        self.count = {n: 0 for n in names}
        self._alive = {n: False for n in names}

    def beat(self, name, now, **info):
        """A heartbeat of name received at now [s]; info: state, position, ... (kept as is).
        Unknown names are ignored (False)."""
        if name not in self.last:
            return False
        self.last[name] = float(now)
        self.info[name] = info
        self.count[name] += 1
        return True

    def alive(self, name, now):
        t = self.last.get(name)
        return t is not None and now - t <= self.timeout

    def age(self, name, now):
        """[s] since the last heartbeat, None when never heard."""
        t = self.last.get(name)
        return None if t is None else now - t

    def transitions(self, now):
        """[(name, alive)] of the UAVs whose liveness changed since the previous call."""
        out = []
        for n in sorted(self.last):
            a = self.alive(n, now)
            if a != self._alive[n]:
                self._alive[n] = a
                out.append((n, a))
        return out

    def gone(self, now):
        """Names heard at least once whose heartbeat stopped for longer than timeout."""
        return [n for n in sorted(self.last) if self.last[n] is not None and not self.alive(n, now)]
