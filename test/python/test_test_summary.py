"""scripts/test_summary.py: counts JUnit results and fails on failures and on zero tests."""
import importlib.util
import os

SPEC = importlib.util.spec_from_file_location(
    'test_summary', os.path.join(os.path.dirname(__file__), '..', '..', 'scripts', 'test_summary.py'))
summary = importlib.util.module_from_spec(SPEC)
SPEC.loader.exec_module(summary)


def write(path, cases):
    body = ''.join(f'<testcase name="{n}">{extra}</testcase>' for n, extra in cases)
    path.write_text(f'<?xml version="1.0"?><testsuite name="s" tests="{len(cases)}">{body}</testsuite>')


def test_all_passing_is_success(tmp_path, capsys):
    write(tmp_path / 'a.xml', [('x', ''), ('y', '')])
    assert summary.main(str(tmp_path)) == 0
    assert '2 passed, 0 failed, 0 skipped' in capsys.readouterr().out


def test_a_failure_or_error_fails(tmp_path, capsys):
    write(tmp_path / 'a.xml', [('x', ''), ('y', '<failure message="boom"/>')])
    write(tmp_path / 'sub_b.xml', [('z', '<error message="crash"/>')])
    assert summary.main(str(tmp_path)) == 1
    assert '1 passed, 2 failed' in capsys.readouterr().out


def test_zero_tests_is_a_failure(tmp_path, capsys):
    write(tmp_path / 'empty.xml', [])
    assert summary.main(str(tmp_path)) == 1
    assert 'zero tests ran' in capsys.readouterr().out


def test_skipped_only_is_a_failure(tmp_path):
    write(tmp_path / 'a.xml', [('x', '<skipped/>')])
    assert summary.main(str(tmp_path)) == 1


def test_rostest_crash_suite_without_cases_counts_as_failed(tmp_path):
    (tmp_path / 'r.xml').write_text('<testsuite name="r" tests="1" failures="0" errors="1"></testsuite>')
    assert summary.main(str(tmp_path)) == 1


def test_unreadable_file_fails(tmp_path):
    (tmp_path / 'bad.xml').write_text('<testsuite')
    assert summary.main(str(tmp_path)) == 1


def test_rostest_summary_counted_only_when_failing(tmp_path, capsys):
    write(tmp_path / 'rostest-x.xml', [('a', '')])
    write(tmp_path / 'rosunit-x.xml', [('a', '')])
    assert summary.main(str(tmp_path)) == 0
    assert '1 passed, 0 failed' in capsys.readouterr().out
    write(tmp_path / 'rostest-y.xml', [('b', '<failure message="node crashed"/>')])
    assert summary.main(str(tmp_path)) == 1
