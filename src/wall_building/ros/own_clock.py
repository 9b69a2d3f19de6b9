"""Leaving rospy's /clock subscription, for nodes that do not need to receive sim time.

With ``/use_sim_time`` every rospy node subscribes to /clock, which the world node publishes at
the physics rate (200 Hz).  Two nodes do not need it: the world node, which *is* the clock and
sets its own rospy time each step, and static_frames, which publishes once with stamp 0.
"""
from rospy import rostime
from rospy.impl import simtime


def drop_clock_subscription():
    """Unsubscribe this node from /clock; return the function that sets its rospy time
    (``setter(rospy.Time)``), or None when it was not subscribed (no sim time) or this rospy lacks
    these internals (then it keeps receiving /clock, as before)."""
    sub, setter = getattr(simtime, '_clock_sub', None), getattr(rostime, '_set_rostime', None)
    if sub is None or setter is None:
        return None
    sub.unregister()
    simtime._clock_sub = None
    return setter
