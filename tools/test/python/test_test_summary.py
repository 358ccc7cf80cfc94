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
