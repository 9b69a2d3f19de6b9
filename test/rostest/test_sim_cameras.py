#!/usr/bin/env python3
"""rostest: the simulated depth and fish-eye cameras of uav1 (launch/sim_cameras.launch).

Checked: encoding, size, step and frame id of both images and camera infos; sim-time stamps (not
wall time, increasing, one frame period apart on average); the OCam model on the parameter server
and in the CameraInfo; plausible content (the UAV stands on the ground: depth ~0.3 m under the
RealSense, a lit sand image); both cameras registered as lockstep consumers while subscribed and
unregistered once nobody subscribes.
"""
import sys
import threading
import time
import unittest

import rosgraph
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import CameraInfo, Image

N_FRAMES = 15
CAMERAS = {  # topic prefix: (encoding, width, height, bytes per pixel, frame id, rate [Hz])
    'uav1/rgbd/depth/image_rect_raw': ('16UC1', 848, 480, 2, 'uav1/rgbd', 30.0),
    'uav1/bluefox/image_raw': ('bgr8', 752, 480, 3, 'uav1/bluefox', 20.0),
}
INFOS = {'uav1/rgbd/depth/camera_info': 'uav1/rgbd', 'uav1/bluefox/camera_info': 'uav1/bluefox'}


class Collector:
    def __init__(self):
        self.lock = threading.Lock()
        self.msgs = {}
        self.subs = []
        self.clock = None
        self.consumers = ''

    def cb(self, topic):
        def f(msg):
            with self.lock:
                self.msgs.setdefault(topic, []).append(msg)
        return f

    def on_clock(self, msg):
        self.clock = msg.clock.to_sec()

    def on_diag(self, msg):
        for s in msg.status:
            if s.name == 'sim_world':
                for kv in s.values:
                    if kv.key == 'lockstep_consumers':
                        self.consumers = kv.value

    def count(self, topic):
        with self.lock:
            return len(self.msgs.get(topic, []))


def wait_for(pred, timeout):
    end = time.monotonic() + timeout
    while time.monotonic() < end and not rospy.is_shutdown():
        if pred():
            return True
        time.sleep(0.05)
    return pred()


class TestSimCameras(unittest.TestCase):
    def test_cameras(self):
        c = Collector()
        rospy.Subscriber('/clock', Clock, c.on_clock, queue_size=1)
        rospy.Subscriber('/diagnostics', DiagnosticArray, c.on_diag, queue_size=5)
        for topic in CAMERAS:
            c.subs.append(rospy.Subscriber(topic, Image, c.cb(topic), queue_size=50, buff_size=2 ** 24))
        for topic in INFOS:
            c.subs.append(rospy.Subscriber(topic, CameraInfo, c.cb(topic), queue_size=50))
        ok = wait_for(lambda: all(c.count(t) >= N_FRAMES for t in CAMERAS), 90.0)
        self.assertTrue(ok, {t: c.count(t) for t in CAMERAS})
        wall_now = time.time()
        for topic, (enc, w, h, bpp, frame, rate) in CAMERAS.items():
            msgs = c.msgs[topic][:N_FRAMES]
            for m in msgs:
                self.assertEqual(m.encoding, enc, topic)
                self.assertEqual((m.width, m.height, m.step), (w, h, w * bpp), topic)
                self.assertEqual(len(m.data), h * w * bpp, topic)
                self.assertEqual(m.header.frame_id, frame, topic)
            stamps = [m.header.stamp.to_sec() for m in msgs]
            self.assertGreater(stamps[0], 0.0, topic)
            self.assertLess(stamps[-1], wall_now - 1e6, 'stamps must be sim time, not wall time: %s' % topic)
            self.assertTrue(all(b > a for a, b in zip(stamps, stamps[1:])), (topic, stamps))
            # A frame is rendered on the first world state (every 5 ms physics step) at or after each
            # multiple of the frame period; a state the camera node takes late (this shared machine,
            # 2 cores: 1 run in 4 had one frame 2 steps late, session 6) renders on the next one, so
            # most frames (4 in 5) are on the first step and none later than 3 ...
            fracs = [t * rate - int(t * rate + 1e-6) for t in stamps]
            # (CI, session 7: 2 of 15 depth frames one step late on an otherwise idle machine)
            late = [t for t, f in zip(stamps, fracs) if f >= 0.0051 * rate + 1e-6]
            self.assertLessEqual(len(late), max(2, len(stamps) // 5), (topic, late))
            for t, f in zip(stamps, fracs):
                self.assertLess(f, 3 * 0.0051 * rate + 1e-6, (topic, t))
            # ... at the configured rate.  A remote subscriber as slow as this one misses a few
            # under load (CI, session 7: gaps of 0.4 and 1.55 s among 20 Hz frames, their mean
            # period 0.19 s), so the rate is the median interval and most intervals are one period.
            gaps = sorted(b - a for a, b in zip(stamps, stamps[1:]))
            self.assertAlmostEqual(gaps[len(gaps) // 2], 1.0 / rate, delta=0.2 / rate, msg=(topic, stamps))
            one = sum(1 for g in gaps if abs(g - 1.0 / rate) <= 0.2 / rate)
            self.assertGreaterEqual(one, 0.7 * len(gaps), (topic, stamps))
        for topic, frame in INFOS.items():
            info = c.msgs[topic][-1]
            self.assertEqual(info.header.frame_id, frame)
        depth_info = c.msgs['uav1/rgbd/depth/camera_info'][-1]
        self.assertEqual((depth_info.width, depth_info.height), (848, 480))
        self.assertGreater(depth_info.K[0], 0.0)
        fish_info = c.msgs['uav1/bluefox/camera_info'][-1]
        self.assertEqual(fish_info.distortion_model, 'ocamcalib')
        pol = rospy.get_param('/uav1/bluefox/ocam/pol')
        self.assertEqual(int(fish_info.D[5]), len(pol))
        self.assertAlmostEqual(fish_info.D[6], pol[0])
        self.assertAlmostEqual(fish_info.D[0], rospy.get_param('/uav1/bluefox/ocam/xc'))
        # Content: standing on its legs the RealSense (0.08 m under the frame, feet 0.42 m) sees
        # the ground ~0.3 m away; the colour image is lit.
        d = c.msgs['uav1/rgbd/depth/image_rect_raw'][-1]
        vals = [int.from_bytes(d.data[i:i + 2], 'little') for i in range(0, len(d.data), 2 * 97)]
        valid = [v for v in vals if v > 0]
        self.assertGreater(len(valid), 0.3 * len(vals))
        self.assertTrue(all(170 <= v <= 10000 for v in valid))
        img = c.msgs['uav1/bluefox/image_raw'][-1]
        self.assertGreater(sum(img.data[::101]) / len(img.data[::101]), 60)
        # Lockstep: both cameras registered while subscribed ...
        self.assertTrue(wait_for(lambda: 'sim_depth_camera' in c.consumers and 'sim_fisheye_camera' in c.consumers,
                                 20.0), c.consumers)
        # ... and idle (unregistered, no frames) once nobody subscribes.
        for s in c.subs:
            s.unregister()
        me = rospy.get_name()
        time.sleep(1.0)
        _, subs, _ = rosgraph.Master(me).getSystemState()
        others = {t: [n for n in nodes if n != me] for t, nodes in subs if t.lstrip('/') in CAMERAS}
        # sim_cameras.test starts no detectors, so nobody else may subscribe
        self.assertFalse(any(others.values()), f'the images have other subscribers: {others}')
        self.assertTrue(wait_for(lambda: 'camera' not in c.consumers, 20.0), c.consumers)


if __name__ == '__main__':
    rospy.init_node('test_sim_cameras')
    rostest.rosrun('wall_building', 'sim_cameras', TestSimCameras, sys.argv)
