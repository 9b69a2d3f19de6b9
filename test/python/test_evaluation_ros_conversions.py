"""The trial recorder's message conversions and the runner's mission-launch contract check."""
import math
import os

import pytest
from geometry_msgs.msg import Point, Point32, Polygon, Pose, Quaternion

from wall_building.arena import load_arena
from wall_building.evaluation.map_error import map_error
from wall_building.mapping.arena_map_io import map_from_dict
from wall_building.msg import ArenaMap, Body, BrickLine, MapChannel, PlanProgress, WorldState
from wall_building.trial import runner
from wall_building.trial.recorder import bricks_of, counters_of, map_dict
from wall_building.trial.session import launch_args_declared

ARENA = os.path.join(os.path.dirname(__file__), '..', '..', 'config', 'arenas', 'default.yaml')


def test_bricks_of_world_state():
    h = 0.7
    q = Quaternion(0.0, 0.0, math.sin(h / 2), math.cos(h / 2))
    m = WorldState(bodies=[
        Body(name='uav_B_01', type=Body.TYPE_BRICK_BLUE, state=Body.STATE_ATTACHED,
             pose=Pose(Point(1.0, 2.0, 3.0), q), attached_to='uav2'),
        Body(name='uav1', type=Body.TYPE_UAV, state=Body.STATE_FLYING, pose=Pose(Point(), q)),
        Body(name='uav_wall_0', type=Body.TYPE_UAV_WALL, pose=Pose(Point(), q))])
    out = bricks_of(m)
    assert len(out) == 1
    b = out[0]
    assert (b['id'], b['colour'], b['state'], b['attached_to']) == ('uav_B_01', 'BLUE', 'ATTACHED', 'uav2')
    assert b['center'] == (1.0, 2.0, 3.0) and b['heading'] == pytest.approx(h)


def test_map_dict_is_a_valid_map_file_and_scores_zero_error():
    arena = load_arena(ARENA)
    m = ArenaMap(source_uav='uav1')
    m.channels = [MapChannel(index=c.index, center=Point(c.center[0], c.center[1], 1.7),
                             heading=c.heading, length=c.length) for c in reversed(arena.channels)]
    st = arena.uav_stack
    m.uav_stack = Polygon([Point32(float(x), float(y), 0.0) for x, y in st.corners()])
    m.uav_stack_center = Point(st.center[0], st.center[1], 0.0)
    m.uav_stack_heading = st.heading
    m.lines = [BrickLine(type=1, center=Point(12.0, 21.0, 0.0), heading=0.0, length=7.0, count=24)]
    d = map_dict(m)
    assert [round(c['center'][0], 3) for c in d['uav_wall']] == \
        [round(float(c.center[0]), 3) for c in arena.channels]           # sorted by index
    assert d['uav_stack_size'] == pytest.approx([8.0, 4.0])
    assert d['brick_lines']['RED']['count'] == 24
    parsed = map_from_dict(d)                                           # the arena_map_io format
    assert len(parsed.channels) == 4
    e = map_error(d, arena)
    assert e['map_ok'] and max(e['channel_center_error_m']) < 1e-6 and e['uav_stack_center_error_m'] < 1e-6


def test_counters_of_any_message():
    m = PlanProgress(uav_name='uav2', channel=1, placed=['c1_l1_s0'], remaining=12)
    c = counters_of(m)
    assert c['uav_name'] == 'uav2' and c['channel'] == 1 and c['remaining'] == 12
    assert c['placed'] == ['c1_l1_s0'] and 'header' not in c


def _launch(tmp_path, body):
    p = tmp_path / 'mission.launch'
    p.write_text('<launch>%s</launch>' % body)
    return str(p)


def test_mission_launch_contract(tmp_path, monkeypatch):
    ok = _launch(tmp_path, '<arg name="UAV_NAME"/><arg name="state_dir" default=""/>'
                           '<arg name="uav2_waits" default="false"/><arg name="x" default="1"/>')
    assert launch_args_declared(ok) == {'UAV_NAME': False, 'state_dir': True, 'uav2_waits': True,
                                        'x': True}
    monkeypatch.setattr(runner, 'package_path', lambda: str(tmp_path / 'pkg'))
    assert runner.mission_launch() == (None, None)                     # no file: the fallback
    os.makedirs(tmp_path / 'pkg' / 'launch')
    path = str(tmp_path / 'pkg' / 'launch' / 'mission.launch')
    full = ''.join('<arg name="%s" default="x"/>' % a for a in runner.MISSION_ARGS)
    for body, problem in (
            (full, None),
            (full.replace('<arg name="state_dir" default="x"/>', ''), "(missing ['state_dir'])"),
            (full + '<arg name="needed"/>', "no default: ['needed']"),
            ('<arg name="UAV_NAME"', 'cannot parse')):
        with open(path, 'w') as f:
            f.write('<launch>%s</launch>' % body)
        got_path, got = runner.mission_launch()
        assert got_path == path
        if problem is None:
            assert got is None
        else:
            assert problem in got


def test_runner_arguments(tmp_path):
    with pytest.raises(SystemExit):
        runner.parse_args([])                                          # --seed required
    a = runner.parse_args(['--seed', '4', '--report', str(tmp_path / 'r'), '--no-cameras'])
    out, arena, source, copy, resume, walls, kept = runner.prepare(a)
    assert os.path.isfile(copy) and source == copy and resume is None and kept == []
    assert load_arena(copy).extra.get('seed') == 4                     # random arena of the seed
    args = runner.launch_args(a, copy, out, None, None, '')
    assert args['mission'] == 'false' and args['cameras'] == 'false'
    assert args['lockstep_wait_for'] == '/trial_flight' and 'image_raw' in args['bag_exclude']
    assert args['mission_gps_only'] == 'false' and not a.gps_only
    g = runner.parse_args(['--seed', '4', '--gps-only'])
    assert g.gps_only
    assert runner.launch_args(g, copy, out, 'm.launch', None, '')['mission_gps_only'] == 'true'
    assert runner.launch_args(g, copy, out, None, None, '')['mission_gps_only'] == 'false'
    with pytest.raises(runner.TrialError, match='no report.json'):
        runner.prepare(runner.parse_args(['--resume', str(tmp_path / 'nothing')]))
