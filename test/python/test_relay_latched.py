"""Latched messages whose only copy is lost on the way still arrive (issue 6: the relay never loses
the first latched message on a topic).  The receiver acknowledges latched messages in its hellos;
the sender re-sends what is not acknowledged and restarts a link that swallows its re-sends.

Loss paths built here: the only copy rejected as stale (the receiver stalled longer than max_age,
as in the integration test under load), the consumer raising on the first delivery, a TCP
connection that accepts frames and never delivers them (dead peer, half-open Wi-Fi link), a
connection of the link to itself.  Plus: the hello table format, and that an idle incoming TCP
connection is still closed."""
import socket
import threading
import time

import pytest

from test_relay_core import KEY, MD5, Sink, free_ports
from wall_building.relay import RelayCore, config_from_params
from wall_building.relay import codec as C
from wall_building.relay import transport as T

TOPICS = [{'name': 'map', 'type': 'std_msgs/String', 'latched': True, 'compress': True},
          {'name': 'hb', 'type': 'std_msgs/String'}]
FAST = {'hello_period': 0.2, 'latched_retry': 0.6}     # acknowledgements every 0.2 s
MAP = b'ARENA-MAP ' * 300


class SkewedClock:
    """Wall clock of a sender; while armed, calls from the arming thread are `skew` [s] late
    (the packets offered from that thread are stamped too old: stale at the receiver)."""

    def __init__(self):
        self.skew, self.thread = 0.0, None

    def arm(self, skew):
        self.skew, self.thread = skew, threading.current_thread()

    def disarm(self):
        self.thread = None

    def __call__(self):
        return time.time() - (self.skew if threading.current_thread() is self.thread else 0.0)


@pytest.fixture
def team():
    ports = free_ports(2)
    members = [{'name': 'uav1', 'host': '127.0.0.1', 'port': ports[0]},
               {'name': 'uav2', 'host': '127.0.0.1', 'port': ports[1]}]
    cores = []

    def make(name, sink=None, wall=time.time, **kw):
        sink = sink or Sink()
        core = RelayCore(config_from_params(name, members, TOPICS, **dict(FAST, **kw)), KEY, sink,
                         MD5.get, wall=wall)
        core.sink = sink
        cores.append(core)
        return core.start()
    yield make
    for c in cores:
        c.stop()


def wait(pred, timeout=5.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if pred():
            return True
        time.sleep(0.01)
    return False


def maps(core):
    return [i for i in core.sink.on('map') if i[2] == MAP]


def test_only_copy_dropped_as_stale_is_resent(team):
    clock = SkewedClock()
    b, a = team('uav2'), team('uav1', wall=clock)
    assert wait(lambda: a.links['uav2'].connected and b.peer_seen.get('uav1'))
    clock.arm(60.0)                       # the map is stamped 60 s old: the receiver drops it
    a.offer('map', MAP, 'std_msgs/String', MD5['std_msgs/String'])
    clock.disarm()
    assert wait(lambda: b.drops.get('stale', 0) >= 1), 'the first copy was not dropped as stale'
    assert b.sink.wait(lambda it: len(maps(b)) == 1, 5.0), \
        'latched map lost: its only copy was stale and it was never re-sent'
    assert a.latched_resends >= 1 and maps(b)[0][0] == 'uav1' and maps(b)[0][3]
    time.sleep(4 * FAST['latched_retry'])          # acknowledged: no further re-sends, no repeat
    n = a.latched_resends
    time.sleep(2 * FAST['latched_retry'])
    assert a.latched_resends == n and len(maps(b)) == 1


class FailingOnce(Sink):
    """A consumer that raises on its first message."""

    def __init__(self):
        super().__init__()
        self.calls = 0

    def __call__(self, *args):
        self.calls += 1
        if self.calls == 1:
            raise RuntimeError('consumer not ready')
        super().__call__(*args)


def test_delivery_error_is_not_acknowledged(team):
    b, a = team('uav2', sink=FailingOnce()), team('uav1')
    assert wait(lambda: a.links['uav2'].connected)
    a.offer('map', MAP, 'std_msgs/String', MD5['std_msgs/String'])
    assert b.sink.wait(lambda it: len(it) == 1, 5.0), 'latched map lost after a failed delivery'
    assert b.drops.get('deliver_error') == 1 and b.sink.calls == 2
    time.sleep(4 * FAST['latched_retry'])
    assert len(maps(b)) == 1 and b.sink.calls == 2


def test_connection_that_swallows_frames_is_restarted(team):
    b = team('uav2')
    handle, dead = b.server.handler, []

    def swallow_first_connection(data, addr):
        if not dead:
            dead.append(addr)
        return True if addr == dead[0] else handle(data, addr)
    b.server.handler = swallow_first_connection        # connection 1 is a black hole
    a = team('uav1')
    assert wait(lambda: a.links['uav2'].connected and dead)
    a.offer('map', MAP, 'std_msgs/String', MD5['std_msgs/String'])
    assert b.sink.wait(lambda it: len(maps(b)) == 1, 8.0), 'latched map lost in a dead connection'
    assert a.link_restarts >= 1 and a.links['uav2'].restarts >= 1 and a.links['uav2'].connects >= 2
    assert a.latched_resends >= 2


def test_new_latched_value_replaces_the_acknowledged_one(team):
    b, a = team('uav2'), team('uav1')
    assert wait(lambda: a.links['uav2'].connected)
    a.offer('map', MAP, 'std_msgs/String', MD5['std_msgs/String'])
    assert b.sink.wait(lambda it: len(b.sink.on('map')) == 1)
    a.offer('map', b'v2', 'std_msgs/String', MD5['std_msgs/String'])
    assert b.sink.wait(lambda it: len(b.sink.on('map')) == 2)
    time.sleep(4 * FAST['latched_retry'])
    assert [i[2] for i in b.sink.on('map')] == [MAP, b'v2'] and a.latched_resends == 0


def test_latched_table_round_trip_and_garbage():
    d = C.latched_digest(b'x')
    body = C.latched_table({'map': d, 'mission/plan_progress': None})
    assert C.parse_latched_table(body) == {'map': d, 'mission/plan_progress': None}
    assert C.parse_latched_table(b'') is None and C.parse_latched_table(C.latched_table({})) == {}
    for bad in (b'latched/1\nmap', b'latched/1\nmap zz', b'latched/1\nma p ' + d.encode(),
                b'latched/1\n\xff ' + d.encode(), b'latched/2\nmap -', b'latched/1\nmap ' + b'G' * 32):
        assert C.parse_latched_table(bad) is None, bad


def test_config_latched_retry_validated():
    members = [{'name': 'uav1', 'host': '127.0.0.1', 'port': 1}, {'name': 'uav2', 'host': '127.0.0.1', 'port': 2}]
    assert config_from_params('uav1', members, TOPICS).latched_retry == 3.0
    with pytest.raises(ValueError, match='latched_retry'):
        config_from_params('uav1', members, TOPICS, hello_period=1.0, latched_retry=0.5)


def self_connected_socket():
    """A TCP socket connected to itself (simultaneous open to its own port)."""
    for _ in range(20):
        port = free_ports(1)[0]
        s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        s.bind(('127.0.0.1', port))
        try:
            s.connect(('127.0.0.1', port))
            return s
        except OSError:
            s.close()
    pytest.skip('this kernel does not make self-connected sockets')


def test_link_refuses_a_connection_to_itself(monkeypatch):
    got = []
    server = T.TcpServer('127.0.0.1', 0, lambda data, addr: got.append(data), 1 << 20).start()
    real, fakes = socket.create_connection, [self_connected_socket()]
    assert T.self_connected(fakes[0])

    def connect(addr, timeout=None):
        return fakes.pop() if fakes else real(addr, timeout=timeout)
    monkeypatch.setattr(T.socket, 'create_connection', connect)
    link = T.TcpLink(server.address, name='uav2').start()
    try:
        link.send(b'payload-one')
        assert wait(lambda: got == [b'payload-one'], 5.0), 'the frame went into the self-connection'
        assert link.self_connects == 1 and link.connects == 1
        assert not T.self_connected(socket.create_connection(server.address))
    finally:
        link.stop()
        server.stop()


def test_idle_incoming_connection_is_closed_and_active_one_kept():
    got = []
    server = T.TcpServer('127.0.0.1', 0, lambda data, addr: got.append(data), 1 << 20,
                         idle_timeout=0.5).start()
    try:
        idle, active = socket.create_connection(server.address), socket.create_connection(server.address)
        idle.settimeout(3.0)
        t0 = time.monotonic()
        for i in range(8):
            active.sendall(C.frame(b'%d' % i))
            time.sleep(0.15)
        assert idle.recv(1) == b'' and time.monotonic() - t0 < 2.0     # closed by the server
        active.sendall(C.frame(b'last'))
        assert wait(lambda: got and got[-1] == b'last', 2.0)
        assert got == [b'%d' % i for i in range(8)] + [b'last']
    finally:
        server.stop()
