"""Sockets of the relay, ROS-free: a UDP endpoint, a TCP server for incoming frames, one TCP link
per peer for outgoing frames (reconnecting, with a bounded priority queue), and a fault injector
(loss, delay) in front of the senders.

Every loop is bounded by a stop event and socket timeouts; every queue has a maximum size; every
handler exception is caught and counted (``errors``) so that no input can stop a thread.
"""
import heapq
import itertools
import random
import socket
import threading
import time

from .codec import FrameReader, DecodeError, frame

POLL = 0.1      # [s] socket timeout of the loops (how fast stop() is noticed)


class _Errors:
    """Error counter with an optional report callback (on_error(text), e.g. a throttled log)."""
    errors = 0
    on_error = None

    def _err(self, what, exc):
        self.errors += 1
        if self.on_error is not None:
            try:
                self.on_error('%s: %s: %r' % (type(self).__name__, what, exc))
            except Exception:   # noqa: BLE001
                pass


def _thread(target, name):
    t = threading.Thread(target=target, name=name, daemon=True)
    t.start()
    return t


class UdpEndpoint(_Errors):
    """A UDP socket bound to (host, port); handler(data, addr) runs on the receive thread."""

    def __init__(self, host, port, handler, max_datagram=65507, rcvbuf=4 * 1024 * 1024):
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, rcvbuf)
        except OSError:
            pass
        self.sock.bind((host, port))
        self.sock.settimeout(POLL)
        self.address = self.sock.getsockname()
        self.handler, self.max_datagram = handler, int(max_datagram)
        self.errors = 0
        self.send_errors = 0
        self._stop = threading.Event()
        self._t = None

    def start(self):
        self._t = _thread(self._loop, 'relay-udp-rx')
        return self

    def _loop(self):
        while not self._stop.is_set():
            try:
                data, addr = self.sock.recvfrom(65535)
            except socket.timeout:
                continue
            except OSError as e:
                if self._stop.is_set():
                    break
                self._err('recvfrom', e)
                time.sleep(POLL)
                continue
            try:
                self.handler(data, addr)
            except Exception as e:  # noqa: BLE001 - a bad packet must never stop the receiver
                self._err('handler', e)

    def send(self, data, addr):
        try:
            self.sock.sendto(data, addr)
            return True
        except OSError:
            self.send_errors += 1
            return False

    def stop(self):
        self._stop.set()
        if self._t:
            self._t.join(2.0)
        self.sock.close()


class TcpServer(_Errors):
    """Accepts peers' TCP links; handler(packet_bytes, peer_addr) -> False closes the connection.
    At most max_connections at a time; a connection that sends nothing valid for idle_timeout [s]
    is closed (judged after the data already received is handled: after a stall of this process
    the frames waiting in the socket are read, not thrown away with the connection)."""

    def __init__(self, host, port, handler, max_frame, max_connections=16, idle_timeout=30.0):
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self.sock.bind((host, port))
        self.sock.listen(8)
        self.sock.settimeout(POLL)
        self.address = self.sock.getsockname()
        self.handler, self.max_frame = handler, int(max_frame)
        self.max_connections, self.idle_timeout = int(max_connections), float(idle_timeout)
        self.errors = 0
        self.rejected = 0
        self._conns = set()
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._t = None

    def start(self):
        self._t = _thread(self._accept, 'relay-tcp-accept')
        return self

    def _accept(self):
        while not self._stop.is_set():
            try:
                conn, addr = self.sock.accept()
            except socket.timeout:
                continue
            except OSError:
                if self._stop.is_set():
                    break
                time.sleep(POLL)
                continue
            with self._lock:
                if len(self._conns) >= self.max_connections:
                    self.rejected += 1
                    conn.close()
                    continue
                self._conns.add(conn)
            _thread(lambda c=conn, a=addr: self._serve(c, a), 'relay-tcp-rx')

    def _serve(self, conn, addr):
        conn.settimeout(POLL)
        reader = FrameReader(self.max_frame)
        last_ok = time.monotonic()
        try:
            while not self._stop.is_set():
                try:
                    data = conn.recv(65536)
                except socket.timeout:
                    if time.monotonic() - last_ok > self.idle_timeout:
                        break
                    continue
                if not data:
                    break
                try:
                    frames = reader.feed(data)
                except DecodeError as e:
                    self._err('frame from %s' % (addr,), e)
                    break
                ok = True
                for f in frames:
                    try:
                        ok = self.handler(f, addr) is not False
                    except Exception as e:  # noqa: BLE001
                        self._err('handler', e)
                        ok = False
                    if not ok:
                        break
                    last_ok = time.monotonic()
                if not ok or time.monotonic() - last_ok > self.idle_timeout:
                    break
        except OSError as e:
            self._err('connection from %s' % (addr,), e)
        finally:
            with self._lock:
                self._conns.discard(conn)
            conn.close()

    def stop(self):
        self._stop.set()
        if self._t:
            self._t.join(2.0)
        with self._lock:
            for c in list(self._conns):
                try:
                    c.shutdown(socket.SHUT_RDWR)
                except OSError:
                    pass
        self.sock.close()


class PriorityQueue:
    """Bounded priority queue of (priority, item): higher priority first, FIFO within a
    priority; when full, the lowest-priority (then newest) entry is dropped (counted)."""

    def __init__(self, maxsize):
        self.maxsize = int(maxsize)
        self._h = []
        self._n = itertools.count()
        self._cv = threading.Condition()
        self.dropped = 0

    def put(self, priority, item):
        """Insert; returns the dropped item or None."""
        with self._cv:
            heapq.heappush(self._h, (-priority, next(self._n), item))
            dropped = None
            if len(self._h) > self.maxsize:
                worst = max(self._h)
                self._h.remove(worst)
                heapq.heapify(self._h)
                self.dropped += 1
                dropped = worst[2]
            self._cv.notify()
            return dropped

    def get(self, timeout):
        with self._cv:
            if not self._h:
                self._cv.wait(timeout)
            if not self._h:
                return None
            return heapq.heappop(self._h)[2]

    def __len__(self):
        return len(self._h)

    def clear(self):
        with self._cv:
            self._h.clear()


def self_connected(sock):
    """True for a TCP socket connected to itself: connecting to a local port nobody listens on
    can pick that very port as the source port (TCP simultaneous open), and the link would then
    'send' everything to itself."""
    try:
        return sock.getsockname() == sock.getpeername()
    except OSError:
        return False


class TcpLink(_Errors):
    """Outgoing TCP link to one peer: connects (and reconnects with a back-off up to 2 s; a
    connection to itself counts as a failure), sends queued packets as frames; on_connect() runs
    after every (re)connection (e.g. to queue the latched messages for a late joiner); restart()
    drops the current connection and makes a new one (e.g. when the peer reports that what was
    sent never arrived)."""

    def __init__(self, addr, on_connect=None, max_queue=256, connect_timeout=1.0, name='peer'):
        self.addr, self.on_connect, self.name = tuple(addr), on_connect, name
        self.queue = PriorityQueue(max_queue)
        self.connect_timeout = float(connect_timeout)
        self.connected = False
        self.connects = 0
        self.self_connects = 0
        self.restarts = 0
        self.errors = 0
        self._stop = threading.Event()
        self._restart = threading.Event()
        self._t = None

    def start(self):
        self._t = _thread(self._loop, 'relay-tcp-tx-%s' % self.name)
        return self

    def restart(self):
        """Close the current connection (if any) and connect again."""
        self._restart.set()

    def send(self, packet, priority=0):
        """Queue a packet; returns False when it (or a lower-priority one) had to be dropped."""
        return self.queue.put(priority, packet) is None

    def _loop(self):
        backoff = 0.1
        while not self._stop.is_set():
            try:
                sock = socket.create_connection(self.addr, timeout=self.connect_timeout)
            except OSError:
                sock = None
            if sock is not None and self_connected(sock):
                self.self_connects += 1
                sock.close()
                sock = None
            if sock is None:
                self._stop.wait(backoff)
                backoff = min(2.0, backoff * 2.0)
                continue
            backoff = 0.1
            self._restart.clear()
            sock.settimeout(2.0)
            self.connected = True
            self.connects += 1
            if self.on_connect:
                try:
                    self.on_connect()
                except Exception as e:  # noqa: BLE001
                    self._err('on_connect', e)
            try:
                while not self._stop.is_set():
                    if self._restart.is_set():
                        self.restarts += 1
                        break
                    pkt = self.queue.get(POLL)
                    if pkt is not None:
                        sock.sendall(frame(pkt))
            except OSError as e:
                self._err('send to %s' % self.name, e)
            finally:
                self.connected = False
                sock.close()

    def stop(self):
        self._stop.set()
        if self._t:
            self._t.join(3.0)


class FaultInjector:
    """Loss and delay in front of a send function (for tests over loopback, like tc netem).

    loss: probability [0, 1) that a datagram is dropped (not applied to reliable sends);
    delay [s] added to every send, jitter [s] uniform extra; seed for reproducible losses.
    Delayed sends run on one timer thread, at most max_pending at a time (more are dropped)."""

    def __init__(self, loss=0.0, delay=0.0, jitter=0.0, seed=None, max_pending=10000):
        if not 0.0 <= loss < 1.0 or delay < 0.0 or jitter < 0.0:
            raise ValueError('fault injector: loss in [0, 1), delay >= 0 s, jitter >= 0 s')
        self.loss, self.delay, self.jitter = float(loss), float(delay), float(jitter)
        self.rng = random.Random(seed)
        self.max_pending = int(max_pending)
        self.dropped = 0
        self.overflow = 0
        self._h = []
        self._n = itertools.count()
        self._cv = threading.Condition()
        self._stop = threading.Event()
        self._t = None

    @property
    def active(self):
        return self.loss > 0.0 or self.delay > 0.0 or self.jitter > 0.0

    def start(self):
        if self.delay > 0.0 or self.jitter > 0.0:
            self._t = _thread(self._loop, 'relay-fault-delay')
        return self

    def apply(self, send, *args, lossy=True):
        """send(*args) now, later, or never."""
        if lossy and self.loss > 0.0 and self.rng.random() < self.loss:
            self.dropped += 1
            return
        if self._t is None:
            send(*args)
            return
        due = time.monotonic() + self.delay + (self.rng.random() * self.jitter if self.jitter else 0.0)
        with self._cv:
            if len(self._h) >= self.max_pending:
                self.overflow += 1
                return
            heapq.heappush(self._h, (due, next(self._n), send, args))
            self._cv.notify()

    def _loop(self):
        while not self._stop.is_set():
            with self._cv:
                if not self._h:
                    self._cv.wait(POLL)
                    continue
                due = self._h[0][0]
                wait = due - time.monotonic()
                if wait > 0:
                    self._cv.wait(min(wait, POLL))
                    continue
                _, _, send, args = heapq.heappop(self._h)
            try:
                send(*args)
            except Exception:   # noqa: BLE001
                pass

    def stop(self):
        self._stop.set()
        with self._cv:
            self._cv.notify_all()
        if self._t:
            self._t.join(2.0)
