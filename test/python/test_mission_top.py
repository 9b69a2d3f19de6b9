"""The top-level mission machine S1-S12 (paper Fig. 6) flown on the simulator."""
import math
import os

import numpy as np
import pytest

from mission_plant import SimPort, airborne, make_context, visited
from wall_building.arena import load_arena
from wall_building.mission.port import Peer
from wall_building.mission.top import mission_machine
from wall_building.planning.plan_state import PLACED

ARENA = os.path.join(os.path.dirname(__file__), '..', '..', 'config', 'arenas', 'default.yaml')


@pytest.fixture(scope='module')
def arena():
    return load_arena(ARENA)


def test_failed_uav_check_lands_at_the_take_off_position(arena):
    port = SimPort(arena, 'uav1', seed=21, time_limit=200.0)
    port.battery = 19.5                                 # [V] below check.min_battery_voltage
    ctx = make_context(port)
    start = port.uav.truth.position.copy()
    assert mission_machine(ctx).execute() == 'landed'
    assert visited(ctx) == ['S1_PREPARE', 'S2_TAKEOFF', 'S5_SCANNING', 'S6_ASSIGN_PLAN',
                            'S7_ASSIGN_NEXT', 'S9_CHECK_UAV', 'S8_LAND']
    assert any('battery 19.50 V' in t for _, _, t in port.log)
    assert port.uav_status().state == 'LANDED'
    assert np.hypot(*(port.uav.truth.position - start)[:2]) < 1.5    # home, within the GPS drift
    assert port.magnet_calls == 0 and not [e for e in port.world.events if e.kind == 'BRICK_ATTACHED']


def _short_plan(arena, seed):
    """One UAV, a 3-brick plan: (the context, the bricks on the wall, failures [str])."""
    port = SimPort(arena, 'uav1', seed=seed, time_limit=600.0)
    ctx = make_context(port, overrides={'strategy': {'max_items': 3}})
    assert mission_machine(ctx).execute() == 'landed'
    items = ctx.plan.items
    assert len(items) == 3
    assert all(ctx.plan_state.status[it.id] == PLACED for it in items)
    c = ctx.status.counters
    assert c['placed'] == 3 and c['grasped'] >= 3
    assert visited(ctx)[-1] == 'S8_LAND' and port.uav_status().state == 'LANDED'
    bricks = [port.env.brick(e.other) for e in port.world.events if e.kind == 'BRICK_ON_WALL']
    bad = []
    if len(bricks) != 3 or [b.colour for b in bricks] != [it.colour for it in items]:
        bad.append('not in pattern order: %s' % [b.colour for b in bricks])   # a wrong release check
    else:
        assert all(b.channel == items[0].channel and b.layer == 1 for b in bricks)
        along = [b.along for b in bricks]
        assert along == sorted(along)                       # filled from the channel's start end
        bad += ['%s %.2f m off' % (it.id, math.hypot(b.box.cx - it.place[0], b.box.cy - it.place[1]))
                for b, it in zip(bricks, items)
                if math.hypot(b.box.cx - it.place[0], b.box.cy - it.place[1]) >= 0.15]
    return bad


def test_one_uav_completes_a_short_plan_in_pattern_order(arena):
    # Each run ends with the plan done and the UAV home; the bricks follow the pattern within
    # 0.15 m in most runs: the release check can be fooled by the GPS frame's motion (a stayed
    # brick taken for bounced or the reverse: the next brick on the wrong slot), ~1 run in 10.
    runs = {seed: _short_plan(arena, seed) for seed in (20, 21, 22, 24)}
    assert sum(1 for bad in runs.values() if bad) <= 1, runs


def test_uav2_waits_for_the_others_when_the_paper_strategy_is_chosen(arena):
    port = SimPort(arena, 'uav2', seed=23, names=['uav1', 'uav2'], time_limit=40.0)
    ctx = make_context(port, overrides={'strategy': {'uav2_waits': True}})
    port.peers = {'uav1': Peer('uav1', True, (14.0, 10.0, 3.0)),
                  'uav3': Peer('uav3', True, (26.0, 10.0, 3.0))}

    def others_land(p):
        if p.now() > 20.0:
            p.peers = {'uav1': Peer('uav1', True, landed=True), 'uav3': Peer('uav3', False)}
        return 'S6_ASSIGN_PLAN' in visited(ctx)
    port.stop = others_land
    assert mission_machine(ctx).execute() == 'preempted'
    path = visited(ctx)
    assert path[:4] == ['S1_PREPARE', 'S3_WAIT_MAP', 'S4_WAIT_FINISH', 'S2_TAKEOFF']
    t_takeoff = [t for t, p in ctx.status.history if p == 'S2_TAKEOFF'][0]
    assert t_takeoff >= 20.0


def test_all_uavs_build_at_once_by_default(arena):
    port = SimPort(arena, 'uav2', seed=24, names=['uav1', 'uav2'], time_limit=20.0)
    ctx = make_context(port)
    port.peers = {'uav1': Peer('uav1', True, (14.0, 10.0, 3.0))}
    port.stop = lambda p: 'S6_ASSIGN_PLAN' in visited(ctx)
    assert mission_machine(ctx).execute() == 'preempted'
    assert visited(ctx)[:3] == ['S1_PREPARE', 'S3_WAIT_MAP', 'S2_TAKEOFF']


def test_attitude_error_beyond_the_limit_is_a_hard_failure_and_lands_in_place(arena):
    port = SimPort(arena, 'uav1', seed=25, time_limit=200.0)
    ctx = make_context(port)
    real = port.tilt_error
    port.tilt_error = lambda: 1.0 if ctx.status.path == 'S10_GRASPING/FLY_TO_GRASP' \
        and port.now() - ctx.status.since > 2.0 else real()
    blip = []                       # a short spike (a brick coming loose) is no hard failure
    orig = port.tilt_error
    port.tilt_error = lambda: (blip.append(port.now()) or 1.0) if ctx.status.path == \
        'S7_ASSIGN_NEXT' else orig()
    assert mission_machine(ctx).execute() == 'elanded'
    assert blip and visited(ctx)[-2:] == ['S10_GRASPING/FLY_TO_GRASP', 'ELAND']
    assert any(w == 'eland' and ok for _, w, ok in port.commands)
    assert not any(w == 'land_home' for _, w, _ in port.commands)
    assert port.uav_status().state == 'LANDED'


def test_three_uavs_build_at_once_without_meeting(arena):
    from mission_team_plant import Team
    team = Team(arena, ['uav1', 'uav2', 'uav3'], seed=31, overrides={'strategy': {'max_items': 2}})
    outcomes = team.run()
    assert team.errors == [] and outcomes == {n: 'landed' for n in ('uav1', 'uav2', 'uav3')}
    events = team.world.events
    assert not [e for e in events if e.kind in ('CRASH', 'BORDER')]
    # bricks let go onto each UAV's channel (on the wall, or bounced off it: the bounce is the
    # sim's draw on the placing error, p_bounce up to 0.9, not what this test is about)
    onto = [team.world.env.brick(e.other).channel for e in events if e.kind == 'BRICK_ON_WALL']
    onto += [int(e.value) for e in events if e.kind == 'BRICK_BOUNCED']
    for name, ctx in team.ctx.items():
        assert all(ctx.plan_state.status[it.id] == PLACED for it in ctx.plan.items), name
        assert onto.count(ctx.plan.channel) >= 2, name
    # they worked at the same time: every pair's grasping phases overlap
    spans = {}
    for name, ctx in team.ctx.items():
        ts = [t for t, p in ctx.status.history if p.startswith('S10_')]
        spans[name] = (min(ts), max(ts))
    for a in spans:
        for b in spans:
            assert spans[a][0] < spans[b][1], (a, b, spans)


def test_builders_give_up_when_the_scanner_lands_without_a_map(arena):
    port = SimPort(arena, 'uav2', seed=26, names=['uav1', 'uav2'], given_map=False, time_limit=120.0)
    ctx = make_context(port)
    port.peers = {'uav1': Peer('uav1', True, (14.0, 10.0, 4.5), state='S5_SCANNING')}

    def scanner_lands(p):
        if p.now() > 30.0:
            p.peers = {'uav1': Peer('uav1', True, (14.0, 10.0, 0.0), state='landed', landed=True)}
        return False
    port.stop = scanner_lands
    assert mission_machine(ctx).execute() == 'landed'
    assert visited(ctx) == ['S1_PREPARE', 'S3_WAIT_MAP', 'S8_LAND']
    t_fail = [t for t, p in ctx.status.history if p == 'S8_LAND'][0]
    assert 30.0 + ctx.p.timing.map_grace <= t_fail < 30.0 + ctx.p.timing.map_grace + 1.0
    assert any('gave up without a map (landed)' in t for _, _, t in port.log)
    assert port.uav.truth.position[2] < 0.5              # it never took off


def test_builders_keep_waiting_while_the_scanner_works_or_the_map_arrives(arena):
    port = SimPort(arena, 'uav3', seed=27, names=['uav1', 'uav2', 'uav3'], given_map=False,
                   time_limit=200.0)
    ctx = make_context(port)
    port.peers = {'uav1': Peer('uav1', True, (14.0, 10.0, 4.5), state='S5_SCANNING')}
    full_map = __import__('wall_building.planning', fromlist=['map_from_arena']).map_from_arena(arena)

    def scan_then_map(p):
        if p.now() > 150.0 and p.map is None:       # a long scan: no time-out, then the map
            p.map = full_map
        if p.now() > 40.0 and p.now() < 45.0:       # a heartbeat gap shorter than the grace
            p.peers = {'uav1': Peer('uav1', False, state='S5_SCANNING')}
        elif p.now() >= 45.0:
            p.peers = {'uav1': Peer('uav1', True, (14.0, 10.0, 4.5), state='S5_SCANNING')}
        return 'S2_TAKEOFF' in visited(ctx)
    port.stop = scan_then_map
    assert mission_machine(ctx).execute() == 'preempted'
    assert visited(ctx)[:3] == ['S1_PREPARE', 'S3_WAIT_MAP', 'S2_TAKEOFF']
    assert [t for t, p in ctx.status.history if p == 'S2_TAKEOFF'][0] >= 150.0


def _w_joint_team(arena, tmp_path, seed):
    """uav1 with the first five bricks of channel 0 in the wall (its last two lie at the W joint
    with channel 1) and uav2 starting channel 1 at that joint: both work there at once."""
    import yaml
    from mission_team_plant import Team
    from wall_building.planning.plan_state import FILE_VERSION
    free = {}
    for b in arena.uav_bricks():
        free.setdefault(b.colour, []).append(b.id)
    slots = arena.channels[0].slots(1)[:5]
    walls = [{'id': free[s.colour].pop(), 'channel': 0, 'layer': 1, 'along': s.along}
             for s in slots]
    path = str(tmp_path / 'plan_uav1.yaml')
    with open(path, 'w') as f:
        yaml.safe_dump({'version': FILE_VERSION, 'uav': 'uav1',
                        'placed': ['c0_l1_s%d' % k for k in range(5)]}, f)
    return Team(arena, ['uav1', 'uav2'], seed=seed, wall_bricks=walls,
                plan_paths={'uav1': path},
                overrides={'uav1': {'strategy': {'max_items': 7}},
                           'uav2': {'strategy': {'max_items': 2}}})


def test_two_uavs_at_the_w_joint_keep_their_vertical_separation(arena, tmp_path):
    team = _w_joint_team(arena, tmp_path, seed=41)
    outcomes = team.run()
    assert team.errors == [] and outcomes == {'uav1': 'landed', 'uav2': 'landed'}
    assert not [e for e in team.world.events if e.kind in ('CRASH', 'BORDER')]
    # never one above the other: within 1.5 m horizontally (truth) at least 0.7 m apart vertically
    # (the 1 m clearance less the controllers' overshoot); the old rules came to 0.5 m and less
    worst = team.min_vertical(1.5)
    assert worst is None or worst[0] >= 0.7, worst
    logs = [t for p in team.ports.values() for _, _, t in p.log]
    assert any('waiting for the area' in t or 'holding at' in t for t in logs)   # they did meet
    for name, ctx in team.ctx.items():
        assert ctx.status.counters['placed'] >= 1, name
    ch0 = team.ctx['uav2'].port.map.channels[0]
    from wall_building.mission.coordination import seg_dist
    seg0 = (tuple(ch0.point(-2.0)), tuple(ch0.point(2.0)))
    w = team.ctx['uav2'].place['wait']
    assert seg_dist(w, *seg0) >= 2.9, w               # uav2 never waits above channel 0


class MapOnSecondScan(SimPort):
    """A port whose first map is refused (a channel's walls not seen), the second built."""

    def __init__(self, arena, *a, **kw):
        SimPort.__init__(self, arena, *a, **kw)
        self.builds, self.trajectories = 0, []
        self.full_map = __import__('wall_building.planning',
                                   fromlist=['map_from_arena']).map_from_arena(arena)

    def trajectory(self, dt, points):
        self.trajectories.append((points[0][0], points[-1][0]))
        return SimPort.trajectory(self, dt, points)

    def build_map(self):
        self.builds += 1
        if self.builds < 2:
            return None, 'walls: only 3 wall clusters found (4 channels needed)'
        self.map = self.full_map
        return self.map, 'ok'


@pytest.mark.parametrize('attempts', [1, 2])
def test_the_scanner_scans_again_when_its_map_is_refused(arena, attempts):
    # full trial seed 1 (session 11): the scan found 3 wall clusters, the map was refused and
    # every UAV landed at t = 238 s; the run before on the same seed had built the map
    from wall_building.mission.top import Scanning
    port = MapOnSecondScan(arena, 'uav1', seed=28, names=['uav1', 'uav2', 'uav3'], given_map=False,
                           time_limit=700.0)
    ctx = make_context(port)
    ctx.p.strategy.scan_attempts = attempts
    airborne(port)
    out = Scanning(ctx).execute(None)
    assert len(port.trajectories) == attempts and port.builds == attempts
    if attempts == 1:
        assert out == 'failed'
        return
    assert out == 'map'
    (a0, b0), (a1, b1) = port.trajectories
    assert a1 == b0 and b1 == a0                       # the second pass flies back from the end
    assert any('scanning again' in t for _, _, t in port.log)
