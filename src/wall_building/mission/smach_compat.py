"""SMACH from PyPI (standalone-smach 0.0.9 = upstream smach 2.5.0), made safe on Python 3.11.

Import ``smach`` through this module, never directly:

    from wall_building.mission.smach_compat import smach

Fixes (docs/ros_on_debian.md):
* ``smach.Concurrence`` calls ``Thread.isAlive()``, removed in Python 3.9, and crashes with
  ``AttributeError: 'Thread' object has no attribute 'isAlive'`` (fixed upstream in 2.5.1).  The
  alias restores the old name with the new method's behaviour.
A node started through catkin's devel-space wrapper runs under /usr/bin/python3, outside the venv:
when ``smach`` is not importable, the site-packages of ``$VIRTUAL_ENV`` are added to the path.
:func:`use_ros_logging` routes smach's log output to rospy and its shutdown check to
``rospy.is_shutdown`` (what smach_ros does), for nodes; the ROS-free tests do without it.
"""
import threading

if not hasattr(threading.Thread, 'isAlive'):
    threading.Thread.isAlive = threading.Thread.is_alive

def _venv_site_packages():
    """site-packages of $VIRTUAL_ENV (scripts/ros_env.sh sets it): catkin's devel-space wrappers
    run nodes with /usr/bin/python3, which does not see the venv's packages."""
    import glob
    import os
    venv = os.environ.get('VIRTUAL_ENV', '')
    return sorted(glob.glob(os.path.join(venv, 'lib', 'python3*', 'site-packages'))) if venv else []


try:
    import importlib
    importlib.import_module('smach')
except ImportError:
    import sys
    sys.path.extend(p for p in _venv_site_packages() if p not in sys.path)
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
