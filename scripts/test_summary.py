#!/usr/bin/env python3
"""Sum up the JUnit XML files under a directory: one line per suite, then 'N passed, N failed'.

Exit 1 when a test failed or errored, or when no test ran at all (a suite of zero tests is a
defect, not a success).
"""
import glob
import os
import sys
import xml.etree.ElementTree as ET


def suites(path):
    root = ET.parse(path).getroot()
    return [root] if root.tag == 'testsuite' else list(root.iter('testsuite'))


def main(directory):
    passed = failed = skipped = 0
    for path in sorted(glob.glob(os.path.join(directory, '**', '*.xml'), recursive=True)):
        try:
            found = suites(path)
        except ET.ParseError as err:
            print(f'{os.path.relpath(path, directory)}: unreadable result file ({err})')
            failed += 1
            continue
        for s in found:
            cases = s.findall('testcase')
            n_fail = sum(1 for c in cases if c.find('failure') is not None or c.find('error') is not None)
            n_skip = sum(1 for c in cases if c.find('skipped') is not None)
            n_pass = len(cases) - n_fail - n_skip
            if not cases:   # rostest writes a suite with counters only when the test node crashed
                n_fail = int(s.get('failures', 0)) + int(s.get('errors', 0))
            if os.path.basename(path).startswith('rostest-') and not n_fail:
                # rostest's own summary of a .test file repeats the test node's rosunit-*.xml
                # cases: count it only when it reports a failure (e.g. the node crashed)
                n_pass = n_skip = 0
            passed, failed, skipped = passed + n_pass, failed + n_fail, skipped + n_skip
            print(f'  {os.path.relpath(path, directory)} [{s.get("name", "?")}]: '
                  f'{n_pass} passed, {n_fail} failed, {n_skip} skipped')
    print(f'{passed} passed, {failed} failed, {skipped} skipped')
    if passed + failed == 0:
        print('!! zero tests ran: counted as a failure')
        return 1
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else 'build/test_results'))
