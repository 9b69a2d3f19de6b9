"""The placing sub-machine (S12, paper Fig. 19) and the S12 -> S11 path on the simulator."""
import math
import os

import numpy as np
import pytest

from mission_plant import SimPort, airborne, make_context, visited, with_plan
from wall_building.arena import load_arena
from wall_building.mission.grasping import grasping_machine
from wall_building.mission.place_rules import along
from wall_building.mission.placing import placing_machine, wait_position
from wall_building.mission.top import mission_machine
from wall_building.planning.plan_state import PLACED

ARENA = os.path.join(os.path.dirname(__file__), '..', '..', 'config', 'arenas', 'default.yaml')


@pytest.fixture(scope='module')
def arena():
    return load_arena(ARENA)


def held_brick(port):
    return port.env.gripper_state(port.name).brick_id


def released_at(port, ctx, bid):
    """(along from the channel's start, lateral) [m] of the brick bid's centre where it was let go."""
    x, y = port.released_centres[bid][:2]
    ch = port.env.channels[ctx.item.channel]
    along, lat = ch.local(x, y)
    return along + ch.half, lat


def place_once(arena, seed, **plant):
    """(port, ctx, brick id, placing outcome): one grasp and one placing on the plant with the
    given SimPort options."""
    port = SimPort(arena, 'uav1', seed=seed, time_limit=300.0)
    for k, v in plant.items():
        setattr(port, k, v)
    ctx = with_plan(make_context(port))
    airborne(port)
    assert grasping_machine(ctx).execute() == 'grasped'
    bid = held_brick(port)
    return port, ctx, bid, placing_machine(ctx).execute()


def assert_placed_or_rightly_judged(port, ctx, bid, outcome):
    """The placing let the brick go; whether it stays is the bounce model's draw on the release
    error (sim/bricks: p_bounce), so: 'placed' with the brick on the wall, or 'bad_place' with it
    bounced off (the release check right either way)."""
    b = port.env.brick(bid)
    bounced = any(e.kind == 'BRICK_BOUNCED' and e.other == bid for e in port.world.events)
    if outcome == 'placed':
        assert (b.state, b.channel, b.layer) == ('ON_WALL', ctx.item.channel, ctx.item.layer)
    else:
        assert outcome == 'bad_place' and bounced, outcome
    return b


def test_full_placing_puts_the_brick_at_its_pattern_position(arena):
    port = SimPort(arena, 'uav1', seed=11, time_limit=250.0)
    # (the bounce model's draw is not this test's: an entry within the capture width stays; it
    # drew a bounce at p 0.12 once the aim moved by a few mm, session 13)
    port.env.field.e0 = 1e6
    ctx = with_plan(make_context(port))
    airborne(port)
    assert grasping_machine(ctx).execute() == 'grasped'
    bid = held_brick(port)
    assert placing_machine(ctx).execute() == 'placed'
    assert visited(ctx)[-7:] == ['S12_PLACING/' + s for s in ('FLY_TO_WAIT', 'AREA_LOCK',
                                                               'ABOVE_CHANNEL', 'ALIGN', 'DESCEND',
                                                               'RELEASE', 'CHECK')]
    b = port.env.brick(bid)
    it = ctx.item
    assert (b.state, b.channel, b.layer) == ('ON_WALL', it.channel, it.layer)
    ch = arena.channels[it.channel]
    # at pattern slot 0 (arena.model.slot_layout: equal gaps at the start and between bricks)
    assert b.along == pytest.approx(ch.slots(1)[0].along, abs=0.08)
    assert math.hypot(b.box.cx - it.place[0], b.box.cy - it.place[1]) < 0.1
    assert ctx.plan_state.status[it.id] == PLACED and not ctx.plan_state.holding
    assert ctx.status.counters['placed'] == 1 and ctx.status.counters['bounced'] == 0
    assert not port.gripper().magnet_on
    assert ch.index == it.channel
    # the place request carries the mapped channel direction (the detector orients its spot
    # along it and measures from the start end)
    from wall_building.mission.port import DET_PLACE
    place = [(m, h) for _, m, h in port.detector_requests if m[0] == DET_PLACE]
    assert place and all(h == pytest.approx(it.place_heading) for _, h in place)
    assert math.cos(place[0][1] - ch.heading) > 0.99


def test_place_detections_measured_from_the_wrong_end_are_ignored(arena):
    port, ctx, bid, out = place_once(arena, 13, flip_left=0.5)
    assert_placed_or_rightly_judged(port, ctx, bid, out)
    # let go at the start end (the plant's spot: 0.05 m after the free wall's border), not the far end
    along, lat = released_at(port, ctx, bid)
    assert along == pytest.approx(0.5 * ctx.item.length + 0.05, abs=0.08)
    assert abs(lat) < 0.12          # bench_placing.py --seeds 40: max 0.11 m


def test_the_uav_turns_when_the_detector_measures_from_the_channels_end(arena):
    # the UAV faces the channel's end (AboveChannel); a detector that then measures the free wall
    # from that end (its left/right the other way round) makes it turn to face the start
    port = SimPort(arena, 'uav1', seed=15, time_limit=250.0)
    port.right_is_back = True
    ctx = with_plan(make_context(port))
    airborne(port)
    assert grasping_machine(ctx).execute() == 'grasped'
    bid = held_brick(port)
    placing_machine(ctx).execute()
    assert any('turning to heading' in t for _, _, t in port.log)
    assert not any('the mapped place is used' in t for _, _, t in port.log)
    assert math.cos(ctx.place['heading'] - ctx.item.place_heading) < -0.9    # facing the start
    # let go over the slot at the channel's start end (whether it then stays is the sim's dice)
    rel = [e for e in port.world.events if e.kind == 'BRICK_RELEASED' and e.other == bid]
    assert len(rel) == 1
    x, y = (float(v) for v in rel[0].text.split('(')[1].split(',')[:2])
    along, lat = port.env.channels[ctx.item.channel].local(x, y)
    assert along + port.env.channels[ctx.item.channel].half == pytest.approx(
        0.5 * ctx.item.length + 0.05, abs=0.12)
    assert abs(lat) < 0.1


def test_the_uav_faces_the_channels_end_so_the_camera_sees_the_free_wall(arena):
    # the same mount as the ROS detector (image right = the UAV's front): no turn is needed
    port = SimPort(arena, 'uav1', seed=15, time_limit=250.0)
    port.right_is_front = True
    ctx = with_plan(make_context(port))
    airborne(port)
    assert grasping_machine(ctx).execute() == 'grasped'
    # released over the channel (whether it stays is the bounce model's draw on the release error,
    # bench_placing.py, not what this test is about)
    assert placing_machine(ctx).execute() in ('placed', 'bad_place')
    assert 'S12_PLACING/RELEASE' in visited(ctx)
    assert not any('turning to heading' in t for _, _, t in port.log)
    assert math.cos(ctx.place['heading'] - ctx.item.place_heading) > 0.99


def test_a_brick_that_bounces_off_is_detected_and_planned_again(arena):
    port = SimPort(arena, 'uav1', seed=14, time_limit=250.0)
    port.spot_lateral_bias = 0.25          # the brick comes down on the channel's edge
    ctx = with_plan(make_context(port))
    airborne(port)
    assert grasping_machine(ctx).execute() == 'grasped'
    bid = held_brick(port)
    assert placing_machine(ctx).execute() == 'bad_place'
    assert port.env.brick(bid).state != 'ON_WALL'
    # bounced off the channel's edge or fell beside it: not on the wall
    assert not [e for e in port.world.events if e.kind == 'BRICK_ON_WALL' and e.other == bid]
    assert ctx.status.counters['bounced'] == 1 and ctx.status.counters['placed'] == 0
    assert ctx.plan_state.current == ctx.item.id and ctx.plan_state.status[ctx.item.id] != PLACED


def test_wait_position_is_beside_the_channel_on_the_uav_side(arena):
    port = SimPort(arena, 'uav1', seed=0)
    it = with_plan(make_context(port)).item
    for uav_xy in ((10.0, 10.0), (20.0, 48.0)):
        w = wait_position(it, uav_xy, 3.0)
        assert math.hypot(w[0] - it.place[0], w[1] - it.place[1]) == pytest.approx(3.0)
        n = (-math.sin(it.place_heading), math.cos(it.place_heading))
        side = lambda p: (p[0] - it.place[0]) * n[0] + (p[1] - it.place[1]) * n[1]  # noqa: E731
        assert side(w) * side(uav_xy) > 0


def test_brick_dropped_on_the_way_goes_to_s11_and_the_same_brick_is_planned_again(arena):
    port = SimPort(arena, 'uav1', seed=12, time_limit=300.0)
    ctx = make_context(port)
    sm = mission_machine(ctx)
    entered = {}

    def drop(p):
        if ctx.status.path == 'S12_PLACING/FLY_TO_WAIT':
            entered.setdefault('t', p.now())
            return p.now() - entered['t'] > 3.0
        return False
    port.drop = drop
    port.stop = lambda p: 'S11_ASSIGN_CURRENT' in visited(ctx)
    assert sm.execute() == 'preempted'
    path = visited(ctx)
    i = path.index('S11_ASSIGN_CURRENT')
    assert path[i - 1] == 'S12_PLACING/FLY_TO_WAIT' and path[i + 1] == 'S9_CHECK_UAV'
    dropped = [e for e in port.world.events if e.kind == 'BRICK_RELEASED']
    assert len(dropped) == 1
    assert ctx.status.counters['dropped'] == 1 and ctx.status.counters['placed'] == 0
    first = ctx.plan.items[0].id
    assert ctx.plan_state.current == first and ctx.item.id == first      # the same brick again
    assert ctx.plan_state.attempts[first] == 1


def test_no_brick_is_released_over_the_channel_without_a_confirmed_spot(arena):
    """ROS trial seed 31: every place detection was rejected and the brick, released at the
    mapped place, fell beside the wall (the map is in the scan's GPS frame, the GPS drifted).
    Without a usable spot the UAV aligns again once, then lets the brick go beside the wall
    (DISCARD), never over the channel."""
    port = SimPort(arena, 'uav1', seed=11, time_limit=300.0)
    ctx = with_plan(make_context(port))
    airborne(port)
    assert grasping_machine(ctx).execute() == 'grasped'
    bid = held_brick(port)
    port.blind = lambda p: ctx.status.path.startswith('S12_PLACING')
    assert placing_machine(ctx).execute() == 'failed'
    path = visited(ctx)
    assert 'S12_PLACING/DESCEND' not in path and 'S12_PLACING/RELEASE' not in path
    assert path[-1] == 'S12_PLACING/DISCARD'
    assert any('aligning again (1/1)' in t for _, _, t in port.log)
    assert any('is not released over the channel' in t for _, _, t in port.log)
    # let go at the wait position, beside the wall: not on it, not in its channel
    until_t = port.now() + 5.0
    while port.now() < until_t:
        port.sleep(0.1)
    b = port.env.brick(bid)
    assert b.state != 'ON_WALL'
    ch = arena.channels[ctx.item.channel]
    assert math.hypot(b.box.cx - ctx.item.place[0], b.box.cy - ctx.item.place[1]) > 1.0
    assert ctx.plan_state.status[ctx.item.id] != PLACED
    assert ch.index == ctx.item.channel


def test_slot_0_of_channel_1_at_the_w_joint_is_placed_not_bounced(arena):
    # uav2's first brick lies at the W joint, within channel 0's end rectangle too: the sim gave
    # it to channel 0 (first in index order), which threw it off as 'too wide across the mouth'
    # whenever its centre was on channel 0's side ("free wall under the UAV", 5 bounces in a row)
    port = SimPort(arena, 'uav2', seed=2, names=['uav1', 'uav2', 'uav3'], time_limit=300.0)
    ctx = with_plan(make_context(port))
    assert (ctx.item.channel, ctx.item.slot) == (1, 0)
    airborne(port)
    assert grasping_machine(ctx).execute() == 'grasped'
    bid = held_brick(port)
    assert placing_machine(ctx).execute() == 'placed'
    b = port.env.brick(bid)
    assert (b.state, b.channel, b.layer) == ('ON_WALL', 1, 1)
    assert not [e for e in port.world.events if e.kind == 'BRICK_BOUNCED']


def test_the_release_check_looks_from_behind_high_enough_to_see_both_ends():
    from wall_building.arena import constants as K
    from wall_building.mission.params import load_mission_params
    from wall_building.mission.placing import check_height, check_viewpoint
    pp = load_mission_params().place
    surface, h = 1.7, 0.3
    u = (math.cos(h), math.sin(h))
    for c in ('RED', 'GREEN', 'BLUE', 'ORANGE'):
        L = K.BRICK_TYPES[c].length
        v = check_viewpoint((10.0, 20.0), L, h, pp)
        back = (10.0 - v[0]) * u[0] + (20.0 - v[1]) * u[1]
        assert back == pytest.approx(0.5 * L + pp.check_back), c   # behind the brick's near end
        for facing in (h, h + math.pi):
            z = check_height(surface, L, facing, h, pp)
            assert z >= surface + pp.align_above_layer - 1e-9, c
            cam = z - pp.check_camera_below - surface
            fwd = math.cos(facing - h) > 0
            ca = pp.check_camera_offset * (1 if fwd else -1)
            t_ahead = pp.check_view_tan_forward if fwd else pp.check_view_tan_backward
            t_behind = pp.check_view_tan_backward if fwd else pp.check_view_tan_forward
            # from the viewpoint the camera sees a RED spot after the brick ...
            assert t_ahead * cam + ca >= back + 0.5 * L + pp.check_view_ahead - 1e-9, (c, facing)
            # ... and the neighbour's end before the slot
            assert -t_behind * cam + ca <= back - 0.5 * L - pp.check_view_behind + 1e-9, (c, facing)
    # a RED brick facing the channel's end fits below the place height (3.5 m) on layer 1
    assert check_height(surface, K.BRICK_TYPES['RED'].length, h, h, pp) <= 3.5


def _mount_view_tangents(rpy, half_tan):
    """(forward, backward) x / -z [m/m] of the depth camera's image x edge rays in the body frame."""
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    rot = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]]) @ np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]]) @ \
        np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ends = sorted(b[0] / -b[2] for b in (rot @ np.array([s * half_tan, 0.0, 1.0]) for s in (1.0, -1.0)))
    return ends[1], -ends[0]


def test_the_checks_view_along_the_channel_is_the_mounts():
    """mission.yaml check_view_tan_* are the D435's 87 deg axis (datasheet) as mounted along body x
    (uav_frames.yaml rgbd); the simulated camera (cameras.yaml intrinsics) sees at least that."""
    import yaml
    from wall_building.mission.params import load_mission_params
    root = os.path.join(os.path.dirname(__file__), '..', '..', 'config')
    with open(os.path.join(root, 'uav_frames.yaml')) as f:
        mount = yaml.safe_load(f)['frames']['rgbd']
    with open(os.path.join(root, 'cameras.yaml')) as f:
        depth = yaml.safe_load(f)['depth']
    pp = load_mission_params().place
    fwd, back = _mount_view_tangents(mount['rpy'], math.tan(math.radians(43.5)))
    assert (pp.check_view_tan_forward, pp.check_view_tan_backward) == pytest.approx((fwd, back), abs=0.005)
    sim = _mount_view_tangents(mount['rpy'], min(depth['cx'], depth['width'] - depth['cx']) / depth['fx'])
    assert sim[0] >= pp.check_view_tan_forward and sim[1] >= pp.check_view_tan_backward
    assert pp.check_camera_offset == pytest.approx(mount['xyz'][0])
    assert pp.check_camera_below == pytest.approx(-mount['xyz'][2])


def test_the_spot_gap_of_the_check_is_the_detectors():
    import yaml
    from wall_building.mission.params import load_mission_params
    root = os.path.join(os.path.dirname(__file__), '..', '..', 'config')
    with open(os.path.join(root, 'detection.yaml')) as f:
        det = yaml.safe_load(f)
    place = det['place']
    assert load_mission_params().place.spot_gap == place['end_gap']


def test_the_check_verdict_leaves_the_middle_unconfirmed():
    # ROS trial seed 31 (one UAV): the brick stayed, but the GPS frame moved 0.2 m between the
    # release and the check: the votes said -0.04 .. -0.08 m, the old verdict (median > 0) "bounced".
    from wall_building.mission.placing import check_verdict
    assert check_verdict([-0.04, -0.08, -0.05, -0.08, -0.05], 0.0, 0.08) == 'unconfirmed'
    assert check_verdict([0.24, 0.23, 0.25, 0.25, 0.3], 0.0, 0.08) == 'placed'
    assert check_verdict([-0.24, -0.27, -0.22, -0.27, -0.23], 0.0, 0.08) == 'bounced'
    assert check_verdict([], 0.0, 0.08) == 'unconfirmed'
    assert check_verdict([-0.1, 0.09, 0.2], 0.0, 0.08) == 'placed'   # the median decides
    # one stray vote is no bounce (ROS trial seed 31, session 6); three are
    assert check_verdict([-0.32], 0.0, 0.08, 3) == 'unconfirmed'
    assert check_verdict([-0.32, -0.3, -0.28], 0.0, 0.08, 3) == 'bounced'
    assert check_verdict([0.32], 0.0, 0.08, 3) == 'placed'
    # two votes well behind (a quarter of the brick's length) are a bounce: full trial seed 3, a
    # BLUE read -0.68, -0.39 m, was taken as placed and the next brick went into its slot
    assert check_verdict([-0.68, -0.39], 0.0, 0.02, 3, 1.2) == 'bounced'
    assert check_verdict([-0.68, -0.2], 0.0, 0.02, 3, 1.2) == 'unconfirmed'   # one is not far
    assert check_verdict([-0.32], 0.0, 0.02, 3, 0.3) == 'unconfirmed'         # one is a stray


def test_the_configured_check_takes_the_nearer_side():
    # Full trial seed 31 (session 8): a RED brick fell off the wall; the check's votes said -0.06 ..
    # -0.09 m (a bounce is -L/2 = -0.15, a stay +0.15); with the old 0.08 m dead zone it was taken as
    # placed and the next four bricks of its row went one slot off.  Both wrong verdicts shift the
    # row, so the configured check decides by the nearer side.
    from wall_building.mission.params import load_mission_params
    from wall_building.mission.placing import check_verdict
    pp = load_mission_params().place
    args = (pp.stay_margin, pp.check_dead_zone, pp.check_min_bounced)
    assert check_verdict([-0.07, -0.06, -0.09, -0.07, -0.07], *args) == 'bounced'
    assert check_verdict([0.10, 0.11, 0.10, 0.10, 0.10], *args) == 'placed'
    assert check_verdict([0.05, 0.06, 0.04, 0.07, 0.05], *args) == 'placed'


def test_the_descent_corrects_across_the_channel_from_complete_spots():
    # Across the channel a complete spot within lateral_gate corrects the goal, an incomplete one
    # only with lateral_any (the ROS trial's incomplete spots lay 0.06-0.07 m to one side); along it
    # only a complete one does.
    from wall_building.mission.placing import filter_spot
    h = 0.5
    c, s = math.cos(h), math.sin(h)
    across = (-0.05 * s, 0.05 * c)                 # 0.05 m across the channel
    ahead = (0.1 * c, 0.1 * s)                     # 0.1 m along it
    p = (across[0] + ahead[0], across[1] + ahead[1])
    assert filter_spot([0.0, 0.0], p, False, h, 0.1) == pytest.approx([0.0, 0.0])
    m = filter_spot([0.0, 0.0], p, False, h, 0.1, lateral_any=True)
    assert m[0] * c + m[1] * s == pytest.approx(0.0, abs=1e-9)          # not along
    assert -m[0] * s + m[1] * c == pytest.approx(0.3 * 0.05)            # across
    m = filter_spot([0.0, 0.0], p, True, h, 0.1)
    assert m[0] * c + m[1] * s == pytest.approx(0.3 * 0.1)
    assert -m[0] * s + m[1] * c == pytest.approx(0.3 * 0.05)
    m = filter_spot([0.0, 0.0], p, True, h, 0.1, along_ok=False)        # across only
    assert m[0] * c + m[1] * s == pytest.approx(0.0, abs=1e-9)
    m = filter_spot([0.0, 0.0], (3 * across[0], 3 * across[1]), True, h, 0.1)   # 0.15 m: ignored
    assert m == pytest.approx([0.0, 0.0])


@pytest.mark.parametrize('seed', [11, 12])
def test_the_uav_aligns_behind_the_spot_when_the_wall_under_it_is_hidden(arena, seed):
    """ROS trial seed 31 (uav3, 600-650 s): with a brick carried the wall under the body is unseen
    (the carried brick's and the leg's shadows), so a spot is complete only while the row's end is
    0.2-0.8 m ahead of the body; straight above the spot the detector gives spots short of the row's
    end, incomplete, and one complete spot in five was 0.2-0.7 m too far.  The UAV chased both and
    never aligned (6 ALIGN timeouts in the full trial, each a discarded brick).  It must align with
    the spot seen ahead (place.view_row_end), from the median of the complete spots, and place."""
    port, ctx, bid, out = place_once(arena, seed, occlusion=True, spot_outliers=0.2)
    path = visited(ctx)
    assert 'S12_PLACING/DISCARD' not in path
    b = assert_placed_or_rightly_judged(port, ctx, bid, out)
    it = ctx.item
    along, lat = released_at(port, ctx, bid)
    assert along == pytest.approx(0.5 * it.length + 0.05, abs=0.1) and abs(lat) < 0.1
    if out == 'bad_place':
        return
    # at its pattern slot (scoring.SLOT_TOL: within half a RED brick of the slot's centre)
    assert b.along == pytest.approx(0.5 * it.length, abs=0.15)


@pytest.mark.parametrize('seed', [11, 12, 13, 14])
def test_spots_seen_during_the_descent_do_not_move_the_brick_along_the_channel(arena, seed):
    """ROS full trial seed 31 (session 6): below the alignment height, with the row's start under
    the carried brick, complete spots lay 0.0-0.4 m too far (here 0.05-0.15 m: all pass the gate); DESCEND's along corrections from those
    near the mean crept it 0.12 m past the slot, and every later brick of the row followed.  No
    spot is used below place.spot_min_height."""
    port, ctx, bid, out = place_once(arena, seed, occlusion=True, low_spot_creep=(0.05, 0.15))
    assert_placed_or_rightly_judged(port, ctx, bid, out)
    along, _ = released_at(port, ctx, bid)
    assert along == pytest.approx(0.5 * ctx.item.length + 0.05, abs=0.1)   # creep: +0.1-0.15


def test_descend_flies_onto_the_spot_before_going_down_to_the_release_height(arena):
    """ROS trial seed 31 (session 7): descending while flying along from the view point, half of
    the flight was below spot_min_height (no spots) and the brick landed 0.18 m past its spot.  The
    UAV first flies onto the spot above spot_min_height (place.hold_margin), then straight down."""
    port = SimPort(arena, 'uav1', seed=12, time_limit=300.0)
    port.occlusion = True
    ctx = with_plan(make_context(port))
    airborne(port)
    assert grasping_machine(ctx).execute() == 'grasped'
    pp = ctx.p.place
    surface = ctx.item.place[2] - 0.1
    goals, go = [], ctx.goto

    def goto(p, h):
        if ctx.status.path.endswith('DESCEND'):
            goals.append((tuple(p), ctx.place['frame'].to_placing(port.odometry().position),
                          ctx.place.get('spot'), ctx.place.get('brick_shift', (0.0, 0.0))))
        return go(p, h)
    ctx.goto = goto
    placing_machine(ctx).execute()
    assert goals
    low = [g for g in goals if g[0][2] < surface + pp.spot_min_height]
    high = [g for g in goals if g[0][2] >= surface + pp.spot_min_height]
    assert high and low and goals.index(low[0]) > goals.index(high[0])
    _, here, spot, sh = low[0]
    # the first low goal is sent with the body over the spot
    assert math.hypot(here[0] - (spot[0] - sh[0]), here[1] - (spot[1] - sh[1])) < pp.over_radius + 0.01
    assert high[0][0][2] == pytest.approx(surface + pp.spot_min_height + pp.hold_margin)


def test_the_blind_part_can_fly_on_the_optic_flow_and_the_check_is_back_in_gps(arena):
    """place.blind_estimator OPTFLOW: the last part of DESCEND and the release fly in the optic-flow
    frame (the placing frame shifted by FrameWatch's offset), the check in the GPS frame again."""
    port = SimPort(arena, 'uav1', seed=12, time_limit=300.0)
    ctx = with_plan(make_context(port, overrides={'place': {'blind_estimator': 'OPTFLOW'}}))
    airborne(port)
    assert grasping_machine(ctx).execute() == 'grasped'
    bid = held_brick(port)
    used = []
    orig = port.set_estimator

    def set_estimator(name):
        used.append((ctx.status.path.split('/')[-1], name))
        return orig(name)
    port.set_estimator = set_estimator
    out = placing_machine(ctx).execute()
    assert ('DESCEND', 'OPTFLOW') in used and ('RELEASE', 'GPS') in used
    assert port.uav_status().active_estimator == 'GPS' and ctx.place['frame'].active == 'GPS'
    assert_placed_or_rightly_judged(port, ctx, bid, out)
    along, lat = released_at(port, ctx, bid)
    assert along == pytest.approx(0.5 * ctx.item.length + 0.05, abs=0.1) and abs(lat) < 0.12


@pytest.mark.parametrize('bounce', [False, True])
def test_after_an_abandoned_slot_the_brick_goes_to_its_own_slot(arena, bounce):
    # Full trial seed 31 (session 8): slot 0 of a row was abandoned (its BLUE brick could not be
    # placed) and the next brick was let go at the row's leftmost free spot, slot 0's place.
    # And the release check judges it (full trial seed 3, session 12: with the detector's leftmost
    # free spot the gap hid it, every brick after a gap was "taken as placed, unconfirmed").
    port = SimPort(arena, 'uav1', seed=12, time_limit=300.0)
    if bounce:
        port.spot_lateral_bias = 0.25          # the brick comes down on the channel's edge
    ctx = with_plan(make_context(port))
    st = ctx.plan_state
    first = ctx.item
    st.status[first.id] = 'abandoned'
    ctx.item = st.next_item(port.now())
    assert (ctx.item.channel, ctx.item.layer, ctx.item.slot) == (first.channel, first.layer, first.slot + 1)
    assert st.skipped_before(ctx.item) > first.length
    airborne(port)
    assert grasping_machine(ctx).execute() == 'grasped'
    bid = held_brick(port)
    outcome = placing_machine(ctx).execute()
    ch = port.env.channels[ctx.item.channel]
    own = ch.local(*ctx.item.place[:2])[0] + ch.half
    gap = ch.local(*first.place[:2])[0] + ch.half
    along, lat = released_at(port, ctx, bid)
    assert abs(along - own) < 0.1, (along, own, gap)
    assert len(ctx.place['check']) >= 3, ctx.place['check']      # the check voted
    assert outcome == ('bad_place' if bounce else 'placed')
    assert (port.env.brick(bid).state == 'ON_WALL') == (not bounce)


def test_the_brick_is_aimed_aim_gap_after_its_neighbour_and_checked_on_the_detectors_gap(arena):
    # Full trial seed 31 (session 8): placed from its neighbour's end + spot_gap, each brick landed
    # +0.02 m further on average and the rows crept 0.2 m: the aim is aim_gap after the neighbour.
    from wall_building.mission.placing import DescendPlace
    from wall_building.mission.port import PlaceSpot
    port = SimPort(arena, 'uav1', seed=3, time_limit=30.0)
    ctx = with_plan(make_context(port))
    ctx.place = {}
    it, pp = ctx.item, ctx.p.place
    assert pp.aim_gap < pp.spot_gap
    u = (math.cos(it.place_heading), math.sin(it.place_heading))
    seen = PlaceSpot((it.place[0], it.place[1], it.place[2]), it.place_heading, True, port.now())
    port.place_spot = lambda: seen
    st = DescendPlace(ctx)
    aimed, raw = st.spot(), st.spot(aim=False)
    assert raw.position == seen.position
    d = (aimed.position[0] - raw.position[0], aimed.position[1] - raw.position[1])
    assert d[0] * u[0] + d[1] * u[1] == pytest.approx(pp.aim_gap - pp.spot_gap)
    assert abs(d[1] * u[0] - d[0] * u[1]) < 1e-12             # along the channel only
    # an incomplete spot (the leftmost visible wall point) is where it was seen
    seen = PlaceSpot(seen.position, seen.heading, False, port.now())
    assert st.spot().position == seen.position


def test_a_rejected_place_detection_is_reported_with_where_it_lay(arena):
    # Full trial seed 31 (session 8): channel 1's slot 0 at the W joint was given up three times
    # on "12 too far from the plan"; the note now says where they lay.
    from wall_building.mission.placing import DescendPlace
    from wall_building.mission.port import PlaceSpot
    port = SimPort(arena, 'uav1', seed=3, time_limit=30.0)
    ctx = with_plan(make_context(port))
    ctx.place = {}
    it, pp = ctx.item, ctx.p.place
    n = (-math.sin(it.place_heading), math.cos(it.place_heading))
    off = pp.spot_lateral_gate + 0.2
    seen = PlaceSpot((it.place[0] + off * n[0], it.place[1] + off * n[1], it.place[2]), it.place_heading,
                     True, port.now())
    port.place_spot = lambda: seen
    st = DescendPlace(ctx)
    assert st.spot() is None
    text = st.rejections()
    assert '1 too far from the plan' in text
    assert '%+.2f m across' % off in text, text


def _place_with_low_drift(arena, seed, max_length=None):
    """One placing on the plant whose placing frame drifts 0.04 m/s across the channel from the
    moment the UAV is below spot_min_height in DESCEND (4 x the configured optic-flow bias sigma:
    an amplifier): (port, ctx, bid, outcome, the mean spot's move along, across it since then)."""
    port = SimPort(arena, 'uav1', seed=seed, time_limit=300.0)
    ctx = with_plan(make_context(port))
    if max_length is not None:
        ctx.p.place.spot_lateral_max_length = max_length
    airborne(port)
    assert grasping_machine(ctx).execute() == 'grasped'
    bid = held_brick(port)
    pp, it = ctx.p.place, ctx.item
    surface = it.place[2] - 0.1
    n = (-math.sin(it.place_heading), math.cos(it.place_heading))
    st = {}

    def drift_when_low(p):
        if ctx.status.path.endswith('/DESCEND'):
            if 'low' not in st and p.uav.truth.position[2] < surface + pp.spot_min_height - 0.02:
                b = p.uav.est.of_bias
                b[0].x, b[1].x = 0.04 * n[0], 0.04 * n[1]
                st['low'], st['spot0'] = p.now(), ctx.place['spot']
            if 'low' in st:
                st['spot1'] = ctx.place['spot']
        return False
    port.stop = drift_when_low
    out = placing_machine(ctx).execute()
    assert 'low' in st
    return (port, ctx, bid, out, along(it.place_heading, st['spot1'], st['spot0']),
            along(it.place_heading + 0.5 * math.pi, st['spot1'], st['spot0']))


@pytest.mark.parametrize('seed', [14, 18])
def test_the_lateral_goal_follows_the_spots_below_the_height_where_along_ones_are_ignored(arena,
                                                                                         seed):
    """1-UAV ROS trial seed 31 (session 9): the release (1.246 m above the layer) is below
    place.spot_min_height (1.35 m), where DESCEND ignored the spots; settling there took 1.5-3.5 s
    while the placing frame drifted, and the bricks were let go 0.06-0.09 m across the channel
    with the last spots used within 0.03 m.  Across the channel the spots hold down to
    spot_lateral_min_height (1.2 m) while a RED brick is carried: with the placing frame
    drifting across below spot_min_height the mean spot follows across, not along, and the brick
    lands near the axis (plant, seeds 14 / 18: 0.145 / 0.052 m across with the goal held,
    0.038 / 0.011 m now)."""
    port, ctx, bid, out, moved_along, moved_across = _place_with_low_drift(arena, seed)
    assert ctx.item.length <= ctx.p.place.spot_lateral_max_length
    assert abs(moved_along) < 1e-6 and abs(moved_across) > 0.01
    assert_placed_or_rightly_judged(port, ctx, bid, out)
    _, lat = released_at(port, ctx, bid)
    assert abs(lat) < 0.045, lat


def test_a_longer_carried_brick_uses_no_spot_below_spot_min_height(arena):
    """Full ROS trial seed 33 (session 9): carrying GREEN (0.6 m) the complete spots 1.15-1.35 m
    above the layer lay -0.07 m across (84 % beyond 0.06 m): over spot_lateral_max_length no spot
    below spot_min_height moves the goal."""
    _, ctx, _, _, moved_along, moved_across = _place_with_low_drift(arena, 14, max_length=0.2)
    assert ctx.item.length > ctx.p.place.spot_lateral_max_length
    assert moved_along == 0.0 and moved_across == 0.0
