"""Topic bridging core of the inter-master relay (nimbro_network-like, paper Sec. 4.2), ROS-free.

One RelayCore runs per UAV (per ROS master).  The ROS node feeds it the serialized messages of
the configured local topics (``offer``) and gets the verified messages of the peers back through
``deliver(sender, topic_config, type, md5, payload, latched)``.

Per topic (TopicConfig): transport 'udp' or 'tcp' (latched topics and packets larger than
``max_udp_payload`` always go over TCP), rate limit [Hz] ("latest wins": a message arriving too
early is held and sent when allowed, replacing an older held one), zlib compression, priority
(higher first in the send queues; the lowest-priority packet is dropped when a queue is full),
latched re-send: the last message of a latched topic is sent again on every (re)connection of a
peer's TCP link, i.e. to late joiners; the receiver drops a latched message equal to the last it
delivered for that (sender, topic), so a reconnection does not republish it.

Latched messages are acknowledged: every hello a relay sends to a peer lists, per latched topic,
the digest of the last message it has from that peer ('-' when none).  A sender whose current
latched message is not acknowledged re-sends it to that peer every ``latched_retry`` [s] (while
its link is connected; after ``LATCHED_RECONNECT`` unanswered re-sends it restarts the link).  So
the only copy of a latched message may be lost on the way (dropped as stale because the receiver
was stalled longer than ``max_age``, rejected by a full replay window, written into a dead or
self-connected TCP connection, not delivered because the consumer raised) and still arrives.

Receiver checks, each with a drop counter: the codec's (size, HMAC, freshness, replay), then
sender is a configured peer and not this relay ('echo': no loops on bidirectional links), topic
configured, type equals the configured type, md5 equals the local definition's (``md5_of``).
The node also drops local messages published by itself (callerid), so nothing it delivered is
ever sent back.
"""
import math
import threading
import time

from .codec import (Codec, DecodeError, FLAG_COMPRESSED, FLAG_LATCHED, KIND_DATA, KIND_HELLO,
                    latched_digest, latched_table, parse_latched_table)
from .transport import FaultInjector, PriorityQueue, TcpLink, TcpServer, UdpEndpoint

TICK = 0.01     # [s] period of the rate-limit / hello thread
LATCHED_RECONNECT = 2   # unanswered latched re-sends to a peer before its TCP link is restarted


class RateLimiter:
    """'Latest wins' limiter: at most one message per 1/rate [s]; an early message is held and
    released by poll(); a held message replaced by a newer one counts as dropped."""

    def __init__(self, rate):
        self.period = 1.0 / rate if rate > 0.0 else 0.0
        self.last = -math.inf
        self.pending = None
        self.replaced = 0

    def offer(self, item, now):
        """item when it may go now, else None (held)."""
        if now - self.last >= self.period:
            if self.pending is not None:        # (the ticker had not released it yet)
                self.replaced += 1
            self.last, self.pending = now, None
            return item
        if self.pending is not None:
            self.replaced += 1
        self.pending = item
        return None

    def poll(self, now):
        if self.pending is not None and now - self.last >= self.period:
            item, self.pending, self.last = self.pending, None, now
            return item
        return None


class _TopicStats:
    __slots__ = ('sent', 'sent_bytes', 'received', 'received_bytes', 'dropped')

    def __init__(self):
        self.sent = self.sent_bytes = self.received = self.received_bytes = self.dropped = 0


class RelayCore:
    """See the module docstring.

    :param cfg: RelayConfig;  :param key: team key bytes
    :param deliver: callable(sender, TopicConfig, type, md5, payload, latched), may be called from
        several receive threads at once
    :param md5_of: callable(type) -> local md5 or None (unknown type); None = no md5 check
    :param warn: callable(text) for rare warnings (the node throttles them)"""

    def __init__(self, cfg, key, deliver, md5_of=None, warn=None, wall=time.time):
        self.cfg, self.deliver, self.md5_of = cfg, deliver, md5_of
        self.warn = warn or (lambda text: None)
        self.wall = wall
        self.codec = Codec(key, cfg.uav_name, cfg.max_datagram, cfg.max_message, cfg.max_age,
                           cfg.replay_window)
        self.topics = {t.name: t for t in cfg.topics}
        self.peers = {p.name: p for p in cfg.peers}
        self.tstats = {t.name: _TopicStats() for t in cfg.topics}
        self.drops = {}
        self.peer_seen = {}            # name -> monotonic time of the last valid packet
        self.limiters = {t.name: RateLimiter(t.rate) for t in cfg.topics}
        self.latched = {}              # topic -> (payload, type, md5, digest) sent last
        self._delivered_latched = {}   # (sender, topic) -> digest of the last latched payload
        self._latched_sent = {}        # (peer, topic) -> monotonic time it was last queued for peer
        self._latched_retries = {}     # (peer, topic) -> re-sends since the peer last acknowledged
        self.latched_resends = 0       # re-sends because a peer's hello did not acknowledge
        self.link_restarts = 0         # links restarted because re-sends stayed unacknowledged
        self._lock = threading.Lock()
        self.fault = FaultInjector(cfg.fault_loss, cfg.fault_delay, cfg.fault_jitter, cfg.fault_seed)
        self.udp_queue = PriorityQueue(cfg.queue_size)
        self.udp = self.server = None
        self.links = {}
        self._stop = threading.Event()
        self._threads = []
        self._bytes_out = self._bytes_in = 0
        self._last_snapshot = None

    # --- lifecycle ----------------------------------------------------------------------------
    def start(self):
        """Bind the sockets (raises OSError when the port is taken) and start the threads."""
        cfg = self.cfg
        self.udp = UdpEndpoint(cfg.host, cfg.port, self._on_datagram).start()
        self.server = TcpServer(cfg.host, cfg.port, self._on_frame, self.codec.max_frame,
                                idle_timeout=cfg.idle_timeout).start()
        self.fault.start()
        self.udp.on_error = self.server.on_error = self.warn
        for p in cfg.peers:       # all links known before any connects (on_connect uses them)
            link = TcpLink(p.addr, lambda n=p.name: self._resend_latched(n), cfg.queue_size, name=p.name)
            link.on_error = self.warn
            self.links[p.name] = link
        for link in self.links.values():
            link.start()
        for fn, n in ((self._udp_tx, 'relay-udp-tx'), (self._ticker, 'relay-tick')):
            t = threading.Thread(target=fn, name=n, daemon=True)
            t.start()
            self._threads.append(t)
        return self

    def stop(self):
        self._stop.set()
        for t in self._threads:
            t.join(2.0)
        for link in self.links.values():
            link.stop()
        self.fault.stop()
        for s in (self.udp, self.server):
            if s:
                s.stop()

    # --- counters -----------------------------------------------------------------------------
    def drop(self, reason, topic=None):
        with self._lock:
            self.drops[reason] = self.drops.get(reason, 0) + 1
            if topic in self.tstats:
                self.tstats[topic].dropped += 1

    # --- sending ------------------------------------------------------------------------------
    def offer(self, topic, payload, type_, md5, echo=False):
        """A local message of a configured topic (payload: serialized bytes).  echo: it was
        published by this relay's own node (it is dropped: no loops)."""
        t = self.topics.get(topic)
        if t is None:
            return self.drop('unknown_topic')
        if self.udp is None:
            return self.drop('not_started', topic)
        if echo:
            return self.drop('echo', topic)
        if type_ != t.type:
            self.warn('local topic %s has type %s, configured %s: not relayed' % (topic, type_, t.type))
            return self.drop('type_mismatch', topic)
        item = (bytes(payload), type_, md5)
        if t.latched:
            self.latched[topic] = item + (latched_digest(item[0]),)
        with self._lock:
            go = self.limiters[topic].offer(item, time.monotonic())
        if go is not None:
            self._send(t, *go)

    def _send(self, t, payload, type_, md5, only=None):
        flags = (FLAG_COMPRESSED if t.compress else 0) | (FLAG_LATCHED if t.latched else 0)
        try:
            pkt = self.codec.encode(t.name, type_, md5, payload, self.wall(), flags,
                                    compress_level=self.cfg.compress_level)
        except ValueError as e:
            self.warn('topic %s: cannot encode: %s' % (t.name, e))
            return self.drop('encode', t.name)
        with self._lock:
            st = self.tstats[t.name]
            st.sent += 1
            st.sent_bytes += len(pkt)
        if t.reliable or len(pkt) > self.cfg.max_udp_payload:
            now = time.monotonic()
            for name, link in self.links.items():
                # a latched message for a peer not connected yet goes with the re-send on connect
                if (only is None and not (t.latched and not link.connected)) or name == only:
                    if t.latched:
                        with self._lock:
                            self._latched_sent[(name, t.name)] = now
                    self.fault.apply(self._tcp_put, link, t, pkt, lossy=False)
        else:
            if self.udp_queue.put(t.priority, (t.name, pkt)) is not None:
                self.drop('queue_full', t.name)

    def _tcp_put(self, link, t, pkt):
        if not link.send(pkt, t.priority):
            self.drop('queue_full', t.name)
        else:
            with self._lock:
                self._bytes_out += len(pkt)

    def _udp_tx(self):
        tokens, last = 0.0, time.monotonic()
        while not self._stop.is_set():
            item = self.udp_queue.get(0.1)
            if item is None:
                continue
            _, pkt = item
            bw = self.cfg.max_bandwidth
            if bw > 0.0:              # token bucket, burst of one second
                need = len(pkt) * len(self.peers)
                while not self._stop.is_set():
                    now = time.monotonic()
                    tokens, last = min(bw, tokens + (now - last) * bw), now
                    if tokens >= need or need > bw:
                        tokens -= need
                        break
                    time.sleep(min(0.05, (need - tokens) / bw))
            for p in self.peers.values():
                self.fault.apply(self.udp.send, pkt, p.addr)
            with self._lock:
                self._bytes_out += len(pkt) * len(self.peers)

    def _resend_latched(self, peer):
        """Queue the latched messages for a peer whose link (re)connected."""
        for topic, (payload, type_, md5, _) in list(self.latched.items()):
            self._send(self.topics[topic], payload, type_, md5, only=peer)

    def _on_hello(self, peer, payload):
        """A peer's hello: re-send the latched messages it does not acknowledge (see the module
        docstring), at most every latched_retry [s] per topic."""
        table = parse_latched_table(payload)
        if not table:
            return
        link = self.links.get(peer)
        now = time.monotonic()
        resend, restart = [], False
        with self._lock:
            for topic, have in table.items():
                cur = self.latched.get(topic)
                key = (peer, topic)
                if cur is None:
                    continue
                if have == cur[3]:
                    self._latched_retries.pop(key, None)
                    continue
                if link is None or not link.connected or \
                        now - self._latched_sent.get(key, -math.inf) < self.cfg.latched_retry:
                    continue          # in flight, or the re-send on (re)connection will carry it
                n = self._latched_retries.get(key, 0)
                if n >= LATCHED_RECONNECT:
                    restart = True
                    self._latched_retries[key] = 0
                    self._latched_sent[key] = now
                else:
                    self._latched_retries[key] = n + 1
                    self._latched_sent[key] = now      # (another hello thread must not repeat it)
                    resend.append((topic, cur))
        if restart:
            self.link_restarts += 1
            self.warn('%s does not acknowledge latched messages after %d re-sends: restarting the '
                      'TCP link' % (peer, LATCHED_RECONNECT))
            link.restart()
            return
        for topic, (payload_, type_, md5, _) in resend:
            self.latched_resends += 1
            self._send(self.topics[topic], payload_, type_, md5, only=peer)

    def _ticker(self):
        next_hello = 0.0
        while not self._stop.wait(TICK):
            now = time.monotonic()
            for name, lim in self.limiters.items():
                with self._lock:
                    item = lim.poll(now)
                if item is not None:
                    self._send(self.topics[name], *item)
            if now >= next_hello:
                next_hello = now + self.cfg.hello_period
                self._hello()

    def _hello(self):
        """Presence packets: one datagram to every peer, one keep-alive frame per TCP link (each
        packet with its own sequence number), each acknowledging the peer's latched messages."""
        latched = [t.name for t in self.cfg.topics if t.latched]
        for p in self.peers.values():
            with self._lock:
                body = latched_table({n: self._delivered_latched.get((p.name, n)) for n in latched}) \
                    if latched else b''
            self.fault.apply(self.udp.send, self._hello_packet(body), p.addr)
            link = self.links.get(p.name)
            if link is not None and link.connected:
                self.fault.apply(link.send, self._hello_packet(body), 100, lossy=False)

    def _hello_packet(self, body):
        return self.codec.encode('', 'relay/Hello', '', body, self.wall(), kind=KIND_HELLO)

    # --- receiving ----------------------------------------------------------------------------
    def _on_datagram(self, data, addr):
        self._receive(data, False)

    def _on_frame(self, data, addr):
        return self._receive(data, True)

    def _receive(self, data, stream):
        """Verify and deliver one packet; False when the sender is not authentic (TCP closes)."""
        with self._lock:
            self._bytes_in += len(data)
        try:
            pkt = self.codec.decode(data, self.wall(), stream)
        except DecodeError as e:
            self.drop(e.reason)
            if e.reason == 'stale':       # authentic but too old (unsynchronised clocks or a stall)
                self.warn('%s packet older than max_age %.1f s dropped: clocks not synchronised or a '
                          'relay stalled (%s)' % ('TCP' if stream else 'UDP', self.cfg.max_age, e))
            return e.reason not in ('mac', 'magic', 'version', 'short', 'oversize')
        if pkt.sender == self.cfg.uav_name:
            self.drop('echo')
            return True
        if pkt.sender not in self.peers:
            self.drop('unknown_sender')
            return True
        self.peer_seen[pkt.sender] = time.monotonic()
        if pkt.kind == KIND_HELLO:
            self._on_hello(pkt.sender, pkt.payload)
            return True
        if pkt.kind != KIND_DATA:
            return True
        t = self.topics.get(pkt.topic)
        if t is None:
            self.drop('unknown_topic')
            return True
        key = (pkt.sender, t.name)
        if pkt.latched:
            # recorded first (acknowledged in the hellos, so a repeat is not published twice); a
            # message rejected below (type, md5) stays acknowledged: re-sending it cannot help
            h = latched_digest(pkt.payload)
            with self._lock:
                prev = self._delivered_latched.get(key)
                if prev == h:
                    self.drops['latched_repeat'] = self.drops.get('latched_repeat', 0) + 1
                    return True
                self._delivered_latched[key] = h
        if pkt.type != t.type:
            self.warn('%s/%s arrives as %s, configured %s: dropped' % (pkt.sender, t.name, pkt.type, t.type))
            self.drop('type_mismatch', t.name)
            return True
        if self.md5_of is not None:
            local = self.md5_of(pkt.type)
            if local is None:
                self.warn('type %s of %s/%s unknown here: dropped' % (pkt.type, pkt.sender, t.name))
                self.drop('unknown_type', t.name)
                return True
            if local != pkt.md5:
                self.warn('md5 mismatch for %s/%s (%s): theirs %s, ours %s: dropped'
                          % (pkt.sender, t.name, pkt.type, pkt.md5, local))
                self.drop('md5_mismatch', t.name)
                return True
        with self._lock:
            st = self.tstats[t.name]
            st.received += 1
            st.received_bytes += pkt.wire_size
        try:
            self.deliver(pkt.sender, t, pkt.type, pkt.md5, pkt.payload, pkt.latched)
        except Exception as e:     # noqa: BLE001 - a failing consumer must not stop the receiver
            self.warn('delivery of %s/%s failed: %s' % (pkt.sender, t.name, e))
            self.drop('deliver_error', t.name)
            if pkt.latched:        # not acknowledged: the sender re-sends it
                with self._lock:
                    if self._delivered_latched.get(key) == h:
                        self._delivered_latched.pop(key)
        return True

    # --- statistics ---------------------------------------------------------------------------
    def snapshot(self):
        """Counters and bandwidths [bytes/s] since the previous snapshot, as a plain dict."""
        now = time.monotonic()
        with self._lock:
            drops = dict(self.drops)
            drops['rate_limited'] = sum(lim.replaced for lim in self.limiters.values())
            drops['fault_injected'] = self.fault.dropped + self.fault.overflow
            drops['queue_full_udp'] = self.udp_queue.dropped
            drops['socket_errors'] = (self.udp.errors + self.server.errors if self.udp else 0) + \
                sum(link.errors for link in self.links.values() if link.connects)
            topics = {n: (s.sent, s.sent_bytes, s.received, s.received_bytes, s.dropped)
                      for n, s in self.tstats.items()}
            totals = (self._bytes_out, self._bytes_in)
        prev = self._last_snapshot
        self._last_snapshot = (now, topics, totals)
        dt = (now - prev[0]) if prev else 0.0

        def rate(cur, old):
            return (cur - old) / dt if dt > 0.0 else 0.0
        out = []
        for n, (s, sb, r, rb, d) in sorted(topics.items()):
            o = prev[1].get(n, (0, 0, 0, 0, 0)) if prev else (0, 0, 0, 0, 0)
            out.append({'topic': n, 'type': self.topics[n].type, 'sent': s, 'received': r,
                        'dropped': d + self.limiters[n].replaced, 'bytes_sent': sb,
                        'bytes_received': rb, 'bandwidth_out': rate(sb, o[1]),
                        'bandwidth_in': rate(rb, o[3])})
        ot = prev[2] if prev else (0, 0)
        peers = [{'name': p, 'connected': bool(self.links[p].connected),
                  'age': (now - self.peer_seen[p]) if p in self.peer_seen else -1.0}
                 for p in sorted(self.peers)]
        return {'node': self.cfg.uav_name, 'period': dt, 'topics': out, 'drops': drops,
                'bandwidth_out': rate(totals[0], ot[0]), 'bandwidth_in': rate(totals[1], ot[1]),
                'bytes_out': totals[0], 'bytes_in': totals[1], 'peers': peers,
                'latched_resends': self.latched_resends, 'link_restarts': self.link_restarts,
                'receive_errors': self.udp.errors + self.server.errors if self.udp else 0}

