"""Lockstep bookkeeping: the world waits for slow consumers instead of running ahead (ROS-free).

A consumer (a camera renderer, a detector, a mission node) that must see every moment of the
simulation publishes acknowledgements ``(consumer, stamp, max_lag, active)``: "I have processed
everything up to sim time ``stamp``; do not run more than ``max_lag`` seconds ahead of it".  The
first ack registers the consumer; ``active = False`` unregisters it.  Before each physics step the
world asks :meth:`Lockstep.blocking` whether advancing to ``t_next`` would leave any consumer more
than its lag behind; if so it waits (in real time) for more acks.  A run's result therefore does
not depend on the machine's speed: a slow machine only runs slower.  A consumer that stays silent
for ``timeout`` seconds of real time while blocking is dropped (:meth:`expire`) and reported, as
the run is then no longer repeatable.
"""
import math
import threading

# [s] tolerance of the comparisons: stamps travel as rospy.Time (integer nanoseconds) and the
# world's clock is k * dt in floating point; 1 us is far below any physics step.
_EPS = 1e-6


class Lockstep:
    """Thread-safe table of lockstep consumers.  Times: sim [s] for stamps, real [s] for timeout."""

    def __init__(self, timeout):
        if not timeout > 0:
            raise ValueError(f'lockstep timeout {timeout!r} must be > 0 s')
        self.timeout = float(timeout)
        self._consumers = {}          # name -> [stamp, max_lag, real time of the last ack]
        self._cond = threading.Condition()

    def ack(self, name, stamp, max_lag, active, now_real):
        """Record an acknowledgement; returns an error string for an invalid one, else ''."""
        if not name:
            return 'lockstep ack without a consumer name ignored'
        if not (math.isfinite(stamp) and math.isfinite(max_lag)) or max_lag < 0:
            return f'lockstep ack from {name!r} with invalid stamp {stamp!r} / max_lag {max_lag!r} ignored'
        with self._cond:
            if not active:
                self._consumers.pop(name, None)
            else:
                old = self._consumers.get(name)
                self._consumers[name] = [max(stamp, old[0]) if old else stamp, max_lag, now_real]
            self._cond.notify_all()
        return ''

    def blocking(self, t_next):
        """Names of the consumers that advancing to sim time ``t_next`` would leave too far behind."""
        with self._cond:
            return [n for n, (stamp, lag, _) in self._consumers.items() if t_next > stamp + lag + _EPS]

    def wait(self, t_next, real_timeout):
        """Block up to ``real_timeout`` [s] until no consumer blocks ``t_next``; return the blockers."""
        with self._cond:
            self._cond.wait_for(lambda: not self._blocking_locked(t_next), timeout=real_timeout)
            return self._blocking_locked(t_next)

    def _blocking_locked(self, t_next):
        return [n for n, (stamp, lag, _) in self._consumers.items() if t_next > stamp + lag + _EPS]

    def expire(self, t_next, now_real):
        """Drop the consumers that block ``t_next`` and were silent for the timeout; return them."""
        with self._cond:
            gone = [n for n, (stamp, lag, last) in self._consumers.items()
                    if t_next > stamp + lag + _EPS and now_real - last > self.timeout]
            for n in gone:
                del self._consumers[n]
            return gone

    def consumers(self):
        with self._cond:
            return {n: (s, l) for n, (s, l, _) in self._consumers.items()}
