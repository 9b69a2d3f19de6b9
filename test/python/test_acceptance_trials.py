"""scripts/bench/acceptance_trials.py: the issue-7 acceptance verdicts over per-seed reports."""
import importlib.util
import os
import sys

HERE = os.path.dirname(__file__)
sys.path.insert(0, os.path.join(HERE, '..', '..', 'scripts', 'bench'))
SPEC = importlib.util.spec_from_file_location(
    'acceptance_trials', os.path.join(HERE, '..', '..', 'scripts', 'bench', 'acceptance_trials.py'))
acc = importlib.util.module_from_spec(SPEC)
SPEC.loader.exec_module(acc)


def report(correct, layers, blue=0, collisions=0, border=0):
    return {'score': {'placed_correctly': correct, 'points': 10 * correct, 'mistakes': 0,
                      'placed_by_colour_layer': {'RED': {'1': correct - blue, '2': 0},
                                                 'BLUE': {'1': blue, '2': 0}}},
            'bricks': {'placed': correct + 1, 'grasped': correct + 2, 'grasp_attempts': correct + 3,
                       'dropped': 1, 'bounced': 0},
            'events': {'collisions': collisions, 'border': border, 'crashes': 0},
            'layers_reached': {'0': layers, '1': 1, '2': 0, '3': 0},
            'map_source': 'scan'}


def test_summarise_reads_the_report_fields():
    r = acc.summarise(report(7, 2, blue=2))
    assert (r['placed_correctly'], r['placed'], r['grasped'], r['grasp_attempts']) == (7, 8, 9, 10)
    assert r['both_layers'] and r['blue_placed'] == 2 and r['collisions'] == 0


def test_all_criteria_met():
    rows = [acc.summarise(report(n, 2 if n == 25 else 1, blue=1)) for n in (20, 21, 25, 19, 30)]
    med, out = acc.verdicts(rows)
    assert med == 21
    assert all(ok for ok, _ in out.values()), out


def test_each_criterion_can_fail():
    rows = [acc.summarise(report(n, 1)) for n in (20, 21, 25)]
    rows.append(acc.summarise(report(22, 1, collisions=1, border=2)))
    rows.append(None)                       # a seed without a report counts as 0 bricks
    med, out = acc.verdicts(rows)
    assert med == 21                        # 0, 20, 21, 22, 25
    assert out['median'][0]
    assert not out['both_layers'][0] and not out['blue'][0]
    assert not out['collisions'][0] and not out['border'][0]
    med, out = acc.verdicts([None, None, acc.summarise(report(30, 2, blue=1))])
    assert med == 0 and not out['median'][0]


def test_no_report_at_all_fails_safety_checks():
    _, out = acc.verdicts([None])
    assert not out['collisions'][0] and not out['border'][0]
