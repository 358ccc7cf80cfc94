"""Warm kairos workers: in-process plans, the hard deadline, and replacement of a killed worker."""
import os
import sys

import pytest

from dhrta.planning import make_planner, validate_plan
from dhrta.planning.workers import WorkerPool

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data", "planning")
ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", ".."))
DOMAIN = os.path.join(ROOT, "pddl", "dhrta_auv.pddl")
SMALL = os.path.join(ROOT, "pddl", "examples", "small.pddl")

# a worker that says it is ready and then never answers
HANGS = (sys.executable, "-c", "import sys, time; print('{\"ready\": true}', flush=True); sys.stdin.readline(); "
                               "time.sleep(600)")


def _alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    with open("/proc/%d/stat" % pid) as f:
        return f.read().split(")")[-1].split()[0] != "Z"


def test_in_process_plan_is_valid_and_the_worker_is_reused(tmp_path):
    pool = WorkerPool(1)
    planner = make_planner("kairos-fast")
    planner.pool = pool
    try:
        first = planner.solve(DOMAIN, SMALL, str(tmp_path / "a"), 30.0)
        second = planner.solve(DOMAIN, SMALL, str(tmp_path / "b"), 30.0)
    finally:
        pool.close()
    assert first.solved and first.profile[0]["in_process"]
    assert validate_plan(DOMAIN, SMALL, first.plan_file).valid
    assert [a.name for a in first.actions] == [a.name for a in second.actions]
    assert pool.stats["calls"] == 2 and pool._started == 0  # one worker served both, then closed


def test_unsolvable_in_process_says_why(tmp_path):
    pool = WorkerPool(1)
    planner = make_planner("kairos-fast")
    planner.pool = pool
    try:
        res = planner.solve(os.path.join(DATA, "domain.pddl"), os.path.join(DATA, "p_unsolvable.pddl"),
                            str(tmp_path), 10.0)
    finally:
        pool.close()
    assert res.status == "unsolvable" and "imaged w1" in res.message


def test_worker_past_its_deadline_is_killed_and_replaced(tmp_path):
    pool = WorkerPool(1, argv=HANGS)
    try:
        pool.warm()
        assert pool._idle[0].wait_ready(None)  # started, whatever the load: only the request hangs
        hung = pool._idle[0].proc.pid
        ans = pool.solve(DOMAIN, SMALL, None, 0.3, grace_s=0.2)
        assert ans["status"] == "timeout" and "killed" in ans["message"]
        assert pool.stats["killed"] == 1
        assert not _alive(hung)
        # a fresh worker took its place
        assert len(pool._idle) == 1 and pool._idle[0].proc.pid != hung
    finally:
        pool.close()
