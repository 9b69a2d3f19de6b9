"""Configuration of the inter-master relay, ROS-free: the topics, the team and the limits, from
parameter values, validated once (ValueError names the bad parameter)."""
from dataclasses import dataclass, fields
from typing import Optional, Tuple

from .codec import _NAME_RE


@dataclass(frozen=True)
class TopicConfig:
    """name: topic relative to the UAV namespace ('mission/heartbeat'); type 'pkg/Msg'; transport
    'udp' | 'tcp'; latched; rate [Hz] (0 = unlimited); compress; priority (higher first)."""
    name: str
    type: str
    transport: str = 'udp'
    latched: bool = False
    rate: float = 0.0
    compress: bool = False
    priority: int = 0

    @property
    def reliable(self):
        return self.transport == 'tcp' or self.latched


@dataclass(frozen=True)
class Peer:
    name: str
    host: str
    port: int

    @property
    def addr(self):
        return (self.host, self.port)


@dataclass(frozen=True)
class RelayConfig:
    """Everything but the key.  Sizes [bytes], times [s], bandwidth [bytes/s] (0 = unlimited)."""
    uav_name: str
    host: str
    port: int
    peers: Tuple[Peer, ...]
    topics: Tuple[TopicConfig, ...]
    max_datagram: int = 65000
    max_udp_payload: int = 1400
    max_message: int = 4 * 1024 * 1024
    max_age: float = 10.0
    replay_window: int = 1024
    queue_size: int = 256
    compress_level: int = 6
    max_bandwidth: float = 0.0
    hello_period: float = 1.0
    idle_timeout: float = 10.0
    latched_retry: float = 3.0
    fault_loss: float = 0.0
    fault_delay: float = 0.0
    fault_jitter: float = 0.0
    fault_seed: Optional[int] = None


def _topic(d, i):
    where = 'topics[%d]' % i
    if not isinstance(d, dict):
        raise ValueError('%s: expected a mapping, got %r' % (where, d))
    known = {f.name for f in fields(TopicConfig)}
    bad = set(d) - known
    if bad:
        raise ValueError('%s: unknown key(s) %s (known: %s)' % (where, sorted(bad), sorted(known)))
    try:
        t = TopicConfig(str(d['name']).strip('/'), str(d['type']), str(d.get('transport', 'udp')),
                        bool(d.get('latched', False)), float(d.get('rate', 0.0)),
                        bool(d.get('compress', False)), int(d.get('priority', 0)))
    except KeyError as e:
        raise ValueError('%s: missing key %s' % (where, e))
    if not t.name or not _NAME_RE.match(t.name) or t.name.startswith('~'):
        raise ValueError('%s.name %r: a relative ROS name is required' % (where, t.name))
    if t.type.count('/') != 1 or not _NAME_RE.match(t.type):
        raise ValueError('%s.type %r: expected pkg/Msg' % (where, t.type))
    if t.transport not in ('udp', 'tcp'):
        raise ValueError('%s.transport %r: udp or tcp' % (where, t.transport))
    if not (0.0 <= t.rate < 1000.0):
        raise ValueError('%s.rate %r Hz: must be in [0, 1000)' % (where, t.rate))
    if not -100 <= t.priority <= 100:
        raise ValueError('%s.priority %r: must be in [-100, 100]' % (where, t.priority))
    return t


def config_from_params(uav_name, team, topics, **limits):
    """RelayConfig from parameter values: team = [{name, host, port}] (this UAV's entry gives the
    bind address, the others are the peers), topics = [{name, type, ...}], limits = the other
    RelayConfig fields.  Raises ValueError naming the bad parameter."""
    if not uav_name or not _NAME_RE.match(uav_name):
        raise ValueError('uav_name %r: a plain name is required' % uav_name)
    members = []
    for i, m in enumerate(team or []):
        try:
            p = Peer(str(m['name']), str(m['host']), int(m['port']))
        except (KeyError, TypeError, ValueError) as e:
            raise ValueError('team[%d]: expected {name, host, port}: %s' % (i, e))
        if not 0 < p.port < 65536:
            raise ValueError('team[%d].port %r out of range' % (i, p.port))
        members.append(p)
    names = [m.name for m in members]
    if len(set(names)) != len(names):
        raise ValueError('team: duplicate names %r' % names)
    if uav_name not in names:
        raise ValueError('team: no entry for this UAV %r (team: %r)' % (uav_name, names))
    me = members[names.index(uav_name)]
    tl = tuple(_topic(d, i) for i, d in enumerate(topics or []))
    if len({t.name for t in tl}) != len(tl):
        raise ValueError('topics: duplicate names')
    known = {f.name for f in fields(RelayConfig)} - {'uav_name', 'host', 'port', 'peers', 'topics'}
    bad = set(limits) - known
    if bad:
        raise ValueError('unknown relay parameter(s) %s (known: %s)' % (sorted(bad), sorted(known)))
    types = {f.name: f.type for f in fields(RelayConfig)}
    for k, v in list(limits.items()):
        cast = int if types[k] in (int, Optional[int]) else float
        if v is None and types[k] is Optional[int]:
            continue
        try:
            limits[k] = cast(v)
        except (TypeError, ValueError):
            raise ValueError('relay parameter %s = %r: expected a number' % (k, v))
    cfg = RelayConfig(uav_name, me.host, me.port,
                      tuple(m for m in members if m.name != uav_name), tl, **limits)
    checks = [('max_datagram', 256 <= cfg.max_datagram <= 65507),
              ('max_udp_payload', 256 <= cfg.max_udp_payload <= cfg.max_datagram),
              ('max_message', 1024 <= cfg.max_message <= 64 * 1024 * 1024),
              ('max_age', 0.0 < cfg.max_age <= 3600.0), ('replay_window', 16 <= cfg.replay_window <= 65536),
              ('queue_size', 1 <= cfg.queue_size <= 100000), ('compress_level', -1 <= cfg.compress_level <= 9),
              ('max_bandwidth', cfg.max_bandwidth >= 0.0), ('hello_period', 0.05 <= cfg.hello_period <= 60.0),
              ('idle_timeout', cfg.idle_timeout > 2.0 * cfg.hello_period),
              ('latched_retry', cfg.hello_period <= cfg.latched_retry <= 600.0),
              ('fault_loss', 0.0 <= cfg.fault_loss < 1.0), ('fault_delay', 0.0 <= cfg.fault_delay <= 10.0),
              ('fault_jitter', 0.0 <= cfg.fault_jitter <= 10.0)]
    for name, ok in checks:
        if not ok:
            raise ValueError('relay parameter %s = %r out of range' % (name, getattr(cfg, name)))
    return cfg
