"""Relay packet codec: round trip, HMAC, replay window, freshness, size limits, keys, framing."""
import hashlib
import hmac
import os
import stat
import struct
import zlib

import pytest

from wall_building.relay import codec as C
from wall_building.relay import Codec, DecodeError, ReplayWindow, RateLimiter, config_from_params
from wall_building.relay import generate_key_file, load_key

KEY = bytes(range(32))
MD5 = '992ce8a1687cec8c8bd883ec73ca41d1'      # std_msgs/String
NOW = 1.0e9


def pair(**kw):
    return Codec(KEY, 'uav1', **kw), Codec(KEY, 'uav2', **kw)


def reason(rx, data, now=NOW):
    with pytest.raises(DecodeError) as e:
        rx.decode(data, now)
    return e.value.reason


@pytest.mark.parametrize('flags', [0, C.FLAG_COMPRESSED, C.FLAG_LATCHED, C.FLAG_COMPRESSED | C.FLAG_LATCHED])
def test_round_trip(flags):
    tx, rx = pair()
    payload = b'\x05\x00\x00\x00hello' * 40
    pkt = tx.encode('mapping/arena_map', 'std_msgs/String', MD5, payload, NOW, flags)
    p = rx.decode(pkt, NOW + 0.3)
    assert (p.sender, p.topic, p.type, p.md5, p.payload) == ('uav1', 'mapping/arena_map',
                                                              'std_msgs/String', MD5, payload)
    assert p.latched == bool(flags & C.FLAG_LATCHED) and p.stamp == NOW and p.seq == 1
    assert p.session == tx.session and p.wire_size == len(pkt)
    if flags & C.FLAG_COMPRESSED:
        assert len(pkt) < len(payload)


def test_every_flipped_bit_is_rejected():
    tx, rx = pair()
    pkt = tx.encode('mission/heartbeat', 'wall_building/Heartbeat', MD5, os.urandom(60), NOW)
    seen = set()
    for bit in range(len(pkt) * 8):
        bad = bytearray(pkt)
        bad[bit // 8] ^= 1 << (bit % 8)
        seen.add(reason(rx, bytes(bad)))
    assert seen <= {'mac', 'magic', 'version'} and 'mac' in seen
    assert rx.decode(pkt, NOW).seq == 1           # the intact packet still passes afterwards


def test_wrong_key_and_truncation():
    tx = Codec(b'k' * 32, 'uav1')
    rx = Codec(KEY, 'uav2')
    pkt = tx.encode('a', 'std_msgs/String', MD5, b'x', NOW)
    assert reason(rx, pkt) == 'mac'
    good = Codec(KEY, 'uav1').encode('a', 'std_msgs/String', MD5, b'xyz', NOW)
    assert reason(rx, good[:-1]) == 'mac'
    assert reason(rx, good + b'\0') == 'mac'
    assert reason(rx, good[:20]) == 'short'
    assert reason(rx, b'') == 'short'


def test_replay_rejected():
    tx, rx = pair()
    pkts = [tx.encode('a', 'std_msgs/String', MD5, b'%d' % i, NOW) for i in range(5)]
    rx.decode(pkts[0], NOW)
    assert reason(rx, pkts[0]) == 'replay'
    rx.decode(pkts[3], NOW)                       # out of order within the window: fine
    rx.decode(pkts[1], NOW)
    assert reason(rx, pkts[3]) == 'replay'
    assert reason(rx, pkts[1]) == 'replay'
    # a restarted sender (new session) is accepted from seq 1 again
    tx2 = Codec(KEY, 'uav1')
    assert rx.decode(tx2.encode('a', 'std_msgs/String', MD5, b'n', NOW), NOW).seq == 1


def test_replay_window():
    w = ReplayWindow(size=64)
    assert w.check('a', 1, 100)
    assert not w.check('a', 1, 100)
    assert w.check('a', 1, 50)                    # 50 below the highest: inside the window
    assert not w.check('a', 1, 36)                # 64 below: too old
    assert w.check('a', 1, 1000) and w.check('a', 1, 999) and not w.check('a', 1, 999)
    assert w.check('b', 1, 100) and w.check('a', 2, 100)


def test_stale_and_future_stamps():
    tx, rx = pair(max_age=5.0)
    assert reason(rx, tx.encode('a', 'std_msgs/String', MD5, b'', NOW - 6.0)) == 'stale'
    assert reason(rx, tx.encode('a', 'std_msgs/String', MD5, b'', NOW + 6.0)) == 'stale'
    assert reason(rx, tx.encode('a', 'std_msgs/String', MD5, b'', float('nan'))) == 'stale'
    rx.decode(tx.encode('a', 'std_msgs/String', MD5, b'', NOW - 4.0), NOW)


def test_size_limits():
    tx, rx = pair(max_datagram=2000, max_message=10000)
    assert reason(rx, b'\0' * 2001) == 'oversize'
    with pytest.raises(ValueError):
        tx.encode('a', 'std_msgs/String', MD5, b'\0' * 10001, NOW)
    # a zip bomb signed with the key: decompression stops at max_message
    body = tx.encode('a', 'std_msgs/String', MD5, b'', NOW)
    bomb = zlib.compress(b'\0' * 1_500_000, 9)
    assert len(bomb) < 1900
    pkt = _resign(body, payload=bomb, flags=C.FLAG_COMPRESSED)
    assert reason(rx, pkt) == 'oversize'
    junk = _resign(tx.encode('a', 'std_msgs/String', MD5, b'', NOW), payload=b'notzlib', flags=C.FLAG_COMPRESSED)
    assert reason(rx, junk) == 'decompress'


def _resign(pkt, payload=None, flags=None, raw_tail=None):
    """A packet with a changed payload / flags and a valid HMAC (what a key holder could send)."""
    plen = len(Codec(KEY, 'probe').decode(pkt, NOW).payload)
    body = bytearray(pkt[:-C.MAC_SIZE])
    if flags is not None:
        body[6] = flags
    if payload is not None:
        body = body[:len(body) - plen - 4] + struct.pack('!I', len(payload)) + payload
    if raw_tail is not None:
        body += raw_tail
    return bytes(body) + hmac.new(KEY, bytes(body), hashlib.sha256).digest()


def test_malformed_but_authentic():
    tx, rx = pair()
    pkt = tx.encode('a', 'std_msgs/String', MD5, b'abc', NOW)
    assert reason(rx, _resign(pkt, raw_tail=b'tail')) == 'malformed'
    assert reason(rx, _resign(pkt, flags=0x80)) == 'malformed'


def test_keys(tmp_path):
    with pytest.raises(ValueError, match='no default'):
        load_key(None, None)
    with pytest.raises(ValueError, match='need >= 16'):
        load_key(text='short')
    path = str(tmp_path / 'team.key')
    assert generate_key_file(path) and not generate_key_file(path)
    assert stat.S_IMODE(os.stat(path).st_mode) == 0o600
    k = load_key(path)
    assert len(k) == 32 and k.hex() == open(path).read().strip()
    with pytest.raises(ValueError):
        Codec(b'short', 'uav1')


def test_frame_reader():
    r = C.FrameReader(max_frame=100)
    data = C.frame(b'a' * 10) + C.frame(b'b' * 20)
    assert r.feed(data[:7]) == [] and r.feed(data[7:]) == [b'a' * 10, b'b' * 20]
    with pytest.raises(DecodeError):
        r.feed(struct.pack('!I', 101))


def test_rate_limiter_latest_wins():
    lim = RateLimiter(2.0)
    assert lim.offer('a', 0.0) == 'a'
    assert lim.offer('b', 0.1) is None and lim.offer('c', 0.2) is None
    assert lim.poll(0.4) is None and lim.poll(0.5) == 'c' and lim.replaced == 1
    assert lim.poll(2.0) is None


def test_config_validation():
    team = [{'name': 'uav1', 'host': '127.0.0.1', 'port': 17101},
            {'name': 'uav2', 'host': '127.0.0.1', 'port': 17102}]
    topics = [{'name': 'mission/heartbeat', 'type': 'wall_building/Heartbeat'}]
    cfg = config_from_params('uav1', team, topics, fault_loss=0.3)
    assert cfg.port == 17101 and [p.name for p in cfg.peers] == ['uav2'] and cfg.fault_loss == 0.3
    with pytest.raises(ValueError, match='no entry'):
        config_from_params('uav9', team, topics)
    with pytest.raises(ValueError, match='transport'):
        config_from_params('uav1', team, [dict(topics[0], transport='sctp')])
    with pytest.raises(ValueError, match='unknown key'):
        config_from_params('uav1', team, [dict(topics[0], rat=5)])
    with pytest.raises(ValueError, match='fault_loss'):
        config_from_params('uav1', team, topics, fault_loss=1.0)
    with pytest.raises(ValueError, match='unknown relay parameter'):
        config_from_params('uav1', team, topics, max_dgram=10)
    with pytest.raises(ValueError, match='expected a number'):
        config_from_params('uav1', team, topics, max_age='soon')
    assert config_from_params('uav1', team, topics, max_age='5', fault_seed=None).max_age == 5.0


def test_shipped_config_is_valid():
    import yaml
    path = os.path.join(os.path.dirname(__file__), '..', '..', 'config', 'relay.yaml')
    with open(path) as f:
        d = yaml.safe_load(f)
    limits = dict(d['limits'], **{'fault_' + k: v for k, v in d['fault'].items()})
    for uav in ('uav1', 'uav2', 'uav3'):
        cfg = config_from_params(uav, d['team'], d['topics'], **limits)
        assert len(cfg.peers) == 2 and cfg.fault_loss == 0.0 and cfg.fault_delay == 0.0
    names = {t['name'] for t in d['topics']}
    assert {'mission/heartbeat', 'arena_map', 'mission/target', 'mission/plan_progress'} <= names
    assert d['heartbeat']['topic'] in names
    assert not d.get('key') and not d['key_file']          # no key shipped in the repository
    with pytest.raises(ValueError):
        load_key(d['key_file'] or None, d.get('key') or None)
