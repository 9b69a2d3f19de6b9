"""Publish the rigid sensor mounts of one UAV (config/uav_frames.yaml) on /tf_static.

Runs on a real UAV as in simulation (launch/uav.launch).  Parameters:
  ~uav_name (str, required): frame prefix, e.g. uav1 -> uav1/fcu -> uav1/rgbd, ...
  ~frames_file (str, default: the package's config/uav_frames.yaml)
It does not need time (the transforms are static, stamp 0), so in simulation it leaves the 200 Hz
/clock (own_clock.py).
"""
import os

import rospy
import tf2_ros
from geometry_msgs.msg import TransformStamped

from wall_building.sim.config import CONFIG_DIR, load_yaml

from .conversions import matrix_from_rpy, quaternion_from_matrix
from .own_clock import drop_clock_subscription


def transforms(uav_name, frames_cfg, stamp):
    out = []
    for child, spec in sorted(frames_cfg['frames'].items()):
        xyz, rpy = spec.get('xyz'), spec.get('rpy')
        if not (isinstance(xyz, list) and len(xyz) == 3 and isinstance(rpy, list) and len(rpy) == 3):
            raise ValueError(f'frames.{child}: needs xyz: [x, y, z] and rpy: [r, p, y]')
        t = TransformStamped()
        t.header.stamp, t.header.frame_id = stamp, f'{uav_name}/fcu'
        t.child_frame_id = f'{uav_name}/{child}'
        t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = map(float, xyz)
        q = quaternion_from_matrix(matrix_from_rpy(*map(float, rpy)))
        t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z, t.transform.rotation.w = q
        out.append(t)
    return out


def main():
    rospy.init_node('static_frames')
    drop_clock_subscription()
    name = rospy.get_param('~uav_name', '')
    path = rospy.get_param('~frames_file', os.path.join(CONFIG_DIR, 'uav_frames.yaml'))
    if not name:
        rospy.logfatal('static_frames: ~uav_name is required')
        raise SystemExit(2)
    try:
        tfs = transforms(name, load_yaml(os.path.basename(path), os.path.dirname(path)), rospy.Time(0))
    except (ValueError, KeyError) as err:
        rospy.logfatal('static_frames: %s', err)
        raise SystemExit(2)
    tf2_ros.StaticTransformBroadcaster().sendTransform(tfs)
    rospy.loginfo('static_frames: %s', ', '.join(t.child_frame_id for t in tfs))
    rospy.spin()
