"""Relay of selected topics between the UAVs' ROS masters (our nimbro_network, paper Sec. 4.2).

ROS-free layers (unit-tested without a master):
* ``codec``: packet format, HMAC-SHA256 with the team key, timestamp + replay window, size limits;
* ``transport``: UDP endpoint, TCP server and per-peer TCP links, bounded priority queues, fault
  injector (loss, delay) for tests;
* ``config``: topics, team and limits from parameter values, validated;
* ``relay``: the topic bridging core (rate limit, compression, latched re-send until acknowledged,
  priority, type / md5 checks, no echo);
* ``team``: heartbeat liveness of the other UAVs.
The ROS node is ``wall_building.ros.relay_node`` (executable ``nodes/relay``).
"""
from .codec import Codec, DecodeError, Packet, ReplayWindow, generate_key_file, load_key
from .config import Peer, RelayConfig, TopicConfig, config_from_params
from .relay import RateLimiter, RelayCore
from .team import TeamMonitor

__all__ = ['Codec', 'DecodeError', 'Packet', 'ReplayWindow', 'generate_key_file', 'load_key',
           'Peer', 'RateLimiter', 'RelayConfig', 'RelayCore', 'TopicConfig', 'config_from_params',
           'TeamMonitor']
