"""The grasping sub-machine (S10, paper Fig. 16) flown on the ROS-free simulator."""
import os

import numpy as np
import pytest

from mission_plant import SimPort, airborne, make_context, visited, with_plan
from wall_building.arena import load_arena
from wall_building.mission.grasping import grasping_machine
from wall_building.mission.port import DET_OFF

ARENA = os.path.join(os.path.dirname(__file__), '..', '..', 'config', 'arenas', 'default.yaml')


@pytest.fixture(scope='module')
def arena():
    return load_arena(ARENA)


def grasp(arena, seed, setup=None):
    port = SimPort(arena, 'uav1', seed=seed, time_limit=200.0)
    ctx = with_plan(make_context(port))
    if setup:
        setup(port, ctx)
    airborne(port)
    outcome = grasping_machine(ctx).execute()
    return port, ctx, outcome


def attached(port):
    return [e for e in port.world.events if e.kind == 'BRICK_ATTACHED']


def test_successful_grasp_uses_visual_servoing_and_ends_on_gps(arena):
    port, ctx, outcome = grasp(arena, seed=1)
    assert outcome == 'grasped'
    path = visited(ctx)
    assert path == ['S10_GRASPING/' + s for s in ('FLY_TO_GRASP', 'AREA_LOCK', 'ALIGN_GPS',
                                                  'DESCEND_GPS', 'ALIGN_BRICK', 'DESCEND_MAGNET',
                                                  'ASCEND')]
    ev = attached(port)
    assert len(ev) == 1
    brick = port.env.brick(ev[0].other)
    assert brick.colour == ctx.item.colour == 'RED'
    assert ev[0].value < 0.05              # grasped within 5 cm of its centre of mass
    assert port.gripper().gripping
    assert port.uav_status().active_estimator == 'GPS'
    assert port.odometry().position[2] == pytest.approx(ctx.plan.altitude, abs=0.3)
    assert ctx.plan_state.holding and ctx.plan_state.current == ctx.item.id
    c = ctx.status.counters
    assert (c['grasps_tried'], c['grasped'], c['grasp_aborts']) == (1, 1, 0)
    # the estimator was switched to BRICK for the final approach
    assert any(w == 'estimator BRICK' and ok for _, w, ok in port.commands)
    # ... and the brick measurements stopped as the climb began, before the switch back to GPS:
    # with the brick held the detector could only lock on a neighbour (full trial seed 1,
    # session 14: the BRICK frame jumped to one, uav1 tilted 0.74 rad and elanded)
    t_att = ev[0].stamp
    off = [t for t, mode, _ in port.detector_requests if t >= t_att and mode[0] == DET_OFF]
    gps = [t for t, w, _ in port.commands if t >= t_att and w == 'estimator GPS']
    assert off and gps and off[0] <= gps[0]


def test_magnet_that_does_not_attach_is_detected_and_the_grasp_retried(arena):
    def faulty(port, ctx):
        port.magnet_failures = 1
    port, ctx, outcome = grasp(arena, seed=2, setup=faulty)
    assert outcome == 'grasped'
    path = visited(ctx)
    assert path.count('S10_GRASPING/DESCEND_MAGNET') == 2
    assert ctx.status.counters['grasp_aborts'] == 1
    aborts = [t for _, level, t in port.log if 'grasp aborted' in t]
    assert len(aborts) == 1 and 'mass dropped' in aborts[0], aborts     # Sec. 6.3
    assert len(attached(port)) == 1 and port.gripper().gripping


def test_alignment_lost_during_the_descent_ascends_and_realigns(arena):
    blinded = []

    def blind_once(port, ctx):
        def blind(p):
            if ctx.status.path.endswith('DESCEND_GPS') and not blinded:
                blinded.append(p.now())
            return bool(blinded) and p.now() - blinded[0] < 2.0
        port.blind = blind
    port, ctx, outcome = grasp(arena, seed=3, setup=blind_once)
    assert outcome == 'grasped'
    path = visited(ctx)
    i = path.index('S10_GRASPING/REALIGN')
    assert path[i + 1] == 'S10_GRASPING/ALIGN_GPS' and path.count('S10_GRASPING/REALIGN') == 1
    assert ctx.status.counters['alignment_failures'] == 1
    assert len(attached(port)) == 1


def test_two_broken_alignments_abandon_the_brick_and_ban_its_location(arena):
    def always_blind_in_descent(port, ctx):
        port.blind = lambda p: ctx.status.path.endswith('DESCEND_GPS')
    port, ctx, outcome = grasp(arena, seed=4, setup=always_blind_in_descent)
    assert outcome == 'abandoned'
    assert visited(ctx).count('S10_GRASPING/REALIGN') == 2
    assert visited(ctx)[-1] == 'S10_GRASPING/RECOVER_ABANDONED'
    assert attached(port) == [] and not port.gripper().magnet_on
    ps, t = ctx.plan_state, ctx.grasp_target
    assert ps.bans[(t.colour, t.index)] > port.now()          # banned for a while
    assert ctx.item.id in ps.deferred and ps.attempts[ctx.item.id] == 1
    assert ps.grasp_target(ctx.item, port.now()).index != t.index
    assert port.uav_status().active_estimator == 'GPS'
    assert port.odometry().position[2] == pytest.approx(ctx.plan.altitude, abs=0.3)
    assert ctx.status.counters['abandoned'] == 1


def test_no_brick_of_the_colour_in_view_fails_the_grasp(arena):
    def blind(port, ctx):
        port.blind = lambda p: True
    port, ctx, outcome = grasp(arena, seed=5, setup=blind)
    assert outcome == 'failed'
    assert 'S10_GRASPING/DESCEND_GPS' not in visited(ctx)
    assert any('no RED brick seen' in t for _, _, t in port.log)
    assert np.isfinite(ctx.plan_state.bans[(ctx.grasp_target.colour, ctx.grasp_target.index)])


def test_brick_heading_flipped_at_close_range_is_not_followed(arena):
    """The real detector's plate heading turns by pi/2 below ~0.8 m (ROS trial seed 31): the UAV
    followed it with a quarter turn, the BRICK frame rotated with it, the UAV spun and crashed.
    Now the axis seen at the search height is kept, the rotated BRICK frame is left for the GPS
    frame (no spin, no crash); the GPS frame's 0.5 m floor keeps the magnet just above the plate,
    so the grasp ends 'failed' cleanly (the brick banned) unless the GPS height error lets it
    reach."""
    tilts = []

    def flipping(port, ctx):
        port.close_heading_flip = 0.8
        inner = port.sleep

        def sleep(dt):
            inner(dt)
            tilts.append(port.tilt_error())
        port.sleep = sleep
    port, ctx, outcome = grasp(arena, seed=4, setup=flipping)
    assert outcome in ('grasped', 'failed'), port.log
    assert port.uav_status().state == 'FLYING'
    assert port.uav_status().active_estimator == 'GPS'
    assert max(t for t in tilts if t is not None) < 0.3
    assert not [e for e in port.world.events if e.kind == 'CRASH']
    # the rotated BRICK frame was noticed and left
    assert any('off the brick axis' in text for _, _, text in port.log), port.log
    if outcome == 'grasped':
        assert attached(port)[0].value < 0.1


@pytest.mark.parametrize('seed', [2, 3])
def test_a_blue_brick_is_grasped_once_and_not_dropped_on_the_stack(arena, seed):
    """The 1.2 m BLUE brick: the UAV's tilt at the attach (0.01-0.04 rad) pressed one end into
    the ground while the Hall sensors confirmed the grasp, and the simulator counted the ground's
    reaction as a peeling load: it 'dropped' the brick on the stack and grasped it again (seed 2:
    6 attaches, 5 drops; seed 3: 3 attaches, 2 drops).  Issue 7's 13 in-flight drops of the ROS
    trial seed 31 were all this.  Now: one attach, no drop, the brick carried up."""
    def blue(port, ctx):
        ctx.item = next(it for it in ctx.plan.items if it.colour == 'BLUE')
    port, ctx, outcome = grasp(arena, seed=seed, setup=blue)
    assert outcome == 'grasped'
    kinds = [e.kind for e in port.world.events]
    assert kinds.count('BRICK_ATTACHED') == 1 and 'BRICK_DROPPED' not in kinds
    assert port.env.brick(attached(port)[0].other).colour == 'BLUE' and port.gripper().gripping
    assert port.odometry().position[2] == pytest.approx(ctx.plan.altitude, abs=0.3)


def test_gps_only_ablation_never_uses_the_brick_estimator(arena):
    """grasp.brick_estimator false (run_trial --gps-only): the whole grasp is flown in the GPS
    frame on the detected brick; it may succeed or fail (the paper: 'an unfavorable probabilistic
    event'), but never switches the estimator to BRICK and ends on GPS without a crash."""
    frames = []

    def gps_only(port, ctx):
        from wall_building.mission.params import load_mission_params
        ctx.p = load_mission_params(overrides={'grasp': {'brick_estimator': False}})
        inner = port.sleep

        def sleep(dt):
            inner(dt)
            frames.append(port.odometry().frame)
        port.sleep = sleep
    port, ctx, outcome = grasp(arena, seed=1, setup=gps_only)
    assert outcome in ('grasped', 'failed'), port.log
    assert not any(w == 'estimator BRICK' for _, w, _ in port.commands)
    assert set(frames) == {'GPS'}
    assert 'S10_GRASPING/DESCEND_MAGNET' in visited(ctx)        # it did try with the magnet
    assert any('GPS-only' in text for _, _, text in port.log)
    assert not [e for e in port.world.events if e.kind == 'CRASH']
    if outcome == 'grasped':
        assert len(attached(port)) >= 1 and port.gripper().gripping


def test_brick_estimator_must_be_a_boolean():
    from wall_building.mission.params import load_mission_params
    assert load_mission_params().grasp.brick_estimator is True
    with pytest.raises(ValueError, match='grasp.brick_estimator'):
        load_mission_params(overrides={'grasp': {'brick_estimator': 'no'}})


def test_a_brick_attaching_while_the_plate_is_hidden_is_not_let_go(arena):
    """ROS trial seed 31: at the instant the magnet engaged, the BRICK frame rotated (the plate
    fills the fish-eye) and the mission aborted the descent before the gripper state (20 Hz)
    showed the Hall sensors: it switched the magnet off and let a just-attached brick go (2 of 12
    grasps).  Here the gripper state lags 0.1 s and the plate heading flips below 0.45 m above the
    brick centre (the magnet face meets the plate at 0.43 m): the abort waits for the Hall
    sensors (grasp.abort_hall_grace) and the brick is kept."""
    def late_hall(port, ctx):
        port.close_heading_flip = 0.45
        history = []
        inner_sleep, inner_gripper = port.sleep, port.gripper

        def sleep(dt):
            inner_sleep(dt)
            history.append((port.now(), inner_gripper()))

        def gripper():
            old = [g for t, g in history if t <= port.now() - 0.1 + 1e-9]
            return old[-1] if old else inner_gripper()
        port.sleep, port.gripper = sleep, gripper
    port, ctx, outcome = grasp(arena, seed=6, setup=late_hall)
    assert outcome == 'grasped', port.log
    released = [e for e in port.world.events if e.kind == 'BRICK_RELEASED']
    assert released == [], released             # no just-attached brick let go on the stack
    assert len(attached(port)) == 1 and port.gripper().gripping


def test_the_climb_out_waits_while_a_peer_hovers_above(arena):
    """Team rule 4b: a peer hovers 0.5 m beside the column at 3.5 m (the placing height, within
    the clearance of uav1's 3 m layer) while uav1 is in ASCEND; the climb holds below it until it
    has left (trial_short seed 5: uav3 climbed from the stack into uav2 above it)."""
    from wall_building.mission.port import Peer
    seen = {}

    def setup(port, ctx):
        def peer_above(p):
            if ctx.status.path == 'S10_GRASPING/ASCEND' and 'start' not in seen:
                seen['start'] = p.now()
            if 'start' in seen and p.now() - seen['start'] < 20.0:
                od = p.odometry()
                p.peers = {'uav2': Peer('uav2', True, (od.position[0] + 0.5, od.position[1], 3.5),
                                        state='S12_PLACING/FLY_TO_WAIT')}
                seen['max_z'] = max(seen.get('max_z', 0.0), p.uav.truth.position[2])
            else:
                p.peers = {}
            return False
        port.stop = peer_above
    port, ctx, outcome = grasp(arena, seed=3, setup=setup)
    assert outcome == 'grasped'
    assert seen['max_z'] < 2.5                   # held below the peer (3.5 m less the clearance)
    assert any('holding the climb' in t and 'uav2' in t for _, _, t in port.log)
    assert port.odometry().position[2] == pytest.approx(ctx.plan.altitude, abs=0.3)


def test_no_grasp_next_to_a_uav_that_came_down_at_the_stack(arena):
    # team rule 8: uav2 elanded 1.5 m before the first candidate of the colour: uav1 grasps a
    # brick at least lock_radius away from it; landed on the stack part itself: no grasp there at
    # all, the grasp fails softly without a descent (ROS trial seed 31: uav2 crashed into the
    # landed uav1)
    from wall_building.mission.port import Peer
    port = SimPort(arena, 'uav1', seed=3, time_limit=200.0)
    ctx = with_plan(make_context(port))
    cands = ctx.plan.candidates[ctx.item.colour]
    dx, dy = cands[-1][0] - cands[0][0], cands[-1][1] - cands[0][1]
    n = np.hypot(dx, dy)
    down = (cands[0][0] - 1.5 * dx / n, cands[0][1] - 1.5 * dy / n, 0.1)
    port.team = lambda: {'uav2': Peer('uav2', True, position=down, landed=True)}
    airborne(port)
    assert grasping_machine(ctx).execute() == 'grasped'
    t = ctx.grasp_target
    assert np.hypot(t.x - down[0], t.y - down[1]) >= ctx.p.team.lock_radius
    tr = port.uav.truth.position
    assert np.hypot(tr[0] - down[0], tr[1] - down[1]) >= ctx.p.team.lock_radius - 0.5

    port2 = SimPort(arena, 'uav1', seed=3, time_limit=200.0)
    ctx2 = with_plan(make_context(port2))
    on = (cands[3][0], cands[3][1], 0.1)
    port2.team = lambda: {'uav2': Peer('uav2', True, position=on, landed=True)}
    airborne(port2)
    t0 = port2.now()
    assert grasping_machine(ctx2).execute() == 'failed'
    assert any('clear of the UAV(s) landed' in t for _, _, t in port2.log)
    assert port2.uav.truth.position[2] > 1.5              # it never went down
    # ... after a hover, and counted as a failure of the brick: abandoned after max_attempts, so
    # the row goes on (full trial seed 1, session 14: 211 retries at once after uav1 elanded in
    # the stack, uav3 stuck on its BLUE for 280 s)
    assert port2.now() - t0 >= ctx2.p.grasp.no_target_wait
    ps, item = ctx2.plan_state, ctx2.item
    assert ps.attempts[item.id] == 1 and ps.current is None
    for _ in range(ps.max_attempts - 1):
        assert grasping_machine(ctx2).execute() == 'failed'
    assert ps.status[item.id] == 'abandoned' and ps.next_item() is not item


def test_the_grasp_does_not_follow_a_brick_into_the_area_of_a_working_peer(arena):
    """Team rule 6 (e): the area lock covers R around the grasp target, but the grasp follows the
    brick it sees up to search_radius from there; a peer that started working 1.5 m beyond the
    brick (its lock did not see uav1, which was still on its layer) keeps uav1 out: no brick in
    the peer's area is followed, the grasp fails softly instead of descending beside the peer."""
    from wall_building.mission.port import Peer
    seen = {}

    def setup(port, ctx):
        def peer_working(p):
            if ctx.status.path.startswith('S10_GRASPING/ALIGN_GPS') and 'start' not in seen:
                t = ctx.grasp_target
                seen['start'], seen['peer'] = p.now(), (t.x + 1.5, t.y, 1.5)
            if 'start' in seen:
                q = seen['peer']
                p.peers = {'uav2': Peer('uav2', True, q, target=(q[0], q[1], 0.0),
                                        state='S10_GRASPING/DESCEND_GPS')}
                tr = p.uav.truth.position
                seen['min_z'] = min(seen.get('min_z', 9.0), tr[2])
            return False
        port.stop = peer_working
    port, ctx, outcome = grasp(arena, seed=1, setup=setup)
    assert outcome == 'failed'
    assert 'S10_GRASPING/DESCEND_GPS' not in visited(ctx)
    assert seen['min_z'] > 1.5                   # never down beside the peer
    assert any('in the area of uav2: not followed' in t for _, _, t in port.log)
