"""tools/test_summary.py: the last line counts, and a failure says why."""
import pathlib
import subprocess
import sys

TOOL = pathlib.Path(__file__).resolve().parents[2] / "test_summary.py"


def run(tmp_path, xml):
    (tmp_path / "r.xml").write_text(xml)
    return subprocess.run([sys.executable, str(TOOL), str(tmp_path)], capture_output=True, text=True)


def test_failure_prints_its_reason_and_counts(tmp_path):
    p = run(tmp_path, '<testsuite><testcase classname="k" name="t1"><failure message="AssertionError: 3 != 4">'
                      'Traceback\n  File "x.py", line 1\nAssertionError: 3 != 4\n</failure></testcase>'
                      '<testcase classname="k" name="t2"/><testcase classname="k" name="t3"><skipped/></testcase>'
                      '</testsuite>')
    assert p.returncode == 1
    lines = p.stdout.splitlines()
    assert lines[0] == "FAILED r.xml: k.t1"
    assert "    AssertionError: 3 != 4" in lines[1:]
    assert lines[-1] == "1 passed, 1 failed, 1 skipped"


def test_empty_run_is_a_failure(tmp_path):
    p = subprocess.run([sys.executable, str(TOOL), str(tmp_path)], capture_output=True, text=True)
    assert p.returncode == 1
    assert p.stdout.splitlines()[-1] == "0 passed, 1 failed"


def test_suite_errors_outside_any_test_case_fail(tmp_path):
    # what rostest writes when the check node never ran: no test case, one error
    p = run(tmp_path, '<testsuite errors="1" failures="0" name="unittest.suite.TestSuite" tests="0">'
                      '<system-err><![CDATA[\naction_executor: m.yaml:4: mission: missing\n]]></system-err>'
                      '</testsuite>')
    assert p.returncode == 1
    assert "1 error(s) outside any test case" in p.stdout
    assert "    action_executor: m.yaml:4: mission: missing" in p.stdout
    assert p.stdout.splitlines()[-1] == "0 passed, 1 failed"
