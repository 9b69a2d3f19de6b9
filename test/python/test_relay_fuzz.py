"""Fuzz: 12,000 garbage datagrams of many kinds sent to a relay receiver on 127.0.0.1, interleaved
with valid traffic.  The receiver keeps running, counts every garbage datagram as a drop, delivers
none of them, and delivers every valid message intact and in order."""
import hashlib
import hmac
import random
import socket
import struct
import time
import zlib

from wall_building.relay import Codec, RelayCore, config_from_params
from wall_building.relay import codec as C

from test_relay_core import KEY, MD5, Sink, free_ports

N_GARBAGE = 12000
BATCH = 400
MD = MD5['std_msgs/String']


def signed(body):
    return body + hmac.new(KEY, body, hashlib.sha256).digest()


def garbage(rng, valid_pool, tx):
    """One garbage datagram and the drop reason(s) it may be counted under."""
    kind = rng.randrange(10)
    if kind == 0:
        return rng.randbytes(rng.randrange(0, 1500))
    if kind == 1:                       # plausible header, random rest
        return C.MAGIC + bytes([C.VERSION]) + rng.randbytes(rng.randrange(0, 1200))
    pkt = rng.choice(valid_pool)
    if kind == 2:                       # 1-3 flipped bits
        b = bytearray(pkt)
        for _ in range(rng.randrange(1, 4)):
            i = rng.randrange(len(b) * 8)
            b[i // 8] ^= 1 << (i % 8)
        return bytes(b)
    if kind == 3:
        return pkt[:rng.randrange(0, len(pkt))]
    if kind == 4:
        return pkt + rng.randbytes(rng.randrange(1, 50))
    if kind == 5:                       # replay of an already delivered packet
        return pkt
    if kind == 6:                       # oversize
        return rng.randbytes(9000 + rng.randrange(3000))
    if kind == 7:                       # another key
        return Codec(b'x' * 32, 'uav1', session=7).encode('hb', 'std_msgs/String', MD, b'evil', time.time())
    if kind == 8:                       # authentic but malformed: lengths that do not add up
        return signed(pkt[:-C.MAC_SIZE] + rng.randbytes(rng.randrange(1, 20)))
    # authentic zip bomb / corrupt zlib / unknown topic
    sub = rng.randrange(3)
    if sub == 0:
        pl, flags, topic = zlib.compress(b'\0' * 1_000_000, 9), C.FLAG_COMPRESSED, 'hb'
    elif sub == 1:
        pl, flags, topic = rng.randbytes(100), C.FLAG_COMPRESSED, 'hb'
    else:
        pl, flags, topic = b'', 0, 'no/such/topic'
    p = tx.encode(topic, 'std_msgs/String', MD, b'', time.time(), flags=0)
    body = bytearray(p[:-C.MAC_SIZE][:-4])
    body[6] = flags
    return signed(bytes(body) + struct.pack('!I', len(pl)) + pl)


def test_fuzz_receiver_survives_and_delivers():
    ports = free_ports(2)
    team = [{'name': 'uav1', 'host': '127.0.0.1', 'port': ports[0]},
            {'name': 'uav2', 'host': '127.0.0.1', 'port': ports[1]}]
    sink = Sink()
    rx = RelayCore(config_from_params('uav2', team, [{'name': 'hb', 'type': 'std_msgs/String'}],
                                      max_datagram=8000, max_message=100000),
                   KEY, sink, MD5.get).start()
    tx = Codec(KEY, 'uav1')
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    dest = ('127.0.0.1', ports[1])
    rng = random.Random(20200225)
    pool, valid, sent_garbage = [], [], 0
    t_end = time.monotonic() + 90.0

    def processed():
        return sum(v for k, v in rx.drops.items()) + len(sink.items)
    try:
        total = 0
        while sent_garbage < N_GARBAGE and time.monotonic() < t_end:
            payload = b'valid %d' % len(valid)
            pkt = tx.encode('hb', 'std_msgs/String', MD, payload, time.time())
            s.sendto(pkt, dest)
            valid.append(payload)
            pool.append(pkt)
            total += 1
            for _ in range(BATCH // 10):
                s.sendto(garbage(rng, pool, tx), dest)
                sent_garbage += 1
                total += 1
            if len(valid) % 10 == 0:        # pace: let the receiver catch up (no kernel drops)
                deadline = time.monotonic() + 10.0
                while processed() < total and time.monotonic() < deadline:
                    time.sleep(0.002)
        deadline = time.monotonic() + 10.0
        while processed() < total and time.monotonic() < deadline:
            time.sleep(0.01)
        assert sent_garbage >= 10000
        assert rx.udp._t.is_alive(), 'receiver thread died'
        assert rx.udp.errors == 0
        # every valid message delivered once, intact, in order; no garbage delivered
        assert [i[2] for i in sink.items] == valid
        assert sum(rx.drops.values()) == sent_garbage, rx.drops
        for reason in ('mac', 'short', 'oversize', 'replay', 'malformed', 'decompress', 'unknown_topic'):
            assert rx.drops.get(reason, 0) > 0, (reason, rx.drops)
        # and it still works afterwards
        s.sendto(tx.encode('hb', 'std_msgs/String', MD, b'after', time.time()), dest)
        assert sink.wait(lambda it: it and it[-1][2] == b'after', 2.0)
    finally:
        s.close()
        rx.stop()
