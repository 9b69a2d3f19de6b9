"""Relay core over loopback without ROS: delivery, latched re-send to late joiners, no echo, type and
md5 checks, rate limit, UDP -> TCP for large packets, fault injector, priorities."""
import random
import socket
import threading
import time

import pytest

from wall_building.relay import Codec, RelayCore, config_from_params
from wall_building.relay.transport import FaultInjector, PriorityQueue

KEY = b'team-key-for-tests-0123456789abc'
MD5 = {'std_msgs/String': '992ce8a1687cec8c8bd883ec73ca41d1', 'wall_building/Heartbeat': 'a' * 32}
TOPICS = [{'name': 'hb', 'type': 'std_msgs/String', 'priority': 5},
          {'name': 'map', 'type': 'std_msgs/String', 'latched': True, 'compress': True},
          {'name': 'slow', 'type': 'std_msgs/String', 'rate': 10.0},
          {'name': 'beat', 'type': 'wall_building/Heartbeat'}]


def _port_range():
    """[lo, hi) of the ports tests give to relays: below the kernel's ephemeral range, so that no
    process of a test (a ROS node's servers bind port 0) can be handed one before the relay binds
    it, and above the block simulation.launch draws from (20000-28700)."""
    try:
        with open('/proc/sys/net/ipv4/ip_local_port_range') as f:
            ephemeral = int(f.read().split()[0])
    except (OSError, ValueError, IndexError):
        ephemeral = 32768
    return 28700, min(ephemeral, 32768)


def free_ports(n):
    """n ports free for both UDP and TCP on 127.0.0.1 (random in _port_range)."""
    lo, hi = _port_range()
    rng = random.Random()          # OS-seeded: concurrent test runs pick different ports
    out, socks = [], []
    for _ in range(2000):
        if len(out) == n:
            break
        port = rng.randrange(lo, hi) if hi - lo > 100 else 0
        t = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        u = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            t.bind(('127.0.0.1', port))
            u.bind(('127.0.0.1', t.getsockname()[1]))
        except OSError:
            t.close()
            u.close()
            continue
        if t.getsockname()[1] in out:
            t.close()
            u.close()
            continue
        socks += [t, u]
        out.append(t.getsockname()[1])
    for s in socks:
        s.close()
    if len(out) < n:
        raise RuntimeError('no %d free ports in [%d, %d)' % (n, lo, hi))
    return out


class Sink:
    def __init__(self):
        self.items, self.cv = [], threading.Condition()

    def __call__(self, sender, t, type_, md5, payload, latched):
        with self.cv:
            self.items.append((sender, t.name, payload, latched, time.monotonic()))
            self.cv.notify_all()

    def wait(self, pred, timeout=5.0):
        end = time.monotonic() + timeout
        with self.cv:
            while not pred(self.items):
                left = end - time.monotonic()
                if left <= 0:
                    return False
                self.cv.wait(left)
        return True

    def on(self, topic):
        return [i for i in self.items if i[1] == topic]


@pytest.fixture
def team():
    ports = free_ports(2)
    members = [{'name': 'uav1', 'host': '127.0.0.1', 'port': ports[0]},
               {'name': 'uav2', 'host': '127.0.0.1', 'port': ports[1]}]
    cores = []

    def make(name, md5=MD5, **kw):
        sink = Sink()
        core = RelayCore(config_from_params(name, members, TOPICS, **kw), KEY, sink, md5.get)
        core.sink = core_sink = sink   # noqa: F841
        cores.append(core)
        return core.start()
    yield make, members
    for c in cores:
        c.stop()


def test_delivery_latched_late_joiner_no_repeat(team):
    make, _ = team
    a = make('uav1')
    a.offer('map', b'MAP' * 1000, 'std_msgs/String', MD5['std_msgs/String'])
    time.sleep(0.5)                                   # uav2 is not up yet
    b = make('uav2')
    assert b.sink.wait(lambda it: any(i[1] == 'map' for i in it)), 'latched map not re-sent'
    got = b.sink.on('map')[0]
    assert got[0] == 'uav1' and got[2] == b'MAP' * 1000 and got[3]
    for i in range(20):
        a.offer('hb', b'%d' % i, 'std_msgs/String', MD5['std_msgs/String'])
    assert b.sink.wait(lambda it: len([i for i in it if i[1] == 'hb']) == 20)
    assert [i[2] for i in b.sink.on('hb')] == [b'%d' % i for i in range(20)]
    # the TCP link breaks and reconnects: the map is re-sent, but not published twice
    for link in a.links.values():
        link.connected and link.queue.put(0, b'\0' * 8)   # garbage frame: the receiver hangs up
    time.sleep(1.5)
    assert len(b.sink.on('map')) == 1
    s = b.snapshot()
    hb = [t for t in s['topics'] if t['topic'] == 'hb'][0]
    assert hb['received'] == 20 and s['peers'][0]['name'] == 'uav1' and s['peers'][0]['age'] >= 0


def test_no_echo_and_checks(team):
    make, members = team
    a, b = make('uav1'), make('uav2', md5={'std_msgs/String': 'f' * 32})
    a.offer('hb', b'x', 'std_msgs/String', MD5['std_msgs/String'], echo=True)
    a.offer('hb', b'y', 'wall_building/Heartbeat', MD5['std_msgs/String'])
    assert a.drops['echo'] == 1 and a.drops['type_mismatch'] == 1
    a.offer('hb', b'z', 'std_msgs/String', MD5['std_msgs/String'])           # md5 differs at b
    a.offer('beat', b'w', 'wall_building/Heartbeat', 'a' * 32)               # type unknown at b
    time.sleep(0.5)
    assert b.sink.items == []
    assert b.drops.get('md5_mismatch') == 1 and b.drops.get('unknown_type') == 1
    # a packet claiming to come from the receiver itself (a loop) is dropped
    me = Codec(KEY, 'uav2')
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.sendto(me.encode('hb', 'std_msgs/String', MD5['std_msgs/String'], b'loop', time.time()),
             ('127.0.0.1', members[1]['port']))
    s.sendto(Codec(KEY, 'uav7').encode('hb', 'std_msgs/String', MD5['std_msgs/String'], b'?', time.time()),
             ('127.0.0.1', members[1]['port']))
    s.close()
    time.sleep(0.3)
    assert b.drops.get('echo') == 1 and b.drops.get('unknown_sender') == 1


def test_rate_limit_latest_wins(team):
    make, _ = team
    a, b = make('uav1'), make('uav2')
    t0 = time.monotonic()
    for i in range(60):
        a.offer('slow', b'%d' % i, 'std_msgs/String', MD5['std_msgs/String'])
        time.sleep(0.005)
    dur = time.monotonic() - t0
    assert b.sink.wait(lambda it: any(i[2] == b'59' for i in it), 2.0), 'last message lost'
    n = len(b.sink.on('slow'))
    assert 2 <= n <= dur * 10.0 + 2
    assert a.snapshot()['drops']['rate_limited'] == 60 - n


def test_large_message_goes_over_tcp(team):
    make, _ = team
    a, b = make('uav1', max_udp_payload=500), make('uav2', max_udp_payload=500)
    time.sleep(0.3)
    big = bytes(range(256)) * 40
    a.offer('hb', big, 'std_msgs/String', MD5['std_msgs/String'])
    assert b.sink.wait(lambda it: any(i[2] == big for i in it))
    huge = bytes(range(256)) * 1000                  # 256 kB: more than a UDP datagram can carry
    a.offer('hb', huge, 'std_msgs/String', MD5['std_msgs/String'])
    assert b.sink.wait(lambda it: any(i[2] == huge for i in it))


def test_fault_injection_loss_and_delay(team):
    make, _ = team
    a, b = make('uav1', fault_loss=0.3, fault_delay=0.2, fault_seed=3), make('uav2')
    time.sleep(0.3)
    sent = {}
    for i in range(300):
        sent[b'%d' % i] = time.monotonic()
        a.offer('hb', b'%d' % i, 'std_msgs/String', MD5['std_msgs/String'])
        time.sleep(0.002)
    time.sleep(0.6)
    got = b.sink.on('hb')
    assert 0.6 * 300 <= len(got) <= 0.8 * 300
    lat = [i[4] - sent[i[2]] for i in got]
    assert min(lat) >= 0.19 and max(lat) < 0.5


def test_priority_queue_order_and_overflow():
    q = PriorityQueue(3)
    for prio, item in ((0, 'low1'), (5, 'high'), (0, 'low2'), (1, 'mid')):
        q.put(prio, item)
    assert q.dropped == 1 and [q.get(0) for _ in range(3)] == ['high', 'mid', 'low1']
    assert q.get(0.01) is None


def test_fault_injector_validation():
    with pytest.raises(ValueError):
        FaultInjector(loss=1.0)
    f = FaultInjector(loss=0.5, seed=1)
    out = []
    for i in range(1000):
        f.apply(out.append, i)
    assert 400 < len(out) < 600 and f.dropped == 1000 - len(out)


def test_offer_before_start_is_counted():
    ports = free_ports(2)
    members = [{'name': 'uav1', 'host': '127.0.0.1', 'port': ports[0]},
               {'name': 'uav2', 'host': '127.0.0.1', 'port': ports[1]}]
    core = RelayCore(config_from_params('uav1', members, TOPICS), KEY, Sink(), MD5.get)
    core.offer('hb', b'x', 'std_msgs/String', MD5['std_msgs/String'])
    assert core.drops == {'not_started': 1}
