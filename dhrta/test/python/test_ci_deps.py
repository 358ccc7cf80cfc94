"""ci_deps: a missing dependency skips a test on a developer's machine and fails it under CI."""
import subprocess
import sys
import os

HERE = os.path.dirname(os.path.abspath(__file__))
PROBE = '''
from ci_deps import required, import_required

@required(False, "the flux capacitor")
def test_needs_it():
    pass

def test_imports_it():
    import_required("no_such_module_here", "no_such_module_here")

@required(True, "a thing we have")
def test_has_it():
    pass
'''


def _run(tmp_path, ci):
    (tmp_path / "test_probe.py").write_text(PROBE)
    env = dict(os.environ, PYTHONPATH=HERE + os.pathsep + os.environ.get("PYTHONPATH", ""))
    env.pop("CI", None)
    if ci:
        env["CI"] = "true"
    r = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-rA", str(tmp_path)],
                       capture_output=True, text=True, env=env, cwd=str(tmp_path), timeout=120)
    return r.stdout


def test_missing_dependency_skips_outside_ci(tmp_path):
    out = _run(tmp_path, ci=False)
    assert "1 passed, 2 skipped" in out


def test_missing_dependency_fails_under_ci(tmp_path):
    out = _run(tmp_path, ci=True)
    assert "2 failed, 1 passed" in out and "CI: the flux capacitor is missing" in out
