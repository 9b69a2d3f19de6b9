"""The relay node: one per UAV (per ROS master), in the UAV's namespace; carries the configured
topics to the other UAVs' relays (wall_building.relay.RelayCore) and publishes theirs here.

Subscribed: every configured topic, relative to the node's namespace (e.g. arena_map),
  raw (rospy.AnyMsg); for the heartbeat: control_manager/diagnostics, estimation_manager/odom_main,
  battery/state, mission/target (geometry_msgs/PointStamped, NaN = none), mission/state
  (std_msgs/String) (names configurable under ~heartbeat).
Published: <output_prefix>/<peer>/<topic> for every peer and topic (created at start, so the
  first message finds its subscribers; latched topics latched), e.g. relay/uav1/arena_map;
  the heartbeat topic (wall_building/Heartbeat, ~heartbeat/rate [Hz] of wall time);
  ~statistics (wall_building/RelayStatistics, ~statistics_rate [Hz]);
  ~team (diagnostic_msgs/DiagnosticArray, ~team_rate [Hz]): per peer OK = alive, STALE = its
  heartbeat stopped for ~heartbeat/timeout [s] (or never heard).
Parameters (config/relay.yaml): ~uav_name (default: the namespace), ~team [{name, host, port}],
  ~topics [{name, type, transport, latched, rate [Hz], compress, priority}], ~key_file (path) or
  ~key (no default; ~create_key: true creates a random key file when missing, for simulation),
  ~output_prefix ('relay'), ~limits/* and ~fault/{loss, delay [s], jitter [s], seed} (RelayConfig),
  ~heartbeat/{enabled, rate [Hz], timeout [s], topic, ...}, ~statistics_rate, ~team_rate [Hz],
  ~verify_payload (deserialize before publishing).

``relay --generate-key FILE`` writes a new random team key file (mode 0600) and exits.
"""
import io
import math
import os
import sys
import threading
import time

import rosgraph
import roslib.message
import rospy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import PointStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import BatteryState
from std_msgs.msg import String

from wall_building.msg import ControlDiagnostics, Heartbeat, RelayStatistics, RelayTopicStatistics
from wall_building.relay import RelayCore, TeamMonitor, config_from_params, generate_key_file, load_key

FIRST_WAIT = 2.0    # [s] longest wait of a first message for its subscribers' connections
HB_DEFAULTS = {'enabled': True, 'rate': 10.0, 'timeout': 1.5, 'topic': 'mission/heartbeat',
               'diagnostics_topic': 'control_manager/diagnostics',
               'odom_topic': 'estimation_manager/odom_main', 'battery_topic': 'battery/state',
               'target_topic': 'mission/target', 'state_topic': 'mission/state'}


class Throttle:
    """rospy.logwarn at most once per period [s] per message (first 60 characters)."""

    def __init__(self, period=5.0):
        self.period, self.last, self.lock = period, {}, threading.Lock()

    def __call__(self, text):
        now, key = time.monotonic(), text[:60]
        with self.lock:
            if now - self.last.get(key, -math.inf) < self.period:
                return
            self.last[key] = now
        rospy.logwarn('relay: %s' % text)


def read_params():
    """All ~parameters, validated (ValueError names the parameter)."""
    g = rospy.get_param
    ns = rospy.get_namespace().strip('/')
    p = {'uav_name': str(g('~uav_name', ns.split('/')[-1] if ns else '')),
         'output_prefix': str(g('~output_prefix', 'relay')).strip('/'),
         'statistics_rate': float(g('~statistics_rate', 1.0)),
         'team_rate': float(g('~team_rate', 5.0)),
         'verify_payload': bool(g('~verify_payload', True))}
    hb = dict(HB_DEFAULTS)
    extra = g('~heartbeat', {}) or {}
    bad = set(extra) - set(HB_DEFAULTS)
    if bad:
        raise ValueError('~heartbeat: unknown key(s) %s' % sorted(bad))
    hb.update(extra)
    hb['rate'], hb['timeout'] = float(hb['rate']), float(hb['timeout'])
    if not 0.5 <= hb['rate'] <= 100.0:
        raise ValueError('~heartbeat/rate = %r Hz: must be in [0.5, 100]' % hb['rate'])
    if not hb['timeout'] > 2.0 / hb['rate']:
        raise ValueError('~heartbeat/timeout = %r s: must exceed two heartbeat periods' % hb['timeout'])
    for k in ('statistics_rate', 'team_rate'):
        if not 0.05 <= p[k] <= 50.0:
            raise ValueError('~%s = %r Hz: must be in [0.05, 50]' % (k, p[k]))
    if not p['output_prefix']:
        raise ValueError('~output_prefix must not be empty (remote topics would shadow local ones)')
    p['heartbeat'] = hb
    fault = g('~fault', {}) or {}
    limits = dict(g('~limits', {}) or {})
    for k in ('loss', 'delay', 'jitter', 'seed'):
        if k in fault:
            limits['fault_' + k] = fault[k]
    if set(fault) - {'loss', 'delay', 'jitter', 'seed'}:
        raise ValueError('~fault: unknown key(s) %s' % sorted(set(fault) - {'loss', 'delay', 'jitter', 'seed'}))
    p['config'] = config_from_params(p['uav_name'], g('~team', []), g('~topics', []), **limits)
    key_file, key = os.path.expandvars(os.path.expanduser(str(g('~key_file', '')))), g('~key', '')
    if key_file and bool(g('~create_key', False)) and generate_key_file(key_file):
        rospy.logwarn('relay: created a new team key %s (simulation); real UAVs share one key file'
                      % key_file)
    p['key'] = load_key(key_file or None, str(key) if key else None)
    return p


class RelayNode:
    def __init__(self):
        p = read_params()
        self.p, cfg = p, p['config']
        self.name = cfg.uav_name
        self.warn = Throttle()
        self.hb = p['heartbeat']
        self.classes = {}
        self.monitor = TeamMonitor([q.name for q in cfg.peers], self.hb['timeout'])
        self.pubs = {}
        enabled = set()
        for t in cfg.topics:
            cls = self._class(t.type)
            if cls is None:
                rospy.logerr('relay: topic %s: message type %s not found here; not relayed'
                             % (t.name, t.type))
                continue
            enabled.add(t.name)
            for q in cfg.peers:
                self.pubs[(q.name, t.name)] = rospy.Publisher(
                    '%s/%s/%s' % (p['output_prefix'], q.name, t.name), cls, queue_size=10, latch=t.latched)
        self.core = RelayCore(cfg, p['key'], self._deliver, self._md5, self.warn)
        self._ready, self._held, self._hold_lock = set(), {}, threading.Lock()
        self.hb_topic = self.hb['topic'].strip('/') if self.hb['enabled'] else None
        self.core.start()          # before the subscriptions: their first messages find the links
        self.state = {'diag': None, 'odom': None, 'battery': None, 'target': None, 'mission': ''}
        self.subs = [rospy.Subscriber(t.name, rospy.AnyMsg, self._on_local, callback_args=t.name,
                                      queue_size=20)
                     for t in cfg.topics if t.name != self.hb_topic and t.name in enabled]
        self.pub_stats = rospy.Publisher('~statistics', RelayStatistics, queue_size=2)
        self.pub_team = rospy.Publisher('~team', DiagnosticArray, queue_size=2)
        self.pub_hb = None
        if self.hb_topic:
            self.pub_hb = rospy.Publisher(self.hb_topic, Heartbeat, queue_size=5)
            h = self.hb
            for topic, cls, key in ((h['diagnostics_topic'], ControlDiagnostics, 'diag'),
                                    (h['odom_topic'], Odometry, 'odom'),
                                    (h['battery_topic'], BatteryState, 'battery'),
                                    (h['target_topic'], PointStamped, 'target'),
                                    (h['state_topic'], String, 'mission')):
                # raw like the relayed topics: rospy shares one subscription (and its message
                # class) per topic and node, and control_manager/diagnostics may be both
                self.subs.append(rospy.Subscriber(topic, rospy.AnyMsg, self._keep,
                                                  callback_args=(key, cls), queue_size=2))
        self.count = 0
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._loop, name='relay-node', daemon=True)
        self._thread.start()
        rospy.loginfo('relay %s: %s:%d, peers %s, %d topics%s' % (
            self.name, cfg.host, cfg.port, ', '.join('%s@%s:%d' % (q.name, q.host, q.port) for q in cfg.peers),
            len(cfg.topics), ', FAULT INJECTION loss %.0f %% delay %.3f s' % (100 * cfg.fault_loss, cfg.fault_delay)
            if self.core.fault.active else ''))

    # --- helpers ------------------------------------------------------------------------------
    def _class(self, type_):
        if type_ not in self.classes:
            try:
                self.classes[type_] = roslib.message.get_message_class(type_)
            except Exception:       # noqa: BLE001 - a broken package must not stop the relay
                self.classes[type_] = None
        return self.classes[type_]

    def _md5(self, type_):
        cls = self._class(type_)
        return cls._md5sum if cls is not None else None

    # --- local -> peers -----------------------------------------------------------------------
    def _on_local(self, msg, topic):
        h = getattr(msg, '_connection_header', None) or {}
        self.core.offer(topic, msg._buff, h.get('type', ''), h.get('md5sum', ''),
                        echo=h.get('callerid') == rospy.get_name())

    def _keep(self, raw, key_cls):
        key, cls = key_cls
        msg = cls()
        try:
            msg.deserialize(raw._buff)
        except Exception as e:      # noqa: BLE001 - genpy raises several kinds
            self.warn('%s: cannot read as %s: %s' % (key, cls._type, e))
            return
        self.state[key] = msg if key != 'mission' else msg.data

    def _heartbeat(self):
        s, m = self.state, Heartbeat()
        self.count += 1
        m.header.stamp = rospy.Time.now()
        m.header.frame_id = 'world'
        m.uav_name, m.count = self.name, self.count
        d = s['diag']
        m.state, m.flying_normally = (d.state, d.flying_normally) if d is not None else ('UNKNOWN', False)
        m.mission_state = s['mission'] or ''
        if s['odom'] is not None:
            m.position, m.has_position = s['odom'].pose.pose.position, True
        t = s['target']
        if t is not None and all(math.isfinite(v) for v in (t.point.x, t.point.y, t.point.z)):
            m.target, m.has_target = t.point, True
        b = s['battery']
        m.battery = b.percentage if b is not None and math.isfinite(b.percentage) else -1.0
        buf = io.BytesIO()
        m.serialize(buf)
        self.core.offer(self.hb_topic, buf.getvalue(), Heartbeat._type, Heartbeat._md5sum)
        self.pub_hb.publish(m)

    # --- peers -> local -----------------------------------------------------------------------
    def _deliver(self, sender, t, type_, md5, payload, latched):
        pub = self.pubs.get((sender, t.name))
        if pub is None:
            return
        if self.p['verify_payload'] or t.name == self.hb_topic:
            msg = self._class(type_)()
            try:
                msg.deserialize(payload)
            except Exception as e:      # noqa: BLE001 - genpy raises several kinds
                self.warn('%s/%s: payload does not deserialize as %s (%s): dropped'
                          % (sender, t.name, type_, e))
                self.core.drop('bad_payload', t.name)
                return
            if t.name == self.hb_topic:
                p = msg.position
                self.monitor.beat(sender, time.monotonic(), state=msg.state, mission=msg.mission_state,
                                  position=(p.x, p.y, p.z) if msg.has_position else None)
        self._publish((sender, t.name), pub, payload)

    def _publish(self, key, pub, payload):
        """Publish raw bytes.  The first message of a publisher waits (<= FIRST_WAIT s, on its own
        thread, later messages queue behind it) until every subscriber the master knows for the
        topic is connected: a just-started subscriber does not miss it."""
        raw = rospy.AnyMsg()
        raw._buff = payload
        if key in self._ready:
            pub.publish(raw)
            return
        with self._hold_lock:
            if key in self._held:
                if len(self._held[key]) < 100:
                    self._held[key].append(raw)
                return
            n = self._subscribers(pub.resolved_name)
            if pub.get_num_connections() >= n:
                self._ready.add(key)
                pub.publish(raw)
                return
            self._held[key] = [raw]
        threading.Thread(target=self._flush, args=(key, pub, n), daemon=True).start()

    def _flush(self, key, pub, n):
        end = time.monotonic() + FIRST_WAIT
        while pub.get_num_connections() < n and time.monotonic() < end and not rospy.is_shutdown():
            time.sleep(0.01)
        with self._hold_lock:
            for raw in self._held.pop(key):
                pub.publish(raw)
            self._ready.add(key)

    @staticmethod
    def _subscribers(topic):
        """Number of subscribers of topic registered at the master (0 when it cannot be asked)."""
        try:
            subs = rosgraph.Master(rospy.get_name()).getSystemState()[1]
        except Exception:       # noqa: BLE001
            return 0
        return sum(len(nodes) for name, nodes in subs if name == topic)

    # --- periodic -----------------------------------------------------------------------------
    def _team(self):
        now = time.monotonic()
        for name, alive in self.monitor.transitions(now):
            (rospy.loginfo if alive else rospy.logwarn)('relay %s: %s is %s' % (
                self.name, name, 'alive' if alive else 'GONE (no heartbeat for %.1f s)' % self.hb['timeout']))
        arr = DiagnosticArray()
        arr.header.stamp = rospy.Time.now()
        for name in sorted(self.monitor.last):
            st = DiagnosticStatus(name='team/%s' % name, hardware_id=name)
            age = self.monitor.age(name, now)
            alive = self.monitor.alive(name, now)
            st.level = DiagnosticStatus.OK if alive else DiagnosticStatus.STALE
            st.message = 'alive' if alive else ('never heard' if age is None else 'gone')
            info = self.monitor.info.get(name) or {}
            st.values = [KeyValue('age', '%.3f' % (-1.0 if age is None else age)),
                         KeyValue('state', str(info.get('state', ''))),
                         KeyValue('mission_state', str(info.get('mission', ''))),
                         KeyValue('position', str(info.get('position', '')))]
            arr.status.append(st)
        self.pub_team.publish(arr)

    def _statistics(self):
        s = self.core.snapshot()
        m = RelayStatistics()
        m.header.stamp = rospy.Time.now()
        m.uav_name, m.period = s['node'], s['period']
        m.topics = [RelayTopicStatistics(t['topic'], t['type'], t['sent'], t['received'], t['dropped'],
                                         t['bytes_sent'], t['bytes_received'], t['bandwidth_out'],
                                         t['bandwidth_in']) for t in s['topics']]
        m.bandwidth_out, m.bandwidth_in = s['bandwidth_out'], s['bandwidth_in']
        m.bytes_out, m.bytes_in = s['bytes_out'], s['bytes_in']
        m.drop_reasons = sorted(s['drops'])
        m.drop_counts = [int(s['drops'][k]) for k in m.drop_reasons]
        m.peers = [q['name'] for q in s['peers']]
        m.peers_connected = [q['connected'] for q in s['peers']]
        m.peers_age = [float(q['age']) for q in s['peers']]
        self.pub_stats.publish(m)

    def _loop(self):
        """Heartbeats, team state and statistics on wall-clock periods (independent of /clock)."""
        periods = [(1.0 / self.hb['rate'], self._heartbeat) if self.pub_hb else None,
                   (1.0 / self.p['team_rate'], self._team),
                   (1.0 / self.p['statistics_rate'], self._statistics)]
        periods = [x for x in periods if x]
        due = [time.monotonic()] * len(periods)
        while not self._stop.wait(0.01) and not rospy.is_shutdown():
            now = time.monotonic()
            for i, (period, fn) in enumerate(periods):
                if now >= due[i]:
                    due[i] = max(due[i] + period, now)
                    try:
                        fn()
                    except rospy.ROSException:
                        return              # shutting down
                    except Exception as e:  # noqa: BLE001
                        self.warn('%s failed: %s' % (fn.__name__, e))

    def stop(self):
        self._stop.set()
        self.core.stop()


def main():
    argv = rospy.myargv(sys.argv)
    if len(argv) == 3 and argv[1] == '--generate-key':
        made = generate_key_file(argv[2])
        print('%s %s' % ('created' if made else 'exists, left unchanged:', argv[2]))
        return 0
    rospy.init_node('relay')
    try:
        node = RelayNode()
    except (ValueError, OSError) as e:
        rospy.logfatal('relay: %s' % e)
        sys.exit(2)
    rospy.on_shutdown(node.stop)
    rospy.spin()
    return 0
