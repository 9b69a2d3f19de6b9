"""Multi-master integration test of the relay (issue 6).

Three UAVs, each with a relay node and a probe node, in three variants: 'masters': three ROS
masters on free ports of 127.0.0.1; 'netns' (root only): each master in its own network namespace
joined by veth pairs to a bridge; 'single': the default simulation's single master with the
UAVs in namespaces, talking only through their relays over loopback.  30 % packet loss and 200 ms
delay on every relay's sends (the relay's own fault injector: this kernel has no sch_netem).
Checked:
* the arena map published (latched) on uav1's master reaches uav2, and uav3 that joins later
  (latched re-send to a late joiner); a one-shot non-latched message published right after
  start reaches uav2 (the first message on a topic is not lost);
* every relay sees the others alive (heartbeats), none is ever flagged gone by mistake; after
  uav3's relay is killed, uav1 and uav2 flag it gone within 3 s;
* forged (wrong key), tampered (flipped bit) and replayed datagrams sent to uav2's relay are
  dropped and counted on its statistics topic; nothing of them is published;
* single master: no node of one UAV subscribes to a topic of another UAV's namespace.
A message that does not arrive is reported hop by hop (``hop_report``: uav1's probe published it,
uav1's relay sent it, the receiving relay received it, its probe got it), with both relays'
statistics and the end of their logs.  Relay and master ports are drawn below the kernel's
ephemeral port range (``free_ports``), where no ROS node of the test can be handed one.

Run: ``scripts/ros_env.sh python3 -m pytest test/integration -q`` (about 30 s).  The file is
also its own helper: ``... test_relay_multimaster.py probe --uav uav2 --peers uav1,uav3``.
"""
import argparse
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
import xmlrpc.client

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
sys.path.insert(0, os.path.join(ROOT, 'test', 'python'))        # also when run as the probe helper
from test_relay_core import free_ports  # noqa: E402  (ports below the ephemeral range)
UAVS = ('uav1', 'uav2', 'uav3')
LOSS, DELAY, KILL_LIMIT = 0.3, 0.2, 3.0
TOPICS = [{'name': 'mission/heartbeat', 'type': 'wall_building/Heartbeat', 'priority': 10},
          {'name': 'mapping/arena_map', 'type': 'std_msgs/String', 'latched': True,
           'compress': True, 'priority': 8},
          {'name': 'mission/first', 'type': 'std_msgs/String', 'transport': 'tcp'}]


# --- helper process on one master -----------------------------------------------------------
def probe(argv):
    """Print JSON lines of what arrives on this UAV's relay outputs; uav1 also publishes the map
    (latched) and one 'first' message as soon as its relay has subscribed."""
    import rospy
    from diagnostic_msgs.msg import DiagnosticArray
    from std_msgs.msg import String
    from wall_building.msg import RelayStatistics
    ap = argparse.ArgumentParser()
    ap.add_argument('--uav')
    ap.add_argument('--peers')
    ap.add_argument('--publish', default='')
    ap.add_argument('--duration', type=float, default=110.0)
    a = ap.parse_args(rospy.myargv(argv))
    lock = threading.Lock()

    def emit(**ev):
        ev['t'] = time.monotonic()
        with lock:
            print(json.dumps(ev), flush=True)
    rospy.init_node('probe', disable_signals=True)
    ns = '/' + a.uav
    subs, last_team = [], {}
    for peer in a.peers.split(','):
        subs.append(rospy.Subscriber('%s/relay/%s/mapping/arena_map' % (ns, peer), String,
                                     lambda m, p=peer: emit(ev='map', src=p, size=len(m.data), data=m.data[:40])))
        subs.append(rospy.Subscriber('%s/relay/%s/mission/first' % (ns, peer), String,
                                     lambda m, p=peer: emit(ev='first', src=p, data=m.data)))

    def on_team(m):
        st = {s.hardware_id: s.message for s in m.status}
        states = {s.hardware_id: dict((v.key, v.value) for v in s.values).get('state') for s in m.status}
        if (st, states) != last_team.get('v'):
            last_team['v'] = (st, states)
            emit(ev='team', status=st, states=states)
    subs.append(rospy.Subscriber(ns + '/relay/team', DiagnosticArray, on_team))
    subs.append(rospy.Subscriber(ns + '/relay/statistics', RelayStatistics,
                                 lambda m: emit(ev='stats', drops=dict(zip(m.drop_reasons, m.drop_counts)),
                                                topics={t.topic: [t.sent, t.received, t.dropped] for t in m.topics},
                                                peers=dict(zip(m.peers, m.peers_connected)))))
    emit(ev='ready')
    if a.publish:
        from wall_building.msg import ControlDiagnostics
        pub_diag = rospy.Publisher(ns + '/control_manager/diagnostics', ControlDiagnostics,
                                   queue_size=1, latch=True)
        pub_diag.publish(ControlDiagnostics(uav_name=a.uav, state='FLYING', flying_normally=True))
        with open(a.publish) as f:
            text = f.read()
        pub_map = rospy.Publisher(ns + '/mapping/arena_map', String, queue_size=1, latch=True)
        pub_map.publish(String(text))
        emit(ev='map_published')
        pub_first = rospy.Publisher(ns + '/mission/first', String, queue_size=1)
        end = time.monotonic() + 30.0
        while pub_first.get_num_connections() == 0 and time.monotonic() < end:
            time.sleep(0.01)
        pub_first.publish(String('FIRST'))
        emit(ev='published')
    end = time.monotonic() + a.duration
    while time.monotonic() < end and not rospy.is_shutdown():
        time.sleep(0.1)


# --- the test -------------------------------------------------------------------------------
class Proc:
    """A child process whose stdout lines (JSON events) are collected by a thread."""

    def __init__(self, cmd, env, log):
        self.log = open(log, 'w')
        self.p = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=self.log,
                                  text=True, start_new_session=True)
        self.events = []
        self.t = threading.Thread(target=self._read, daemon=True)
        self.t.start()

    def _read(self):
        for line in self.p.stdout:
            try:
                self.events.append(json.loads(line))
            except ValueError:
                self.log.write('stdout: ' + line)

    def kill(self):
        if self.p.poll() is None:
            os.killpg(self.p.pid, signal.SIGKILL)
        self.p.wait(10)
        self.log.close()


def set_params(uri, params, timeout=20.0):
    """Wait for the master at uri, then set params {name: value} on it."""
    m = xmlrpc.client.ServerProxy(uri)
    end = time.monotonic() + timeout
    while True:
        try:
            m.getPid('/test')
            break
        except OSError:
            if time.monotonic() > end:
                raise AssertionError('master %s did not start' % uri)
            time.sleep(0.05)
    for k, v in params.items():
        m.setParam('/test', k, v)


def netns_available():
    """True when this process may create network namespaces (root, iproute2)."""
    if os.geteuid() != 0 or not shutil.which('ip'):
        return False
    name = 'wbprobe%d' % os.getpid()
    if subprocess.run(['ip', 'netns', 'add', name], capture_output=True).returncode != 0:
        return False
    subprocess.run(['ip', 'netns', 'del', name], capture_output=True)
    return True


class Team:
    """Three UAVs, each with its own master.  netns=False: all on 127.0.0.1 with free ports.
    netns=True: each UAV in its own network namespace (its master on the namespace's own
    loopback), the three joined by veth pairs to a bridge in a fourth namespace, 10.231.0.<i>/24;
    the forger sits on the bridge (10.231.0.100)."""

    def __init__(self, tmp, netns=False, single=False):
        self.tmp, self.netns, self.single = tmp, netns, single
        tag = os.getpid() % 100000
        self.ns = {u: 'wbr%d_%d' % (i + 1, tag) for i, u in enumerate(UAVS)}
        self.br = 'wbrb_%d' % tag
        if netns:
            self.master = {u: 11311 for u in UAVS}
            self.host = {u: '10.231.0.%d' % (i + 1) for i, u in enumerate(UAVS)}
            self.relay_port = {u: 17101 + i for i, u in enumerate(UAVS)}
        else:
            self.master = dict(zip(UAVS, free_ports(1) * 3 if single else free_ports(3)))
            self.host = {u: '127.0.0.1' for u in UAVS}
            self.relay_port = dict(zip(UAVS, free_ports(3)))
        self.team = [{'name': u, 'host': self.host[u], 'port': self.relay_port[u]} for u in UAVS]
        self.key = os.path.join(tmp, 'team.key')
        self.procs = {}
        self.made_ns = []
        from wall_building.relay import generate_key_file
        assert generate_key_file(self.key)
        if netns:
            self._make_netns()

    def _ip(self, *args):
        subprocess.run(['ip'] + list(args), check=True, capture_output=True, timeout=10)

    def _make_netns(self):
        for ns in [self.br] + [self.ns[u] for u in UAVS]:
            self._ip('netns', 'add', ns)
            self.made_ns.append(ns)
            self._ip('-n', ns, 'link', 'set', 'lo', 'up')
        self._ip('-n', self.br, 'link', 'add', 'br0', 'type', 'bridge')
        self._ip('-n', self.br, 'addr', 'add', '10.231.0.100/24', 'dev', 'br0')
        self._ip('-n', self.br, 'link', 'set', 'br0', 'up')
        for i, u in enumerate(UAVS):
            v, e, ns = 'v%d' % i, 'e%d' % i, self.ns[u]
            self._ip('-n', self.br, 'link', 'add', v, 'type', 'veth', 'peer', 'name', e)
            self._ip('-n', self.br, 'link', 'set', e, 'netns', ns)
            self._ip('-n', self.br, 'link', 'set', v, 'master', 'br0')
            self._ip('-n', self.br, 'link', 'set', v, 'up')
            self._ip('-n', ns, 'link', 'set', e, 'name', 'eth0')
            self._ip('-n', ns, 'addr', 'add', '%s/24' % self.host[u], 'dev', 'eth0')
            self._ip('-n', ns, 'link', 'set', 'eth0', 'up')

    def wrap(self, where, argv):
        return (['ip', 'netns', 'exec', where] + argv) if self.netns else argv

    def env(self, uav):
        e = dict(os.environ, ROS_MASTER_URI='http://127.0.0.1:%d' % self.master[uav],
                 ROS_IP='127.0.0.1', ROS_HOME=os.path.join(self.tmp, uav), PYTHONUNBUFFERED='1')
        e.pop('ROS_HOSTNAME', None)
        os.makedirs(e['ROS_HOME'], exist_ok=True)
        return e

    def start(self, uav, cmd, role):
        self.procs[(uav, role)] = Proc(self.wrap(self.ns[uav], cmd), self.env(uav),
                                       os.path.join(self.tmp, '%s_%s.log' % (uav, role)))
        return self.procs[(uav, role)]

    def configure(self, uav):
        """Wait for the master, then set the relay's parameters on it."""
        params = {'team': self.team, 'topics': TOPICS, 'key_file': self.key,
                  'fault': {'loss': LOSS, 'delay': DELAY, 'seed': UAVS.index(uav)},
                  'heartbeat': {'rate': 10.0, 'timeout': 1.5}, 'statistics_rate': 4.0,
                  'team_rate': 20.0}
        params = {'/%s/relay/%s' % (uav, k): v for k, v in params.items()}
        uri = 'http://127.0.0.1:%d' % self.master[uav]
        if not self.netns:
            return set_params(uri, params)
        subprocess.run(self.wrap(self.ns[uav], [sys.executable, os.path.abspath(__file__), 'setparams',
                                                uri, json.dumps(params)]), check=True, timeout=30)

    def start_uav(self, uav, publish=''):
        if not (self.single and any(r == 'master' for _, r in self.procs)):
            self.start(uav, ['rosmaster', '--core', '-p', str(self.master[uav])], 'master')
        self.configure(uav)
        self.start(uav, [sys.executable, os.path.join(ROOT, 'nodes', 'relay'), '__ns:=/' + uav,
                         '__name:=relay'], 'relay')
        cmd = [sys.executable, os.path.abspath(__file__), 'probe', '--uav', uav,
               '--peers', ','.join(u for u in UAVS if u != uav), '__ns:=/' + uav]
        return self.start(uav, cmd + (['--publish', publish] if publish else []), 'probe')

    def forge(self):
        """Forged / tampered / replayed datagrams to uav2's relay, from the network."""
        dest = [self.host['uav2'], str(self.relay_port['uav2'])]
        if not self.netns:
            return send_forgeries(self.key, *dest)
        out = subprocess.run(self.wrap(self.br, [sys.executable, os.path.abspath(__file__), 'forge',
                                                 self.key] + dest),
                             check=True, timeout=30, capture_output=True, text=True, env=self.env('uav2'))
        return json.loads(out.stdout.strip().splitlines()[-1])

    def stop(self):
        for p in self.procs.values():
            try:
                p.kill()
            except Exception:     # noqa: BLE001 - best effort cleanup
                pass
        for ns in self.made_ns:
            subprocess.run(['ip', 'netns', 'del', ns], capture_output=True, timeout=10)


def wait_for(pred, timeout, what):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        r = pred()
        if r:
            return r
        time.sleep(0.05)
    raise AssertionError('timed out (%.0f s) waiting for %s' % (timeout, what))


def events(proc, ev, **match):
    return [e for e in list(proc.events) if e['ev'] == ev and all(e.get(k) == v for k, v in match.items())]


def log_tail(team, uav, role, n=12):
    proc = team.procs.get((uav, role))
    if proc is not None and not proc.log.closed:
        proc.log.flush()              # (the reader thread writes the node's stdout lines into it)
    try:
        with open(os.path.join(team.tmp, '%s_%s.log' % (uav, role))) as f:
            return ''.join(f.readlines()[-n:])
    except OSError as e:
        return '(no log: %s)' % e


def hop_report(team, what, src, dst, topic, ev, published_ev):
    """Why `what` did not arrive from src to dst: the hops (src's probe publishes on src's master ->
    src's relay sends -> dst's relay receives -> dst's probe gets it), each with its evidence from
    the probes' events and the relays' statistics, the first hop without evidence named."""
    p_src, p_dst = team.procs[(src, 'probe')], team.procs[(dst, 'probe')]
    s_src, s_dst = (events(p_src, 'stats') or [None])[-1], (events(p_dst, 'stats') or [None])[-1]
    hops = [("%s's probe published it on %s's master" % (src, src), bool(events(p_src, published_ev)),
             'probe events %s' % sorted({e['ev'] for e in p_src.events}))]
    if s_src is None:
        hops.append(("%s's relay sent it" % src, None,
                     "unknown: %s's probe never got a statistics message of its relay (the probe or "
                     "its subscription stalled)" % src))
    else:
        sent = s_src['topics'].get(topic, [0])[0]
        hops.append(("%s's relay sent it" % src, sent > 0, 'sent %d, link to %s connected: %s, drops %s'
                     % (sent, dst, s_src['peers'].get(dst), s_src['drops'])))
    if s_dst is None:
        hops.append(("%s's relay received it" % dst, None, "unknown: no statistics at %s's probe" % dst))
    else:
        got = s_dst['topics'].get(topic, [0, 0])[1]
        hops.append(("%s's relay received it" % dst, got > 0, 'received %d (heartbeats %s), drops %s'
                     % (got, s_dst['topics'].get('mission/heartbeat'), s_dst['drops'])))
    hops.append(("%s's probe got it from %s's relay" % (dst, dst), bool(events(p_dst, ev, src=src)), ''))
    first = next((name for name, ok, _ in hops if not ok), None)
    lines = ['%s lost from %s to %s; first hop without evidence: %s' % (what, src, dst, first)]
    lines += ['  [%s] %s%s' % ({True: 'ok', False: 'NO', None: '??'}[ok], name, ': ' + info if info else '')
              for name, ok, info in hops]
    for uav in (src, dst):
        lines.append("--- %s's relay log (end) ---\n%s" % (uav, log_tail(team, uav, 'relay')))
    return '\n'.join(lines)


def alive_all(proc, peers):
    ts = events(proc, 'team')
    return ts and all(ts[-1]['status'].get(p) == 'alive' for p in peers)


def send_forgeries(key_file, host, port):
    """To a relay: 50 forged (another key), 50 tampered (a flipped bit), 1 valid + 20 replays of
    it, all claiming to be uav1.  Returns the drops to expect."""
    import io
    from std_msgs.msg import String
    from wall_building.relay import Codec, load_key
    buf = io.BytesIO()
    String('INJECTED-VALID').serialize(buf)
    good = Codec(load_key(key_file), 'uav1').encode('mission/first', 'std_msgs/String', String._md5sum,
                                                    buf.getvalue(), time.time())
    buf = io.BytesIO()
    String('FORGED').serialize(buf)
    evil = Codec(os.urandom(32), 'uav1')
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    dest = (host, int(port))
    for i in range(50):
        s.sendto(evil.encode('mission/first', 'std_msgs/String', String._md5sum, buf.getvalue(), time.time()), dest)
        bad = bytearray(good)
        bad[40 + i] ^= 0x04
        s.sendto(bytes(bad), dest)
        time.sleep(0.001)
    for _ in range(21):
        s.sendto(good, dest)
        time.sleep(0.002)
    s.close()
    return {'mac': 100, 'replay': 20}


@pytest.mark.integration
@pytest.mark.parametrize('mode', ['masters', 'netns', 'single'])
def test_relay_between_three_masters(mode):
    if mode == 'netns' and not netns_available():
        pytest.skip('network namespaces need root and iproute2 (the loopback variant covers the rest)')
    from wall_building.arena import load_arena
    from wall_building.planning import map_from_arena
    import yaml
    t_start = time.monotonic()
    tmp = tempfile.mkdtemp(prefix='wb_relay_mm_')
    team = Team(tmp, netns=(mode == 'netns'), single=(mode == 'single'))
    try:
        map_file = os.path.join(tmp, 'map.yaml')
        with open(map_file, 'w') as f:
            yaml.safe_dump(map_from_arena(load_arena(os.path.join(ROOT, 'config', 'arenas', 'default.yaml'))).to_dict(), f)
        map_text = open(map_file).read()
        # uav2's consumer waits (subscribed, its relay's statistics arriving) before uav1 starts
        # and publishes at once
        p2 = team.start_uav('uav2')
        wait_for(lambda: events(p2, 'ready') and events(p2, 'stats'), 30, 'the probe and relay of uav2')
        p1 = team.start_uav('uav1', publish=map_file)
        # the delivery deadline runs from the publication: a probe that is slow to start (machine
        # under load) is reported as such, not as a lost map
        wait_for(lambda: events(p1, 'map_published'), 60, "uav1's probe to start and publish the map")
        try:
            got = wait_for(lambda: events(p2, 'map', src='uav1'), 30, 'the map at uav2')
        except AssertionError:
            raise AssertionError(hop_report(team, 'map', 'uav1', 'uav2', 'mapping/arena_map', 'map',
                                            'map_published'))
        assert got[0]['size'] == len(map_text) and got[0]['data'] == map_text[:40]
        try:
            wait_for(lambda: events(p2, 'first', src='uav1', data='FIRST'), 15, 'the first message at uav2')
        except AssertionError:
            raise AssertionError(hop_report(team, 'first message', 'uav1', 'uav2', 'mission/first',
                                            'first', 'published'))
        assert events(p1, 'published')
        # uav3 joins late: the latched map is re-sent to it
        p3 = team.start_uav('uav3')
        try:
            got3 = wait_for(lambda: events(p3, 'map', src='uav1'), 30, 'the map at the late joiner uav3')
        except AssertionError:
            raise AssertionError(hop_report(team, 'map (late joiner)', 'uav1', 'uav3', 'mapping/arena_map',
                                            'map', 'map_published'))
        assert got3[0]['size'] == len(map_text)
        for p, me in ((p1, 'uav1'), (p2, 'uav2'), (p3, 'uav3')):
            wait_for(lambda p=p, me=me: alive_all(p, [u for u in UAVS if u != me]), 20, '%s sees the team' % me)
        # the heartbeat carries uav1's control_manager state
        wait_for(lambda: [e for e in events(p2, 'team') if e['states'].get('uav1') == 'FLYING'], 10,
                 "uav1's state in its heartbeat")
        time.sleep(2.0)     # a few seconds of lossy heartbeats: nobody may be flagged gone
        # forged, tampered, replayed packets to uav2
        before = wait_for(lambda: events(p2, 'stats'), 5, 'statistics of uav2')[-1]['drops']
        expect = team.forge()
        wait_for(lambda: events(p2, 'first', data='INJECTED-VALID'), 5, 'the valid injected message')

        def counted():
            d = events(p2, 'stats')[-1]['drops']
            return all(d.get(k, 0) - before.get(k, 0) >= n for k, n in expect.items()) and d
        after = wait_for(counted, 5, 'the drops counted at uav2')
        assert after['mac'] - before.get('mac', 0) == 100
        time.sleep(0.5)
        assert len(events(p2, 'first', data='INJECTED-VALID')) == 1
        assert not events(p2, 'first', data='FORGED')
        # kill uav3's relay: its heartbeat stops
        t_kill = time.monotonic()
        team.procs[('uav3', 'relay')].kill()
        for p in (p1, p2):
            ev = wait_for(lambda p=p: [e for e in events(p, 'team') if e['t'] > t_kill
                                       and e['status'].get('uav3') == 'gone'], 10, 'uav3 flagged gone')
            assert ev[0]['t'] - t_kill <= KILL_LIMIT, 'uav3 flagged after %.2f s' % (ev[0]['t'] - t_kill)
            print('uav3 flagged gone after %.2f s' % (ev[0]['t'] - t_kill))
        for p, me in ((p1, 'uav1'), (p2, 'uav2'), (p3, 'uav3')):
            for e in events(p, 'team'):
                for u, st in e['status'].items():
                    assert st != 'gone' or (u == 'uav3' and e['t'] > t_kill), '%s saw %s gone' % (me, u)
        if mode == 'single':          # one master: no UAV subscribes in another UAV's namespace
            subs = xmlrpc.client.ServerProxy('http://127.0.0.1:%d' % team.master['uav1']).getSystemState('/t')[2][1]
            for topic, nodes in subs:
                for n in nodes:
                    owner = n.split('/')[1]
                    assert not (owner in UAVS and topic.split('/')[1] in UAVS and topic.split('/')[1] != owner), (n, topic)
        s1 = events(p1, 'stats')[-1]['drops']
        assert s1.get('fault_injected', 0) > 0          # the loss was really applied
        print('map at uav2 %.2f s, at uav3 %.2f s after its start; uav2 drops %s; uav1 drops %s'
              % (got[0]['t'] - t_start, got3[0]['t'] - t_start, after, s1))
        assert time.monotonic() - t_start < 120.0
    finally:
        team.stop()
        if os.environ.get('WB_KEEP_TMP'):
            print('logs kept in %s' % tmp)
        else:
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == '__main__':
    if len(sys.argv) > 1 and sys.argv[1] == 'probe':
        probe(sys.argv[2:])
    elif len(sys.argv) == 4 and sys.argv[1] == 'setparams':
        set_params(sys.argv[2], json.loads(sys.argv[3]))
    elif len(sys.argv) == 5 and sys.argv[1] == 'forge':
        print(json.dumps(send_forgeries(*sys.argv[2:])))
    else:
        sys.exit(pytest.main([__file__, '-q', '-s']))
