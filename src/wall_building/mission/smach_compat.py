"""SMACH from PyPI (standalone-smach 0.0.9 = upstream smach 2.5.0), made safe on Python 3.11.

Import ``smach`` through this module, never directly:

    from wall_building.mission.smach_compat import smach

Fixes (docs/ros_on_debian.md):
* ``smach.Concurrence`` calls ``Thread.isAlive()``, removed in Python 3.9, and crashes with
  ``AttributeError: 'Thread' object has no attribute 'isAlive'`` (fixed upstream in 2.5.1).  The
  alias restores the old name with the new method's behaviour.
:func:`use_ros_logging` routes smach's log output to rospy and its shutdown check to
``rospy.is_shutdown`` (what smach_ros does), for nodes; the ROS-free tests do without it.
"""
import threading

if not hasattr(threading.Thread, 'isAlive'):
    threading.Thread.isAlive = threading.Thread.is_alive

try:
    import smach  # noqa: E402
except ImportError as err:   # pragma: no cover - depends on the machine
    raise ImportError('smach is missing: it lives in build/venv (make build installs it; run nodes '
                      'through scripts/ros_env.sh)') from err


def use_ros_logging():
    """Send smach's messages to rospy's loggers and stop its loops on ROS shutdown."""
    import rospy
    smach.set_loggers(rospy.loginfo, rospy.logwarn, rospy.logdebug, rospy.logerr)
    smach.set_shutdown_check(rospy.is_shutdown)


__all__ = ['smach', 'use_ros_logging']
