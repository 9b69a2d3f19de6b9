"""Team rules 5 and 6 flown by the mission's states on the ROS-free simulator (one UAV, the peers
scripted): a blocked level leg flies on to the edge of the claim; the area lock's tie."""
import math
import os

import pytest

from mission_plant import SimPort, airborne, make_context, with_plan
from wall_building.arena import load_arena
from wall_building.mission.base import MissionState
from wall_building.mission.common_states import AreaLock
from wall_building.mission.params import load_mission_params
from wall_building.mission.port import Peer

ARENA = os.path.join(os.path.dirname(__file__), '..', '..', 'config', 'arenas', 'default.yaml')


@pytest.fixture(scope='module')
def arena():
    return load_arena(ARENA)


def flying(arena, name, seed):
    port = SimPort(arena, name, seed=seed, time_limit=200.0)
    ctx = with_plan(make_context(port))
    airborne(port)
    return port, ctx


class Fly(MissionState):
    OUTCOMES = ['arrived', 'failed']

    def __init__(self, ctx, goal):
        MissionState.__init__(self, ctx)
        self.goal = goal

    def run(self):
        return self.transfer(self.goal, 0.0) or 'arrived'


def test_a_blocked_level_leg_flies_on_to_the_edge_of_the_claim_and_holds_there(arena):
    # seed 31 (ROS, 1500 s): uav1 hovered at the stack for 130 s while the claim that blocked its
    # leg was at the wall 15 m away; now it flies on and holds R + H short of the claim
    port, ctx = flying(arena, 'uav1', seed=5)
    z = ctx.transit_altitude()
    Fly(ctx, (port.odometry().position[0], port.odometry().position[1], z)).execute(None)
    start = port.odometry().position
    goal = (start[0] + 16.0, start[1], z)
    work = (start[0] + 15.0, start[1] + 1.0, 2.0)                 # a peer placing near the goal
    near = []

    def peer_works(p):
        on = p.now() < 60.0 + p.t_start
        p.peers = {'uav3': Peer('uav3', True, work, target=work, state='S12_PLACING/DESCEND')} \
            if on else {}
        if on:
            tr = p.uav.truth.position
            near.append(math.hypot(tr[0] - work[0], tr[1] - work[1]))
        return False
    port.t_start = port.now()
    port.stop = peer_works
    assert Fly(ctx, goal).execute(None) == 'arrived'
    reach = ctx.p.team.lock_radius + ctx.p.team.hold_margin
    assert min(near) > reach - 0.3                          # never inside R + H of the claim
    assert min(near) < reach + 0.5                          # it got to the edge, not the start
    assert any('flying on to' in t and 'uav3' in t for _, _, t in port.log)
    assert math.hypot(port.odometry().position[0] - goal[0],
                      port.odometry().position[1] - goal[1]) < 0.5


def test_a_held_level_leg_backs_away_from_a_claim_that_comes_within_r_plus_half_h(arena):
    # Full trial seed 1 (session 11): uav1 held its leg for uav3 aligning on its channel; uav3's
    # view point moved 0.7 m toward uav1 (3.3 m from it: inside R + H/2) and stopped short of R
    # from uav1, which did not back away (a step under 1 m from hovering was not flown): each
    # waited for the other until uav3's alignment timed out and its brick was let go.
    port, ctx = flying(arena, 'uav1', seed=5)
    z = ctx.transit_altitude()
    Fly(ctx, (port.odometry().position[0], port.odometry().position[1], z)).execute(None)
    start = port.odometry().position
    goal = (start[0] + 16.0, start[1], z)
    work = (start[0] + 12.0, start[1], 3.2)
    rules = ctx.p.team
    t0 = port.now()
    late = []

    def peer(p):
        dt = p.now() - t0
        if dt < 60.0:
            q = work if dt < 30.0 else (work[0] - 0.8, work[1], work[2])   # ALIGN moves on
            p.peers = {'uav3': Peer('uav3', True, q, target=work, state='S12_PLACING/ALIGN')}
            if dt > 45.0:
                tr = p.uav.truth.position
                late.append(math.hypot(tr[0] - q[0], tr[1] - q[1]))
        else:
            p.peers = {}
        return False
    port.stop = peer
    assert Fly(ctx, goal).execute(None) == 'arrived'
    assert late and min(late) > rules.lock_radius + 0.5 * rules.hold_margin - 0.15
    assert any('backing away' in t and 'uav3' in t for _, _, t in port.log)


def test_a_level_leg_keeps_out_of_the_area_a_peer_waits_to_work_in(arena):
    # Full trial seed 33 (session 8): uav3 waited in its grasp lock at 5 m; uav2's own lock timed
    # out and it flew level at 4 m toward a brick 1.6 m from uav3's target, uav3 took its lock when
    # uav2 was 3.2 m away (> R, so not a blocker) and descended: they collided.  A peer waiting in
    # an area lock claims its working band around its target for level legs (rule 3b).
    port, ctx = flying(arena, 'uav2', seed=5)
    z = ctx.transit_altitude()
    Fly(ctx, (port.odometry().position[0], port.odometry().position[1], z)).execute(None)
    start = port.odometry().position
    goal = (start[0] + 8.0, start[1], z)
    p3 = (goal[0] + 0.8, goal[1] + 1.4, 0.0)                   # 1.6 m from uav2's goal
    waiting, working = [], []
    t0 = port.now()

    def peer(p):
        dt = p.now() - t0
        tr = p.uav.truth.position
        d = math.hypot(tr[0] - p3[0], tr[1] - p3[1])
        if dt < 30.0:
            p.peers = {'uav3': Peer('uav3', True, (p3[0], p3[1], 5.0), target=p3,
                                    state='S10_GRASPING/AREA_LOCK')}
            waiting.append(d)
        elif dt < 50.0:
            p.peers = {'uav3': Peer('uav3', True, (p3[0], p3[1], max(1.0, 5.0 - (dt - 30.0))),
                                    target=p3, state='S10_GRASPING/ALIGN_GPS')}
            working.append(d)
        else:
            p.peers = {'uav3': Peer('uav3', True, (p3[0] + 20.0, p3[1], 5.0), target=None,
                                    state='S12_PLACING/FLY_TO_WAIT')}
        return False
    port.stop = peer
    assert Fly(ctx, goal).execute(None) == 'arrived'
    reach = ctx.p.team.lock_radius + ctx.p.team.hold_margin
    assert min(waiting) > reach - 0.3                # held at R + H while uav3 only waited
    assert min(working) > ctx.p.team.lock_radius     # and out of its column when it worked
    assert any('uav3' in t and 'level leg' in t for _, _, t in port.log)
    assert port.now() - t0 > 50.0                    # it waited for uav3, then went on
    assert math.hypot(port.odometry().position[0] - goal[0],
                      port.odometry().position[1] - goal[1]) < 0.5


def test_a_climb_held_by_a_working_peer_whose_column_it_stands_in_backs_away(arena):
    # Full trial seed 33 (session 10): uav2 had placed on channel 1 and climbed from 3.5 m to its
    # 4 m layer 2.1 m from uav3, which hovered at 5 m above its place on channel 2 (ABOVE_CHANNEL,
    # working: it claims [0, W] there) to descend.  uav2's climb waited for uav3's claim and
    # uav3's descent for uav2: 180 s each.  Rule 4c: the climb held yield_after by a working peer
    # whose column it stands in backs away R + H from it at its altitude, then goes on.
    port, ctx = flying(arena, 'uav2', seed=5)
    z = ctx.transit_altitude()
    od = port.odometry()
    Fly(ctx, (od.position[0], od.position[1], z - 0.5)).execute(None)
    here = port.odometry().position
    p3 = (here[0] + 0.4, here[1] - 2.1)
    goal = (here[0] - 10.0, here[1] + 6.0, z)
    t0 = port.now()
    rules = ctx.p.team

    def peer(p):
        tr = p.uav.truth.position
        near = math.hypot(tr[0] - p3[0], tr[1] - p3[1]) < rules.lock_radius + 0.3
        z3 = 5.0 if near or p.now() - t0 < 2.0 else 3.2      # its descent waits for uav2
        p.peers = {'uav3': Peer('uav3', True, (p3[0], p3[1], z3), target=(p3[0], p3[1], 1.9),
                                state='S12_PLACING/ABOVE_CHANNEL')}
        return False
    port.stop = peer
    assert Fly(ctx, goal).execute(None) == 'arrived'
    assert port.now() - t0 < 60.0
    assert any('yielding to uav3' in t for _, _, t in port.log)


def test_a_climb_waits_only_for_what_is_left_of_it(arena):
    # Full trial seed 1 (session 11): uav3 climbed from its place (3.2 m) to its 5 m layer; near
    # the top uav1 came to hover 0.5 m beside it on the 3 m layer (its wait position), and the
    # climb, which still counted the column from 3.2 m, held 180 s at 4.95 m.
    port, ctx = flying(arena, 'uav3', seed=5)
    z = ctx.transit_altitude()
    od = port.odometry()
    Fly(ctx, (od.position[0], od.position[1], 3.2)).execute(None)
    here = port.odometry().position
    t0 = port.now()

    def peer(p):
        if p.uav.truth.position[2] > z - 0.6:           # it has left the 3 m layer's band
            p.peers = {'uav1': Peer('uav1', True, (here[0] + 0.5, here[1], 3.0),
                                    target=(here[0] + 3.0, here[1] - 1.5, 1.8),
                                    state='S12_PLACING/AREA_LOCK')}
        return False
    port.stop = peer
    assert Fly(ctx, (here[0], here[1], z)).execute(None) == 'arrived'
    assert port.now() - t0 < 30.0


def run_lock(arena, peer_state, path, peer_for=20.0, time_limit=200.0):
    """uav2 in the AREA_LOCK state ``path`` above its target; uav1 (lower index) with a target 1 m
    away in ``peer_state`` for the first ``peer_for`` s [sim], then gone: (outcome, the time uav2
    waited, ctx, port)."""
    port = SimPort(arena, 'uav2', seed=7, time_limit=time_limit)
    ctx = with_plan(make_context(port))
    airborne(port)
    od = port.odometry()
    ctx.target = (od.position[0], od.position[1], 0.0)
    other = (od.position[0] + 1.0, od.position[1], 0.0)
    t0 = port.now()

    def peer(p):
        p.peers = {'uav1': Peer('uav1', True, (other[0] + 8.0, other[1], 3.0), target=other,
                                state=peer_state)} if p.now() - t0 < peer_for else {}
        return False
    port.stop = peer
    lock = AreaLock(ctx)
    lock.path = path
    out = lock.execute(None)
    return out, port.now() - t0, ctx, port


def lock_run(arena, peer_state):
    """The time uav2 took the lock (run_lock for 20 s of uav1)."""
    out, dt, ctx, _ = run_lock(arena, peer_state, 'S10_GRASPING/AREA_LOCK')
    assert out == 'free'
    return dt, ctx


def test_the_lock_goes_to_the_lower_index_only_when_it_waits_for_it_too(arena):
    # seed 31: uav3 waited 310 s at the stack for uav2, whose target was in the neighbouring part
    # while it flew (or was held) elsewhere
    dt, ctx = lock_run(arena, 'S10_GRASPING/FLY_TO_GRASP')
    # first come, first served, after the confirmation window (the peer must see it waiting)
    assert ctx.p.team.lock_confirm <= dt < ctx.p.team.lock_confirm + 0.5
    dt, ctx = lock_run(arena, 'S10_GRASPING/AREA_LOCK')
    assert dt >= 20.0                                       # the tie: uav1 first


@pytest.mark.parametrize('path', ['S10_GRASPING/AREA_LOCK', 'S12_PLACING/AREA_LOCK'])
def test_a_placing_waits_longer_for_its_area_than_a_grasp(arena, path):
    # Full trial seed 31 (session 8): uav1 let its BLUE brick go beside the wall after 60 s in the
    # placing's area lock (two peers held for each other); a placing waits place_lock_timeout.
    tp = load_mission_params().team
    assert tp.place_lock_timeout > tp.lock_timeout
    out, dt, ctx, port = run_lock(arena, 'S12_PLACING/DESCEND', path, peer_for=1e9,
                                  time_limit=tp.place_lock_timeout + 200.0)
    assert out == 'failed'
    want = tp.place_lock_timeout if path.startswith('S12_') else tp.lock_timeout
    assert dt > want
    assert any('area lock not obtained within %.0f s' % want in t for _, _, t in port.log)
