"""Client side of the simulator's lockstep (docs/simulator.md, "Simulated time and lockstep").

A node that must not be outrun by the simulation (a test, a trial, later the mission) decides at
fixed sim times t0, t0 + period, ...: it waits until its inputs stamped t_k have arrived, acts
(service calls are applied while the world waits), then acknowledges t_k, which lets the world run
to t_k + period.  With the world holding t = 0 until the client registers
(``~lockstep_wait_for``), the whole run is repeatable for a seed.
"""
import time

import rospy

from wall_building.msg import LockstepAck


class LockstepClient:
    """:param period: decision period [s sim];  :param first: first decision time [s sim]."""

    def __init__(self, period, first=1.0, topic='/sim/lockstep/ack'):
        if not period > 0 or not first >= 0:
            raise ValueError(f'lockstep period {period!r} must be > 0 and first time {first!r} >= 0')
        self.period, self.first = float(period), float(first)
        self.name = rospy.get_name()
        self.pub = rospy.Publisher(topic, LockstepAck, queue_size=10)

    def register(self, timeout=30.0):
        """Wait (real time) until the world subscribes, then let it run to the first decision time."""
        deadline = time.monotonic() + timeout
        while self.pub.get_num_connections() == 0:
            if time.monotonic() > deadline or rospy.is_shutdown():
                raise RuntimeError(f'{self.name}: no simulator subscribed to {self.pub.resolved_name} '
                                   f'after {timeout} s')
            time.sleep(0.01)
        self._send(0.0, self.first, True)
        return self.first

    def ack(self, t):
        """Everything up to sim time ``t`` is processed: the world may run to ``t + period``."""
        self._send(t, self.period, True)

    def close(self):
        self._send(0.0, 0.0, False)

    def _send(self, t, lag, active):
        self.pub.publish(LockstepAck(consumer=self.name, stamp=rospy.Time.from_sec(t), max_lag=lag,
                                     active=active))
