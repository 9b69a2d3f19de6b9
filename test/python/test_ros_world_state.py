"""/sim/world_state serialisation cache and conversions (needs the built messages: make test)."""
from io import BytesIO

import numpy as np
import pytest
import rospy

from wall_building.msg import Body, WorldState
from wall_building.ros.conversions import matrix_from_rpy, quaternion_from_matrix
from wall_building.ros.markers import world_markers
from wall_building.ros.world_state import WorldStateCache, body_msg


def bodies(z=0.1):
    return [{'name': 'b1', 'type': 'BRICK_RED', 'state': 'RESTING', 'center': (1.0, 2.0, z),
             'rotation': (0.0, 0.0, 0.0, 1.0), 'size': (0.3, 0.2, 0.2), 'attached_to': ''},
            {'name': 'uav1', 'type': 'UAV', 'state': 'FLYING', 'center': np.array((3.0, 4.0, 5.0)),
             'rotation': (0.0, 0.0, 0.7071068, 0.7071068), 'size': (0.65, 0.65, 0.45), 'attached_to': ''}]


def roundtrip(msg):
    buf = BytesIO()
    msg.serialize(buf)
    out = WorldState()
    out.deserialize(buf.getvalue())
    return out


def test_cached_message_deserialises_as_an_ordinary_world_state():
    cache = WorldStateCache()
    out = roundtrip(cache.message(rospy.Time(12, 5000), bodies()))
    assert out.header.stamp == rospy.Time(12, 5000) and out.header.frame_id == 'world'
    assert [b.name for b in out.bodies] == ['b1', 'uav1']
    assert out.bodies[0].type == Body.TYPE_BRICK_RED and out.bodies[1].state == Body.STATE_FLYING
    assert out.bodies[1].pose.position.z == pytest.approx(5.0)
    assert out.bodies[0].size.x == pytest.approx(0.3)


def test_a_moved_body_is_serialised_again():
    cache = WorldStateCache()
    cache.message(rospy.Time(1), bodies(z=0.1))
    out = roundtrip(cache.message(rospy.Time(2), bodies(z=0.5)))
    assert out.bodies[0].pose.position.z == pytest.approx(0.5)


def test_unknown_type_or_state_is_a_clear_error():
    b = bodies()[0]
    with pytest.raises(ValueError, match='unknown type'):
        body_msg(dict(b, type='DRAGON'))
    with pytest.raises(ValueError, match='unknown state'):
        body_msg(dict(b, state='MELTING'))


@pytest.mark.parametrize('rpy', [(0, 0, 0), (0.3, -0.2, 2.5), (3.0175508, 0.1230985, -1.5784504),
                                 (np.pi, 0, -np.pi / 2)])
def test_quaternion_of_a_rotation_matrix(rpy):
    r = matrix_from_rpy(*rpy)
    x, y, z, w = quaternion_from_matrix(r)
    back = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    assert np.allclose(back, r, atol=1e-9)


def test_markers_one_cube_per_body():
    m = world_markers(bodies(), rospy.Time(1))
    assert len(m.markers) == 2 and m.markers[0].ns == 'brick_red' and m.markers[0].color.r > 0.5


def test_assembled_blobs_keep_all_bodies_in_order():
    cache = WorldStateCache()
    a, b = bodies()
    out = roundtrip(cache.assemble(rospy.Time(3), [cache.blob([a]), cache.blob([b])]))
    assert [x.name for x in out.bodies] == ['b1', 'uav1']


def test_fast_body_bytes_are_the_message_serialisation():
    from wall_building.ros.world_state import blob_of, body_bytes
    rng = np.random.default_rng(2)
    for b in bodies() + [dict(bodies()[0], name='brick_blue_17', state='ATTACHED', attached_to='uav3',
                              center=rng.normal(size=3), rotation=tuple(rng.normal(size=4)))]:
        buf = BytesIO()
        body_msg(b).serialize(buf)
        assert body_bytes(b) == buf.getvalue()
    blob, n = blob_of(bodies())
    out = roundtrip(WorldStateCache.assemble(rospy.Time(1), [(blob, n)]))
    assert [x.name for x in out.bodies] == ['b1', 'uav1'] and out.bodies[1].pose.orientation.w == pytest.approx(0.7071068)
    with pytest.raises(ValueError, match='unknown type'):
        body_bytes(dict(bodies()[0], type='DRAGON'))
