#!/usr/bin/env python3
"""rostest: the detector nodelet survives malformed input (issue 4, "Bad input").

Publishes (seeded) 1,200 depth images and 1,200 colour images with their camera_infos, each one
of: wrong encoding, a size that does not match the CameraInfo / the OCam model, a short buffer,
all-zero depth, NaN depth (32FC1), K = 0 or NaN in the CameraInfo, a frame without a transform,
an out-of-order stamp, or a valid image.  Checked: the nodelet still answers ~set_mode, publishes
/diagnostics with every rejection counter used, and warned on /rosout at most a throttled
number of times.
"""
import random
import sys
import time
import unittest

import numpy as np
import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import TransformStamped
from diagnostic_msgs.msg import DiagnosticArray
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import CameraInfo, Image

from wall_building.srv import SetDetectorMode, SetDetectorModeRequest

N = 1200
SEED = 4
DEPTH = ('uav1/rgbd/depth/image_rect_raw', 'uav1/rgbd/depth/camera_info', 848, 480, 'uav1/rgbd')
COLOUR = ('uav1/bluefox/image_raw', 'uav1/bluefox/camera_info', 752, 480, 'uav1/bluefox')
KINDS = ('ok', 'encoding', 'size', 'short', 'zero', 'nan', 'k0', 'no_tf', 'old_stamp')


def image(w, h, enc, frame, stamp, data):
    m = Image()
    m.header.stamp, m.header.frame_id = stamp, frame
    m.width, m.height, m.encoding = w, h, enc
    m.step = len(data) // max(1, h)
    m.data = data
    return m


def info(w, h, frame, stamp, k0=False, knan=False):
    c = CameraInfo()
    c.header.stamp, c.header.frame_id = stamp, frame
    c.width, c.height = w, h
    f = 0.0 if k0 else (float('nan') if knan else 424.0)
    c.K = [f, 0, w / 2.0, 0, f, h / 2.0, 0, 0, 1]
    c.distortion_model = 'plumb_bob'
    return c


class TestDetectorFuzz(unittest.TestCase):
    def test_fuzz(self):
        rng = random.Random(SEED)
        rospy.loginfo('detector fuzz seed %d', SEED)
        diag, warns = {}, []
        rospy.Subscriber('/diagnostics', DiagnosticArray,
                         lambda m: [diag.update({s.name: {kv.key: kv.value for kv in s.values}}) for s in m.status])
        rospy.Subscriber('/rosout', Log, lambda m: warns.append(m) if m.level == Log.WARN and 'detector' in m.msg else None)
        # Someone must listen to an output, or the nodelet does not subscribe to the cameras.
        rospy.Subscriber('uav1/detections', rospy.AnyMsg, lambda m: None)
        tfs = []
        for child in ('uav1/rgbd', 'uav1/bluefox'):
            tr = TransformStamped()
            tr.header.frame_id, tr.child_frame_id = 'world', child
            tr.transform.translation.z = 4.5
            tr.transform.rotation.x = 1.0  # looking down
            tfs.append(tr)
        broadcaster = tf2_ros.StaticTransformBroadcaster()
        broadcaster.sendTransform(tfs)
        pubs = {}
        for img_t, info_t, *_ in (DEPTH, COLOUR):
            pubs[img_t] = rospy.Publisher(img_t, Image, queue_size=100)
            pubs[info_t] = rospy.Publisher(info_t, CameraInfo, queue_size=100)
        time.sleep(2.0)
        depth_ok = (np.full((480, 848), 4300, np.uint16)).tobytes()
        colour_ok = (np.full((480, 752, 3), 120, np.uint8)).tobytes()
        t = 1000.0
        counts = {k: 0 for k in KINDS}
        for i in range(N):
            for img_t, info_t, w, h, frame in (DEPTH, COLOUR):
                t += 0.01
                stamp = rospy.Time.from_sec(t)
                kind = rng.choice(KINDS)
                counts[kind] += 1
                depth = img_t == DEPTH[0]
                enc = '16UC1' if depth else 'bgr8'
                data = depth_ok if depth else colour_ok
                fr = frame
                iw, ih = w, h
                if kind == 'encoding':
                    enc = rng.choice(['mono8', 'rgba8', 'bgr8' if depth else '16UC1', 'nonsense'])
                elif kind == 'size':
                    iw, ih = rng.choice([(640, 480), (848, 479), (10, 10), (0, 0)])
                    data = bytes(iw * ih * (2 if depth else 3))
                elif kind == 'short':
                    data = data[:rng.randrange(0, len(data))]
                elif kind == 'zero':
                    data = bytes(len(data))
                elif kind == 'nan' and depth:
                    enc, data = '32FC1', np.full((480, 848), np.nan, np.float32).tobytes()
                elif kind == 'no_tf':
                    fr = 'uav1/nowhere'
                elif kind == 'old_stamp':
                    stamp = rospy.Time.from_sec(t - 5.0)
                pubs[info_t].publish(info(w, h, frame, stamp, k0=kind == 'k0' and rng.random() < 0.5,
                                          knan=kind == 'k0'))
                pubs[img_t].publish(image(iw, ih, enc, fr, stamp, data))
            time.sleep(0.004)
        rospy.loginfo('fed %d images per camera: %s', N, counts)
        time.sleep(3.0)
        rospy.wait_for_service('uav1/detector/set_mode', 10.0)
        resp = rospy.ServiceProxy('uav1/detector/set_mode', SetDetectorMode)(SetDetectorModeRequest(mode=SetDetectorModeRequest.SCAN))
        self.assertTrue(resp.success)
        end = time.monotonic() + 5.0
        while time.monotonic() < end and not any('detector' in k for k in diag):
            time.sleep(0.1)
        d = next((v for k, v in diag.items() if 'detector' in k), None)
        self.assertIsNotNone(d, 'no detector diagnostics')
        for reason in ('wrong encoding', 'size mismatch', 'bad camera_info', 'no transform', 'out-of-order stamp',
                       'no ground in depth'):
            self.assertGreater(int(d['rejected: ' + reason]), 0, (reason, d))
        total = sum(int(v) for k, v in d.items() if k.startswith('rejected: '))
        rospy.loginfo('detector diagnostics: %s (rejected %d)', d, total)
        self.assertGreater(total, 200)
        self.assertGreater(len(warns), 0)
        # Throttled: at most one warning per reason and camera every 5 s (plus slack).
        rospy.loginfo('%d throttled warnings, e.g. %s', len(warns), warns[0].msg)
        self.assertLess(len(warns), 200, len(warns))


if __name__ == '__main__':
    rospy.init_node('test_detector_fuzz')
    rostest.rosrun('wall_building', 'detector_fuzz', TestDetectorFuzz, sys.argv)
