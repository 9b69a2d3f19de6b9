"""sim_world's re-publication while it waits for a lockstep consumer (needs the built messages:
make test): the same stamp again on the state topics, never on /tf (tf2 listeners warn
TF_REPEATED_DATA) and never on the IMU (a repeat would draw new sensor noise)."""
import threading
import types

from wall_building.ros.world_node import WorldNode


class Pub:
    def __init__(self):
        self.sent = []

    def publish(self, m):
        self.sent.append(m)

    def get_num_connections(self):
        return 1


class Uav:
    KEYS = ('odom', 'ground_truth', 'imu', 'garmin', 'diagnostics', 'gripper', 'battery')

    def __init__(self):
        self.calls = []
        for k, fn in zip(self.KEYS, ('publish_odom', 'publish_truth', 'publish_imu', 'publish_garmin',
                                      'publish_status', 'publish_gripper', 'publish_battery')):
            setattr(self, fn, lambda st, k=k: self.calls.append(k))

    def update_tf(self, st):
        self.calls.append('tf')


def node():
    n = types.SimpleNamespace(
        every={k: 1 for k in ('clock', 'tf', 'world_state') + Uav.KEYS}, step_count=7,
        msg_clock=types.SimpleNamespace(clock=None), pub_clock=Pub(), pub_tf=Pub(), pub_state=Pub(),
        pub_markers=Pub(), msg_tf=object(), lock=threading.RLock(), uavs=[Uav(), Uav()],
        world=types.SimpleNamespace(t=1.25, dt=0.005))
    n._world_state = lambda st: ('state', st)
    n._due = lambda key, force: WorldNode._due(n, key, force)
    n._log_uav_warnings = lambda: None
    n._publish_diagnostics = lambda st: None
    n._bodies = lambda: []
    return n


def test_a_step_publishes_tf_imu_and_state():
    n = node()
    WorldNode._publish(n)
    assert len(n.pub_tf.sent) == 1 and len(n.pub_state.sent) == 1 and len(n.pub_clock.sent) == 1
    assert all('imu' in u.calls and 'tf' in u.calls for u in n.uavs)


def test_a_repeat_sends_the_state_again_but_not_tf_nor_imu():
    n = node()
    WorldNode._publish(n, force=True, repeat=True)
    assert n.pub_tf.sent == [] and len(n.pub_state.sent) == 1 and len(n.pub_clock.sent) == 1
    for u in n.uavs:
        assert 'imu' not in u.calls and 'tf' not in u.calls
        assert {'odom', 'ground_truth', 'diagnostics', 'gripper'} <= set(u.calls)
