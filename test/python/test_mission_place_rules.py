"""The placing's geometry and rules (mission/place_rules.py), on constructed inputs."""
import math
from types import SimpleNamespace

import pytest

from wall_building.mission.place_rules import (FrameWatch, brick_shift, held_offset, robust_spot,
                                               view_point)
from wall_building.mission.port import BRICK, GPS, Odom


class FakePort:
    """odometry() in the GPS frame = truth + gps_off, optflow_position() = truth + of_off."""

    def __init__(self):
        self.truth = [10.0, 20.0, 3.0]
        self.gps_off = [0.5, -0.3]
        self.of_off = [-2.0, 1.0]
        self.t = 0.0
        self.frame = GPS
        self.optflow = True

    def now(self):
        return self.t

    def odometry(self):
        p = (self.truth[0] + self.gps_off[0], self.truth[1] + self.gps_off[1], self.truth[2])
        return Odom(p, (0.0, 0.0, 0.0), 0.0, self.frame, self.t)

    def optflow_position(self):
        if not self.optflow:
            return None
        return (self.truth[0] + self.of_off[0], self.truth[1] + self.of_off[1], self.truth[2]), self.t


def test_the_frame_watch_follows_the_gps_frames_motion_not_the_uavs():
    port = FakePort()
    fw = FrameWatch(port)
    assert fw.start()
    spot_gps = (12.0, 21.0)                            # a spot seen now, in the GPS frame
    spot = fw.to_placing(spot_gps)
    assert spot == pytest.approx(spot_gps)
    # the UAV flies 1 m east, the GPS frame moves 0.2 m north: the same place in the world is
    # 0.2 m farther north in the GPS frame now
    port.truth[0] += 1.0
    port.gps_off[1] += 0.2
    port.t += 3.0
    assert fw.motion() == pytest.approx((0.0, 0.2))
    assert fw.to_gps(spot) == pytest.approx((12.0, 21.2))
    # a point of the GPS frame of now back into the placing frame
    assert fw.to_placing((12.0, 21.2, 2.5)) == pytest.approx((12.0, 21.0, 2.5))


def test_the_frame_watch_holds_its_last_motion_without_an_optic_flow_estimate():
    port = FakePort()
    fw = FrameWatch(port)
    fw.start()
    port.gps_off[0] += 0.1
    assert fw.motion() == pytest.approx((0.1, 0.0))
    port.optflow = False                               # stream lost
    port.gps_off[0] += 0.3
    assert fw.motion() == pytest.approx((0.1, 0.0))
    port.optflow, port.frame = True, BRICK             # another estimator flies: not the GPS frame
    assert fw.motion() == pytest.approx((0.1, 0.0))
    port.frame = GPS
    assert fw.motion() == pytest.approx((0.4, 0.0))


def test_without_any_optic_flow_the_placing_frame_is_the_gps_frame():
    port = FakePort()
    port.optflow = False
    fw = FrameWatch(port)
    assert not fw.start()
    port.gps_off[0] += 0.3
    assert fw.to_gps((1.0, 2.0)) == (1.0, 2.0)


def test_a_stale_optic_flow_estimate_is_not_used():
    port = FakePort()
    fw = FrameWatch(port, max_age=0.5)
    fw.start()
    stale = port.optflow_position
    port.optflow_position = lambda: (stale()[0], port.t - 2.0)
    port.gps_off[0] += 0.3
    assert fw.motion() == (0.0, 0.0)


def test_the_held_offset_puts_the_brick_where_the_magnet_took_it():
    # the UAV 0.05 m along the brick's axis and 0.02 m across from its centre, heading along it:
    # the brick's centre is 0.05 m behind and 0.02 m to the right of the body
    off = held_offset((0.05, 0.02, 0.5), 0.0)
    assert off == pytest.approx((-0.05, -0.02))
    # the same UAV turned by pi in the brick's frame (eq. 6 took the other axis)
    off2 = held_offset((-0.05, -0.02, 0.5), math.pi)
    assert off2 == pytest.approx((-0.05, -0.02), abs=1e-12)
    # flying at heading pi/2 the brick's centre is 0.05 m south and 0.02 m east of the body
    assert brick_shift(off, 0.5 * math.pi) == pytest.approx((0.02, -0.05))
    assert brick_shift(None, 1.0) == (0.0, 0.0)


def test_the_view_point_has_the_row_end_ahead_of_the_body():
    pp = SimpleNamespace(spot_gap=0.05, view_row_end=0.3)
    h = 0.7
    spot = (5.0, 5.0)
    v = view_point(spot, 0.3, h, h, pp)               # facing along the channel
    d = ((spot[0] - v[0]) * math.cos(h) + (spot[1] - v[1]) * math.sin(h))
    assert d == pytest.approx(0.15 + 0.05 + 0.3)      # the row end 0.3 m ahead of the body
    v = view_point(spot, 0.6, h + math.pi, h, pp)      # facing the channel's start
    d = ((v[0] - spot[0]) * math.cos(h) + (v[1] - spot[1]) * math.sin(h))
    assert d == pytest.approx(0.3 - 0.35)             # the row end 0.3 m ahead, toward the start


def test_the_robust_spot_ignores_a_stray_spot_and_needs_agreement():
    spots = [(1.0, 0.0), (1.02, 0.01), (0.99, -0.01), (1.6, 0.0)]
    m, steady = robust_spot(spots, 0.1, 3)
    assert steady and m[0] == pytest.approx(1.01, abs=0.011) and abs(m[1]) < 0.01
    m, steady = robust_spot([(1.0, 0.0), (1.5, 0.0), (2.0, 0.0)], 0.1, 3)
    assert not steady
    assert robust_spot([], 0.1, 3) == (None, False)


def test_the_frame_watch_low_passes_the_gps_estimates_noise():
    port = FakePort()
    fw = FrameWatch(port, smoothing=1.0)
    fw.start()
    port.gps_off[0] += 0.1                             # a step of the GPS frame
    out = []
    for i in range(30):
        port.t += 0.1
        out.append(fw.motion()[0])
    assert out[0] == pytest.approx(0.01)              # 0.1 s of a 1 s time constant
    assert all(a < b for a, b in zip(out, out[1:]))
    assert out[-1] == pytest.approx(0.1, abs=0.01)


def test_align_moves_toward_a_peer_near_its_level_only_to_r_from_it():
    from wall_building.mission.place_rules import nearer_peer
    from wall_building.mission.port import Peer
    here, goal = (0.0, 0.0, 3.2), (0.8, 0.0, 3.2)
    peers = {'uav1': Peer('uav1', True, position=(3.3, 0.0, 3.0))}
    who, edge = nearer_peer(here, goal, peers, 3.0, 1.0)              # along toward it
    assert who == 'uav1'
    assert edge == pytest.approx((0.3, 0.0, 3.2))                     # to R from it, not further
    who, edge = nearer_peer((0.5, 0.0, 3.2), goal, peers, 3.0, 1.0)   # already within R: holds
    assert who == 'uav1' and edge == pytest.approx((0.5, 0.0, 3.2))
    two = dict(peers, uav2=Peer('uav2', True, position=(0.8, 2.9, 3.4)))
    who, edge = nearer_peer(here, goal, two, 3.0, 1.0)                # the nearer edge counts
    assert who == 'uav2' and edge[0] < 0.3
    assert math.hypot(edge[0] - 0.8, edge[1] - 2.9) == pytest.approx(3.0)
    away = (-0.8, 0.0, 3.2)
    assert nearer_peer(here, away, peers, 3.0, 1.0) == (None, away)   # away from it
    assert nearer_peer(here, goal, {'uav1': Peer('uav1', True, position=(2.5, 0.3, 4.5))},
                       3.0, 1.0) == (None, goal)                      # 1.3 m above
    assert nearer_peer(here, goal, {'uav1': Peer('uav1', False, position=(2.5, 0.3, 3.0))},
                       3.0, 1.0) == (None, goal)                      # gone
    assert nearer_peer(here, goal, {'uav1': Peer('uav1', True, position=(6.0, 0.0, 3.0))},
                       3.0, 1.0) == (None, goal)                      # farther than R


def test_a_non_finite_optic_flow_estimate_is_held_not_used():
    port = FakePort()
    fw = FrameWatch(port)
    fw.start()
    port.gps_off[0] += 0.2
    assert fw.motion() == pytest.approx((0.2, 0.0))
    port.of_off[0] = float('nan')
    port.gps_off[0] += 0.3
    assert fw.motion() == pytest.approx((0.2, 0.0))
    assert all(math.isfinite(v) for v in fw.to_gps((1.0, 2.0, 3.0)))


def test_on_axis_moves_a_point_across_the_line_only():
    from wall_building.mission.place_rules import on_axis
    h = 0.5
    p = on_axis((3.0, 1.0), (1.0, 2.0), h, 0.2)
    u, n = (math.cos(h), math.sin(h)), (-math.sin(h), math.cos(h))
    d = (p[0] - 1.0, p[1] - 2.0)
    assert d[0] * n[0] + d[1] * n[1] == pytest.approx(0.2)
    assert d[0] * u[0] + d[1] * u[1] == pytest.approx((3.0 - 1.0) * u[0] + (1.0 - 2.0) * u[1])


def test_axis_watch_follows_the_detected_axis_across_the_channel():
    from wall_building.mission.place_rules import AxisWatch
    h = -1.0
    n = (-math.sin(h), math.cos(h))
    w = AxisWatch((5.0, 5.0), h, 0.3)
    assert w.place((6.0, 4.0)) == pytest.approx(
        (5.0 + math.cos(h) * ((6 - 5) * math.cos(h) + (4 - 5) * math.sin(h)),
         5.0 + math.sin(h) * ((6 - 5) * math.cos(h) + (4 - 5) * math.sin(h))))   # nothing seen: on the line
    for k in range(30):   # detections 0.4 m to the left, anywhere along the channel
        a = 0.1 * k
        w.add((5.0 + a * math.cos(h) + 0.4 * n[0], 5.0 + a * math.sin(h) + 0.4 * n[1]))
    assert w.lateral == pytest.approx(0.4, abs=1e-6)
    q = w.place((5.0, 5.0))
    assert q == pytest.approx((5.0 + 0.4 * n[0], 5.0 + 0.4 * n[1]))


def test_speed_watch_measures_the_speed_over_its_window():
    from wall_building.mission.place_rules import SpeedWatch
    w = SpeedWatch(window=0.3)
    assert w.speed() is None
    for k in range(20):                      # 0.1 m/s along x, 0.05 m/s along y, at 100 Hz
        w.add(0.01 * k, (0.001 * k, 0.0005 * k))
    assert w.speed() == pytest.approx(math.hypot(0.1, 0.05))
    for k in range(20, 80):                  # then still
        w.add(0.01 * k, (0.019, 0.0095))
    assert w.speed() == pytest.approx(0.0)
    assert w.points[-1][0] - w.points[0][0] <= 0.3 + 0.011


def test_the_frame_watch_maps_the_placing_frame_into_the_optic_flow_frame():
    from wall_building.mission.port import OPTFLOW
    port = FakePort()
    fw = FrameWatch(port)
    with pytest.raises(ValueError):
        FrameWatch(port).use(OPTFLOW)                  # not started: no offset measured
    assert fw.start()
    w = (13.0, 17.0)                                   # a world point
    p = fw.to_placing((w[0] + port.gps_off[0], w[1] + port.gps_off[1]))
    port.gps_off[0] += 0.3                             # the GPS frame moves on
    port.t += 2.0
    assert fw.to_active(p) == pytest.approx((w[0] + port.gps_off[0], w[1] + port.gps_off[1]))
    fw.use(OPTFLOW)                                    # the controller now flies in the optic flow
    port.frame = OPTFLOW
    assert fw.to_active(p) == pytest.approx((w[0] + port.of_off[0], w[1] + port.of_off[1]))
    assert fw.from_active((w[0] + port.of_off[0], w[1] + port.of_off[1], 2.0)) == pytest.approx(p + (2.0,))
    fw.use(GPS)
    assert fw.to_active(p) == pytest.approx(fw.to_gps(p))


def test_off_the_spot_at_the_settle_timeout_across_or_along_aligns_again():
    # Full trial seed 31 (session 8): released 0.10 m along off its spot "anyway", a RED brick
    # landed on its neighbour and fell; across, the brick bounces off (session 7).
    from wall_building.mission.params import load_mission_params
    from wall_building.mission.place_rules import realign_reason
    pp = load_mission_params().place
    assert realign_reason(0.10, 0.0, pp) == 'along'
    assert realign_reason(-0.10, 0.01, pp) == 'along'
    assert realign_reason(0.0, 0.09, pp) == 'across'
    assert realign_reason(0.10, -0.09, pp) == 'across'
    assert realign_reason(0.05, 0.05, pp) is None          # released: within what waiting gains
