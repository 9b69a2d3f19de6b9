"""run_trial's restart files (trial/runner.py prepare, launch_args): the missions' plan files and
the mapper's map file live in the report folder (state_dir); --resume copies the old trial's into
the new folder and leaves the old one unchanged; a fresh trial in a reused folder never resumes."""
import json
import os
import shutil

import yaml

from wall_building.trial import runner

DEFAULT = os.path.join(os.path.dirname(__file__), '..', '..', 'config', 'arenas', 'default.yaml')


def old_trial(tmp_path):
    d = tmp_path / 'old'
    d.mkdir()
    shutil.copyfile(DEFAULT, d / 'arena.yaml')
    (d / 'report.json').write_text(json.dumps({'seed': 7}))
    (d / 'wall_bricks.yaml').write_text(yaml.safe_dump({'wall_bricks': [{'id': 'uav_R_00'}]}))
    (d / 'plan_uav2.yaml').write_text('version: 1\nuav: uav2\nplaced: [c1_l1_s0]\n')
    (d / 'arena_map_uav1.yaml').write_text('the map\n')
    return d


def test_resume_copies_plans_and_map_and_keeps_the_old_folder(tmp_path):
    old = old_trial(tmp_path)
    before = sorted(os.listdir(old))
    a = runner.parse_args(['--resume', str(old), '--report', str(tmp_path / 'new')])
    out, _arena, _src, arena_copy, resume, walls, kept = runner.prepare(a)
    assert a.seed == 7 and resume == str(old) and kept == ['uav_R_00']
    assert (tmp_path / 'new' / 'plan_uav2.yaml').read_text() == (old / 'plan_uav2.yaml').read_text()
    assert (tmp_path / 'new' / 'arena_map_uav1.yaml').read_text() == 'the map\n'
    assert sorted(os.listdir(old)) == before
    args = runner.launch_args(a, arena_copy, out, True, resume, walls)
    assert args['state_dir'] == out and args['wall_bricks'] == walls
    assert runner.launch_args(a, arena_copy, out, False, resume, walls)['state_dir'] == ''


def test_fresh_trial_in_a_reused_folder_drops_the_old_state(tmp_path):
    out = tmp_path / 'reused'
    out.mkdir()
    (out / 'plan_uav1.yaml').write_text('version: 1\nuav: uav1\nplaced: [c0_l1_s0]\n')
    (out / 'arena_map_uav1.yaml').write_text('old map\n')
    (out / 'notes.txt').write_text('mine\n')
    a = runner.parse_args(['--seed', '3', '--report', str(out)])
    runner.prepare(a)
    assert not (out / 'plan_uav1.yaml').exists() and not (out / 'arena_map_uav1.yaml').exists()
    assert (out / 'notes.txt').exists()              # files that are not the trial's stay
