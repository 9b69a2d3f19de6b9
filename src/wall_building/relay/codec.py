"""Packet codec of the inter-master relay, ROS-free (stdlib only).

Every UDP datagram / TCP frame is one packet::

    fixed header (big-endian, 34 bytes)
      magic 'WBR1' | version u8 | kind u8 | flags u8 | reserved u8 |
      session u64 (random per sender start) | seq u64 (per session) | stamp f64 (sender wall clock [s])
    sender   u8 length + ASCII        (the sending UAV, e.g. 'uav1')
    topic    u16 length + ASCII       (the topic name relative to the sender's namespace)
    type     u8 length + ASCII        ('pkg/Msg')
    md5      16 bytes                 (the message definition's md5sum)
    payload  u32 length + bytes       (serialized ROS message, zlib-compressed when FLAG_COMPRESSED)
    mac      32 bytes                 HMAC-SHA256(team key, everything before)

Decoding authenticates first (size limits, magic, then the HMAC over the raw bytes with a
constant-time compare) and parses afterwards, so an attacker without the key cannot make the
parser or the replay state see its bytes.  Then the timestamp must be within ``max_age`` [s] of
the receiver's clock and (sender, session, seq) must not have been seen (sliding window, as in
IPsec): replays, duplicates and packets older than the window are rejected.  Decompression is
bounded by ``max_message`` (no zip bombs).

Errors raise DecodeError with a short ``reason`` used as the drop counter name.

A HELLO packet's payload is empty or a table acknowledging the latched messages of the receiving
peer (``latched_table``): ``latched/1`` then one ``topic digest`` line per latched topic, the
digest (``latched_digest``) of the last message delivered from that peer or ``-``.
"""
import hashlib
import hmac
import os
import re
import struct
import threading
import zlib
from collections import OrderedDict

MAGIC = b'WBR1'
VERSION = 1
KIND_DATA = 1
KIND_HELLO = 2
FLAG_COMPRESSED = 0x01
FLAG_LATCHED = 0x02
_KNOWN_FLAGS = FLAG_COMPRESSED | FLAG_LATCHED
MAC_SIZE = 32
MIN_KEY_BYTES = 16
_FIXED = struct.Struct('!4sBBBBQQd')
MIN_PACKET = _FIXED.size + 1 + 2 + 1 + 16 + 4 + MAC_SIZE
_NAME_RE = re.compile(r'^[A-Za-z0-9_/~.\-]*$')

_TABLE_MAGIC = b'latched/1'
_DIGEST_RE = re.compile(r'^[0-9a-f]{32}$')


def latched_digest(payload):
    """Short digest (32 hex characters of SHA-256) naming one latched message in the hellos."""
    return hashlib.sha256(payload).hexdigest()[:32]


def latched_table(entries):
    """Hello payload acknowledging latched messages: {topic: digest or None} -> bytes."""
    lines = [_TABLE_MAGIC] + [('%s %s' % (t, d or '-')).encode('ascii') for t, d in sorted(entries.items())]
    return b'\n'.join(lines)


def parse_latched_table(payload):
    """{topic: digest or None} of a hello payload; None when it carries no table (an empty hello)
    or a malformed one (an authenticated peer of another version: ignored, never an error)."""
    lines = bytes(payload).split(b'\n')
    if lines[0] != _TABLE_MAGIC:
        return None
    out = {}
    for line in lines[1:]:
        parts = line.split(b' ')
        if len(parts) != 2:
            return None
        try:
            topic, digest = parts[0].decode('ascii'), parts[1].decode('ascii')
        except UnicodeDecodeError:
            return None
        if not topic or not _NAME_RE.match(topic) or not (digest == '-' or _DIGEST_RE.match(digest)):
            return None
        out[topic] = None if digest == '-' else digest
    return out


REASONS = ('short', 'oversize', 'magic', 'version', 'mac', 'malformed', 'stale', 'replay',
           'decompress')


class DecodeError(Exception):
    """A rejected packet; reason is one of REASONS."""

    def __init__(self, reason, detail=''):
        super().__init__('%s%s' % (reason, ': ' + detail if detail else ''))
        self.reason = reason


class Packet:
    """A decoded packet (payload already decompressed)."""
    __slots__ = ('kind', 'flags', 'session', 'seq', 'stamp', 'sender', 'topic', 'type', 'md5',
                 'payload', 'wire_size')

    def __init__(self, kind, flags, session, seq, stamp, sender, topic, type_, md5, payload,
                 wire_size=0):
        self.kind, self.flags, self.session, self.seq, self.stamp = kind, flags, session, seq, stamp
        self.sender, self.topic, self.type, self.md5 = sender, topic, type_, md5
        self.payload, self.wire_size = payload, wire_size

    @property
    def latched(self):
        return bool(self.flags & FLAG_LATCHED)


def load_key(path=None, text=None):
    """The team key as bytes from a key file (its stripped content; hex is decoded) or a
    parameter string.  Exactly one source must be given; the key needs >= 16 bytes."""
    if bool(path) == bool(text):
        raise ValueError('relay key: give exactly one of key_file or key (there is no default key)')
    if path:
        with open(path, 'rb') as f:
            raw = f.read().strip()
        src = 'key_file %s' % path
    else:
        raw = text.encode() if isinstance(text, str) else bytes(text)
        src = 'key parameter'
    try:
        key = bytes.fromhex(raw.decode('ascii')) if re.fullmatch(rb'(?:[0-9a-fA-F]{2})+', raw) else raw
    except (ValueError, UnicodeDecodeError):
        key = raw
    if len(key) < MIN_KEY_BYTES:
        raise ValueError('relay key from %s: %d bytes, need >= %d' % (src, len(key), MIN_KEY_BYTES))
    return key


def generate_key_file(path):
    """Create path (mode 0600) with a random 32-byte hex key unless it exists; True when created.
    Safe when several relays race for the same path (O_EXCL + atomic link)."""
    if os.path.exists(path):
        return False
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    tmp = os.path.join(d, '.%s.%d.tmp' % (os.path.basename(path), os.getpid()))
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
    with os.fdopen(fd, 'w') as f:
        f.write(os.urandom(32).hex() + '\n')
    try:
        os.link(tmp, path)                  # fails if another process won the race
        return True
    except FileExistsError:
        return False
    finally:
        os.unlink(tmp)


class ReplayWindow:
    """Sliding-window replay guard per (sender, session): accepts each seq once, rejects seqs more
    than ``size`` below the highest seen.  At most ``max_sessions`` sessions are tracked (LRU)."""

    def __init__(self, size=1024, max_sessions=64):
        if size < 1 or max_sessions < 1:
            raise ValueError('replay window size and max_sessions must be >= 1')
        self.size, self.max_sessions = int(size), int(max_sessions)
        self._s = OrderedDict()            # (sender, session) -> [highest, bitmask]

    def check(self, sender, session, seq):
        """True (and record) when seq is new for (sender, session)."""
        key = (sender, session)
        st = self._s.get(key)
        if st is None:
            self._s[key] = [seq, 1]
            if len(self._s) > self.max_sessions:
                self._s.popitem(last=False)
            return True
        self._s.move_to_end(key)
        hi, mask = st
        if seq > hi:
            shift = seq - hi
            st[0], st[1] = seq, ((mask << shift) | 1) & ((1 << self.size) - 1) if shift < self.size else 1
            return True
        off = hi - seq
        if off >= self.size or (mask >> off) & 1:
            return False
        st[1] = mask | (1 << off)
        return True


class Codec:
    """Encoder/decoder of one relay.

    :param key: team key (bytes, >= 16)
    :param sender: this relay's name (ASCII, <= 255)
    :param max_datagram: largest packet accepted or produced [bytes]
    :param max_message: largest (decompressed) payload [bytes]
    :param max_age: accepted |receiver clock - packet stamp| [s]
    :param window: replay window [packets]"""

    def __init__(self, key, sender, max_datagram=65000, max_message=4 * 1024 * 1024, max_age=10.0,
                 window=1024, session=None):
        if not isinstance(key, (bytes, bytearray)) or len(key) < MIN_KEY_BYTES:
            raise ValueError('relay key must be >= %d bytes' % MIN_KEY_BYTES)
        if not 0 < len(sender) < 256 or not _NAME_RE.match(sender):
            raise ValueError('relay sender name %r must be 1..255 name characters' % sender)
        if max_datagram < MIN_PACKET + 64 or max_message < 1 or not max_age > 0.0:
            raise ValueError('relay codec limits out of range (max_datagram >= %d, max_message >= 1,'
                             ' max_age > 0)' % (MIN_PACKET + 64))
        self._key = bytes(key)
        self.sender = sender
        self.max_datagram, self.max_message, self.max_age = int(max_datagram), int(max_message), float(max_age)
        self.session = int.from_bytes(os.urandom(8), 'big') if session is None else int(session)
        self._seq = 0
        self._lock = threading.Lock()
        self.replay = ReplayWindow(window)

    def _mac(self, data):
        return hmac.new(self._key, data, hashlib.sha256).digest()

    def encode(self, topic, type_, md5, payload, stamp, flags=0, kind=KIND_DATA, compress_level=-1):
        """Packet bytes for one message (payload: serialized message bytes; md5: 32 hex chars;
        stamp: sender wall clock [s]).  FLAG_COMPRESSED compresses with zlib at compress_level.
        Raises ValueError when a field is too long."""
        if flags & ~_KNOWN_FLAGS:
            raise ValueError('unknown flags 0x%x' % flags)
        if len(payload) > self.max_message:
            raise ValueError('payload of %d bytes > max_message %d' % (len(payload), self.max_message))
        if flags & FLAG_COMPRESSED:
            payload = zlib.compress(bytes(payload), compress_level)
        tb, yb = topic.encode('ascii'), type_.encode('ascii')
        if len(tb) > 0xFFFF or len(yb) > 0xFF or not _NAME_RE.match(topic) or not _NAME_RE.match(type_):
            raise ValueError('topic or type name too long or not a ROS name: %r %r' % (topic, type_))
        md = bytes.fromhex(md5) if md5 and md5 != '*' else b'\0' * 16
        if len(md) != 16:
            raise ValueError('md5 must be 32 hex characters, got %r' % md5)
        with self._lock:
            self._seq += 1
            seq = self._seq
        sb = self.sender.encode('ascii')
        body = b''.join((_FIXED.pack(MAGIC, VERSION, kind, flags, 0, self.session, seq, float(stamp)),
                         struct.pack('!B', len(sb)), sb, struct.pack('!H', len(tb)), tb,
                         struct.pack('!B', len(yb)), yb, md, struct.pack('!I', len(payload)),
                         bytes(payload)))
        return body + self._mac(body)

    @property
    def max_frame(self):
        """Largest packet accepted over TCP [bytes]: a max_message payload plus headers."""
        return self.max_message + self.max_message // 100 + 65536

    def decode(self, data, now, stream=False):
        """Packet from bytes received at receiver clock now [s] (stream: a TCP frame, limited by
        max_frame instead of max_datagram); raises DecodeError."""
        n = len(data)
        if n > (self.max_frame if stream else self.max_datagram):
            raise DecodeError('oversize', '%d bytes' % n)
        if n < MIN_PACKET:
            raise DecodeError('short', '%d bytes' % n)
        data = bytes(data)
        magic, ver, kind, flags, _res, session, seq, stamp = _FIXED.unpack_from(data, 0)
        if magic != MAGIC:
            raise DecodeError('magic')
        if ver != VERSION:
            raise DecodeError('version', str(ver))
        if not hmac.compare_digest(self._mac(data[:-MAC_SIZE]), data[-MAC_SIZE:]):
            raise DecodeError('mac')
        # authenticated from here on; still parse defensively
        try:
            pos = _FIXED.size
            sender, pos = _field(data, pos, 'B')
            topic, pos = _field(data, pos, 'H')
            type_, pos = _field(data, pos, 'B')
            md5 = data[pos:pos + 16].hex()
            pos += 16
            (plen,) = struct.unpack_from('!I', data, pos)
            pos += 4
        except (struct.error, UnicodeDecodeError, ValueError) as e:
            raise DecodeError('malformed', str(e))
        if pos + plen + MAC_SIZE != n or flags & ~_KNOWN_FLAGS or kind not in (KIND_DATA, KIND_HELLO):
            raise DecodeError('malformed', 'lengths/flags/kind')
        if not (abs(now - stamp) <= self.max_age):          # also rejects NaN
            raise DecodeError('stale', 'stamp %.3f vs now %.3f' % (stamp, now))
        if not self.replay.check(sender, session, seq):
            raise DecodeError('replay', '%s seq %d' % (sender, seq))
        payload = data[pos:pos + plen]
        if flags & FLAG_COMPRESSED:
            d = zlib.decompressobj()
            try:
                payload = d.decompress(payload, self.max_message + 1)
            except zlib.error as e:
                raise DecodeError('decompress', str(e))
            if len(payload) > self.max_message or d.unconsumed_tail:
                raise DecodeError('oversize', 'decompressed > %d bytes' % self.max_message)
            if not d.eof:
                raise DecodeError('decompress', 'truncated stream')
        elif plen > self.max_message:
            raise DecodeError('oversize', 'payload %d bytes' % plen)
        return Packet(kind, flags, session, seq, stamp, sender, topic, type_, md5, payload, n)


def _field(data, pos, fmt):
    size = struct.calcsize('!' + fmt)
    (ln,) = struct.unpack_from('!' + fmt, data, pos)
    pos += size
    if pos + ln > len(data):
        raise ValueError('field overruns the packet')
    s = data[pos:pos + ln].decode('ascii')
    if not _NAME_RE.match(s):
        raise ValueError('bad characters in a name field')
    return s, pos + ln


class FrameReader:
    """Splits a TCP byte stream into frames of a u32 big-endian length prefix + packet."""

    def __init__(self, max_frame):
        self.max_frame = int(max_frame)
        self._buf = bytearray()

    def feed(self, data):
        """Frames completed by data; raises DecodeError('oversize') on a too long length."""
        self._buf += data
        out = []
        while len(self._buf) >= 4:
            (ln,) = struct.unpack_from('!I', self._buf, 0)
            if ln > self.max_frame:
                raise DecodeError('oversize', 'frame of %d bytes' % ln)
            if len(self._buf) < 4 + ln:
                break
            out.append(bytes(self._buf[4:4 + ln]))
            del self._buf[:4 + ln]
        return out


def frame(packet):
    """TCP frame of a packet."""
    return struct.pack('!I', len(packet)) + packet
