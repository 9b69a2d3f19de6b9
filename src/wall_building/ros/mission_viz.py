"""rviz markers of a UAV's plan and the mission's /diagnostics status: the ROS face of
``mission/plan_view.py``, driven by a timer of the mission node.

Published (relative to the UAV's namespace): ``mission/plan_markers`` (visualization_msgs/
MarkerArray, world frame; built only while subscribed) and ``/diagnostics`` (one status named
``<uav>/mission``).  Parameter ``~viz_rate`` [Hz] (1.0; 0 = off).
"""
import rospy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import Point
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from wall_building.mission.plan_view import mission_diagnostic, plan_markers

from .conversions import pose_msg, quaternion_from_yaw, vector3

SHAPES = {'cube': Marker.CUBE, 'cylinder': Marker.CYLINDER, 'sphere': Marker.SPHERE,
          'text': Marker.TEXT_VIEW_FACING, 'line': Marker.LINE_STRIP}


def marker_array(specs, stamp, frame='world'):
    """A MarkerArray of plan_view marker specs (DELETEALL first: the plan's size may change)."""
    out = MarkerArray()
    clear = Marker(action=Marker.DELETEALL)
    clear.header.stamp, clear.header.frame_id = stamp, frame
    out.markers.append(clear)
    for s in specs:
        m = Marker(type=SHAPES[s['shape']], action=Marker.ADD, ns=s['ns'], id=int(s['id']))
        m.header.stamp, m.header.frame_id = stamp, frame
        m.pose = pose_msg(s['center'], quaternion_from_yaw(s['heading']))
        m.scale = vector3(s['size'])
        m.color = ColorRGBA(*s['rgba'])
        m.text = s['text']
        m.points = [Point(*p) for p in s.get('points', ())]
        out.markers.append(m)
    return out


class MissionViz:
    """Publishes the markers and the diagnostic of ``ctx`` (mission.base.MissionContext) at
    ``rate`` [Hz] from a timer; ``port`` gives the team (RosPort.team())."""

    def __init__(self, name, ctx, port, rate):
        self.name, self.ctx, self.port = name, ctx, port
        self.pub_markers = rospy.Publisher('mission/plan_markers', MarkerArray, queue_size=1,
                                           latch=True)
        self.pub_diag = rospy.Publisher('/diagnostics', DiagnosticArray, queue_size=5)
        self.timer = rospy.Timer(rospy.Duration(1.0 / rate), self._tick) if rate > 0 else None

    def _tick(self, _event):
        try:
            self.publish(rospy.Time.now())
        except Exception as err:  # noqa: BLE001 - a display must never stop the mission
            rospy.logwarn_throttle(10.0, '%s: mission markers/diagnostics skipped: %s: %s'
                                   % (self.name, type(err).__name__, err))

    def publish(self, stamp):
        ctx = self.ctx
        if self.pub_markers.get_num_connections() > 0:
            specs = plan_markers(self.name, ctx.plan, ctx.plan_state, ctx.target, ctx.status,
                                 ctx.predicted)
            self.pub_markers.publish(marker_array(specs, stamp))
        level, message, values = mission_diagnostic(self.name, ctx.status, ctx.plan_state,
                                                    self.port.team())
        d = DiagnosticArray()
        d.header.stamp = stamp
        d.status.append(DiagnosticStatus(level=level, name='%s/mission' % self.name,
                                         message=message, hardware_id=self.name,
                                         values=[KeyValue(k, v) for k, v in values]))
        self.pub_diag.publish(d)
