"""rviz markers of the simulated world (ground truth): every body of /sim/world_state as a cube."""
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from .conversions import pose_msg, vector3

# RGBA per body type (bricks in their MBZIRC colours, transparent wings, white take-off area)
COLOURS = {
    'BRICK_RED': (0.85, 0.1, 0.1, 1.0), 'BRICK_GREEN': (0.1, 0.7, 0.2, 1.0),
    'BRICK_BLUE': (0.1, 0.3, 0.9, 1.0), 'BRICK_ORANGE': (1.0, 0.5, 0.0, 1.0),
    'UAV_WALL': (0.6, 0.6, 0.6, 1.0), 'UAV_WALL_WING': (0.7, 0.9, 1.0, 0.35),
    'UGV_WALL': (0.45, 0.35, 0.3, 1.0), 'TAKEOFF_AREA': (1.0, 1.0, 1.0, 0.8),
    'UAV': (0.1, 0.1, 0.1, 0.6),
}


def world_markers(bodies, stamp, frame='world'):
    """A MarkerArray (namespace = body type, one id per body in list order) of ``bodies``."""
    out = MarkerArray()
    for i, b in enumerate(bodies):
        m = Marker(type=Marker.CUBE, action=Marker.ADD, ns=b['type'].lower(), id=i)
        m.header.stamp, m.header.frame_id = stamp, frame
        m.pose = pose_msg(b['center'], b['rotation'])
        m.scale = vector3(b['size'])
        m.color = ColorRGBA(*COLOURS.get(b['type'], (1.0, 0.0, 1.0, 1.0)))
        m.text = b['name']
        out.markers.append(m)
    return out
