"""Independent plan validation through ``kairos validate`` (no ROS inside)."""
from __future__ import annotations

import os
import shutil
import sys
import tempfile
from dataclasses import dataclass

from dhrta.util.process import run_child, tail

__all__ = ["ValidationResult", "validate_plan", "kairos_binary"]


def kairos_binary() -> str:
    """The ``kairos`` CLI: next to the running interpreter (the venv), else PATH."""
    here = os.path.join(os.path.dirname(os.path.abspath(sys.executable)), "kairos")
    if os.path.isfile(here) and os.access(here, os.X_OK):
        return here
    return shutil.which("kairos") or "kairos"


@dataclass
class ValidationResult:
    valid: bool
    message: str


def validate_plan(domain: str, problem: str, plan_file: str, timeout_s: float = 60.0) -> ValidationResult:
    """Check ``plan_file`` against ``domain``/``problem`` with ``kairos validate``.

    ``kairos validate`` exits 0 for a valid plan, 1 for an invalid one and 2 for
    unreadable input. A validator that times out, crashes or is missing gives
    ``valid=False`` with the reason in ``message``.
    """
    for path, what in ((domain, "domain"), (problem, "problem"), (plan_file, "plan")):
        if not os.path.isfile(path):
            return ValidationResult(False, "%s file %s does not exist" % (what, path))
    work = tempfile.mkdtemp(prefix="validate-")
    try:
        res = run_child([kairos_binary(), "validate", os.path.abspath(domain), os.path.abspath(problem),
                         os.path.abspath(plan_file)], timeout_s, work, label="validate")
    finally:
        shutil.rmtree(work, ignore_errors=True)
    if res.error:
        return ValidationResult(False, res.error)
    if res.timed_out:
        return ValidationResult(False, "validator timed out after %.1f s" % timeout_s)
    text = tail((res.stdout + "\n" + res.stderr).strip(), 20)
    if res.returncode == 0:
        return ValidationResult(True, tail(res.stdout.strip(), 3) or "plan valid")
    if res.returncode == 1:
        return ValidationResult(False, text or "plan invalid")
    return ValidationResult(False, "validator failed (exit %s): %s" % (res.returncode, text))
