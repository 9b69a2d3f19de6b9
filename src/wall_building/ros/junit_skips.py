"""rostest helper: run a unittest.TestCase and write the JUnit file rostest asks for
(--gtest_output=xml:FILE), marking skipped tests <skipped> -- rosunit's own writer reports a skipped
test as passed, and scripts/test_summary.py counts <skipped> apart."""
import os
import sys
import unittest


def run_with_skips(case, argv):
    """Like rostest.rosrun, but the JUnit file marks skipped tests <skipped> (rosunit's writer
    reports a skipped test as passed, and scripts/test_summary.py counts <skipped>)."""
    import xml.etree.ElementTree as ET
    out = next((a[len('--gtest_output=xml:'):] for a in argv if a.startswith('--gtest_output=xml:')), None)
    suite = unittest.TestLoader().loadTestsFromTestCase(case)
    result = unittest.TextTestRunner(verbosity=2, stream=sys.stdout).run(suite)
    if out:
        bad = {t.id(): ('failure', tb) for t, tb in result.failures}
        bad.update({t.id(): ('error', tb) for t, tb in result.errors})
        skipped = {t.id(): why for t, why in result.skipped}
        root = ET.Element('testsuite', name=case.__name__, tests=str(result.testsRun),
                          failures=str(len(result.failures)), errors=str(len(result.errors)),
                          skipped=str(len(result.skipped)))
        for t in unittest.TestLoader().loadTestsFromTestCase(case):
            tc = ET.SubElement(root, 'testcase', classname=case.__name__,
                               name=t.id().split('.')[-1], time='0')
            if t.id() in bad:
                kind, tb = bad[t.id()]
                ET.SubElement(tc, kind, type='AssertionError').text = tb
            elif t.id() in skipped:
                ET.SubElement(tc, 'skipped', message=skipped[t.id()])
        os.makedirs(os.path.dirname(out) or '.', exist_ok=True)
        ET.ElementTree(root).write(out, encoding='utf-8', xml_declaration=True)
    return 0 if result.wasSuccessful() else 1
