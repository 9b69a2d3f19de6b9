"""The processes of one trial: a ROS master on a free port and ``roslaunch trial.launch``.

The launch runs in its own session (process group), its output in ``launch.log``; ``stop()`` sends
it SIGINT (roslaunch then stops every node with SIGINT, so rosbag closes the bag), then SIGTERM
and SIGKILL to the group after timeouts.  Nothing here knows about the evaluation.
"""
import os
import signal
import socket
import subprocess
import time
import xml.etree.ElementTree as ET

import rosgraph


def free_port():
    s = socket.socket()
    s.bind(('127.0.0.1', 0))
    port = s.getsockname()[1]
    s.close()
    return port


def launch_args_declared(path):
    """{name: has_default} of the <arg> tags of a launch file (top level only)."""
    root = ET.parse(path).getroot()
    return {a.get('name'): ('default' in a.attrib or 'value' in a.attrib) for a in root.findall('arg')}


class LaunchSession:
    def __init__(self, launch_file, args, log_path, port=None):
        self.port = port or free_port()
        self.uri = 'http://localhost:%d' % self.port
        self.cmd = ['roslaunch', '--skip-log-check', '-p', str(self.port), launch_file] + \
            ['%s:=%s' % (k, v) for k, v in args.items()]
        self.log_path = log_path
        self.proc = None

    def start(self):
        env = dict(os.environ, ROS_MASTER_URI=self.uri)
        self.log = open(self.log_path, 'w')
        self.log.write('# %s\n' % ' '.join(self.cmd))
        self.log.flush()
        self.proc = subprocess.Popen(self.cmd, stdout=self.log, stderr=subprocess.STDOUT, env=env,
                                     start_new_session=True)

    def alive(self):
        return self.proc is not None and self.proc.poll() is None

    def wait_master(self, timeout=60.0):
        """Wait (wall time) until the master answers and /use_sim_time is set; False on timeout
        or when roslaunch exited."""
        master = rosgraph.Master('/trial_runner', master_uri=self.uri)
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if not self.alive():
                return False
            try:
                if master.is_online() and master.hasParam('/use_sim_time'):
                    return True
            except Exception:        # the master is still starting
                pass
            time.sleep(0.1)
        return False

    def log_tail(self, n=30):
        try:
            with open(self.log_path, errors='replace') as f:
                return ''.join(f.readlines()[-n:])
        except OSError:
            return ''

    def stop(self, timeout=40.0):
        """SIGINT to roslaunch, wait, then SIGTERM / SIGKILL its process group; return its code."""
        if self.proc is None:
            return None
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
            try:
                self.proc.wait(timeout)
            except subprocess.TimeoutExpired:
                for sig in (signal.SIGTERM, signal.SIGKILL):
                    try:
                        os.killpg(self.proc.pid, sig)
                    except ProcessLookupError:
                        break
                    try:
                        self.proc.wait(10.0)
                        break
                    except subprocess.TimeoutExpired:
                        continue
        try:                           # stray children of the group (none expected)
            os.killpg(self.proc.pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass
        self.log.close()
        return self.proc.returncode
