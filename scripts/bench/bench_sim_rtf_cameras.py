#!/usr/bin/env python3
"""Real-time factor of the whole simulator with three UAVs and all six cameras streaming (issue 3).

Launches scripts/bench/sim_rtf_cameras.launch on a free port (simulation.launch with three UAVs,
rtf 0, lockstep cameras, an ImageSink nodelet per UAV manager consuming both images without
copies), lets it warm up, then measures sim time over MEASURE wall seconds and the frames each
camera delivered.  Figure: sim_rtf_cameras (target >= 2x real time on 2 cores, never below 1x).
The UAVs stand on the ground; rendering costs about the same as in flight (bench_render.py).

The machine may be shared: alongside the RTF it prints the load average and the CPU seconds each
process of the launch spent per simulated second (from /proc), so that the figure can be
interpreted under load: the simulator can reach an RTF of about 2 cores / (total CPU s per sim s)
on an otherwise idle machine.
"""
import os
import signal
import socket
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from results import record  # noqa: E402
import proc_cpu  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
WARMUP_TIMEOUT = 90.0   # [s] wall
MEASURE = 30.0          # [s] wall
RATES = {'rgbd/depth/image_rect_raw': 30.0, 'bluefox/image_raw': 20.0}   # [Hz] config/cameras.yaml


def free_port():
    with socket.socket() as s:
        s.bind(('localhost', 0))
        return s.getsockname()[1]


def main():
    port = free_port()
    os.environ['ROS_MASTER_URI'] = 'http://localhost:%d' % port
    log_dir = os.path.join(HERE, '..', '..', 'build', 'bench')
    os.makedirs(log_dir, exist_ok=True)
    log = open(os.path.join(log_dir, 'sim_rtf_cameras.log'), 'w')
    proc = subprocess.Popen(['roslaunch', '-p', str(port), os.path.join(HERE, 'sim_rtf_cameras.launch')],
                            stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    try:
        import rosgraph
        import rospy
        from diagnostic_msgs.msg import DiagnosticArray
        from rosgraph_msgs.msg import Clock
        t_end = time.monotonic() + WARMUP_TIMEOUT
        while not rosgraph.is_master_online() and time.monotonic() < t_end:
            time.sleep(0.2)
        rospy.init_node('bench_sim_rtf_cameras', disable_signals=True)
        rejected = {}   # detector -> frames rejected for want of the tf at their stamp (cumulative)

        def on_diag(msg):   # the detectors report 1/s
            for st in msg.status:
                for kv in st.values:
                    if kv.key == 'rejected: no transform':
                        rejected[st.name] = int(kv.value)
        rospy.Subscriber('/diagnostics', DiagnosticArray, on_diag, queue_size=20)

        def sim_time():   # one /clock message, without a subscriber eating CPU the whole time
            return rospy.wait_for_message('/clock', Clock, timeout=30.0).clock.to_sec()
        names = ['uav1', 'uav2', 'uav3']
        keys = ['/%s/image_sink/%%s/%d' % (n, i) for n in names for i in range(len(RATES))]

        def frames():   # {key: (frames, stamp of the last [s])}
            return {k: (rospy.get_param(k % 'frames', 0), rospy.get_param(k % 'stamps', 0.0)) for k in keys}
        while time.monotonic() < t_end and not (sim_time() > 2.0 and all(v[0] > 0 for v in frames().values())):
            time.sleep(0.5)
        time.sleep(1.1)   # the sinks write their counts every second
        load0, r0 = proc_cpu.load_average(), dict(rejected)
        c0, f0, s0, w0 = proc_cpu.cpu(proc.pid), frames(), sim_time(), time.monotonic()
        if not all(v[0] > 0 for v in f0.values()):
            print('cameras did not stream within %.0f s: %s (log: build/bench/sim_rtf_cameras.log)'
                  % (WARMUP_TIMEOUT, f0), file=sys.stderr)
            return 1
        time.sleep(MEASURE)
        f1, s1, w1 = frames(), sim_time(), time.monotonic()
        c1, load1, r1 = proc_cpu.cpu(proc.pid), proc_cpu.load_average(), dict(rejected)
        rtf = (s1 - s0) / (w1 - w0)
        sim = s1 - s0
        rows = proc_cpu.per_sim_second(c0, c1, sim)
        print('CPU s per sim s (wall %.1f s, sim %.1f s):' % (w1 - w0, sim))
        for name, v in rows:
            if v >= 0.002:
                print('  %-40s %.3f' % (name, v))
        total = sum(v for _, v in rows)
        print('  %-40s %.3f  -> at most %.2fx on 2 idle cores' % ('total', total, 2.0 / max(total, 1e-9)))
        print('load average (1 min) %.2f before, %.2f after' % (load0[0], load1[0]))
        for k in keys:
            topic = list(RATES)[int(k[-1])]
            (n0, t0), (n1, t1) = f0[k], f1[k]
            print('%s: %.1f frames per sim second (configured %.0f Hz)' % (k.split('/')[1] + '/' + topic,
                                                                           (n1 - n0) / max(t1 - t0, 1e-9), RATES[topic]))
        print('%.1f s sim in %.1f s wall' % (sim, w1 - w0))
        print('detector frames rejected for a missing tf at their stamp during the measurement: %s'
              % (', '.join('%s %d' % (n, r1[n] - r0.get(n, 0)) for n in sorted(r1)) or 'no detector reports'))
        record('sim_rtf_cameras', rtf, 'x real time (3 UAVs, 6 cameras streaming, 2 cores)',
               'target >= 2x, never below 1x')
        return 0
    finally:
        os.killpg(proc.pid, signal.SIGINT)
        try:
            proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
        log.close()


if __name__ == '__main__':
    sys.exit(main())
