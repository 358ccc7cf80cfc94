"""Planner interface: spec parsing, hard deadlines, crashes, templates, kairos, plan_many."""
import json
import os
import shlex
import sys
import time

import pytest
from support import pid_alive

from dhrta.planning import planners
from dhrta.planning.plan import TimedAction, parse_plan
from dhrta.planning.planners import (CommandPlanner, KairosPlanner, LpgPlanner, Planner, PlanJob, PlanResult,
                                     PortfolioPlanner, make_planner, plan_many)
from dhrta.util.process import run_child, wait_exit
from dhrta.planning.validate import validate_plan

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data", "planning")
DOMAIN = os.path.join(DATA, "domain.pddl")
ONE = os.path.join(DATA, "p_one.pddl")
PY = shlex.quote(sys.executable)


def wait_gone(pid, seconds=5.0):
    end = time.monotonic() + seconds
    while pid_alive(pid) and time.monotonic() < end:
        time.sleep(0.05)
    return not pid_alive(pid)


@pytest.mark.parametrize("spec,cls", [("portfolio", PortfolioPlanner), ("", PortfolioPlanner),
                                      ("portfolio-full", PortfolioPlanner), ("kairos", KairosPlanner),
                                      ("kairos-fast", KairosPlanner), ("lpg", LpgPlanner),
                                      ("lpg-quality", LpgPlanner),
                                      ("optic-clp -N {domain} {problem}", CommandPlanner)])
def test_make_planner_names(spec, cls):
    planner = make_planner(spec)
    assert isinstance(planner, cls) and isinstance(planner, Planner)


def test_make_planner_kairos_fast_argv_is_goals_no_anytime_and_deterministic():
    argv = make_planner("kairos-fast").argv(DOMAIN, ONE, "/tmp/x.plan", 10.0)
    assert argv[1] == "solve"
    assert argv[argv.index("--search") + 1] == "goals" and "--no-anytime" in argv
    assert argv[argv.index("--threads") + 1] == "1" and argv[argv.index("--seed") + 1] == "0"
    assert float(argv[argv.index("--timeout") + 1]) < 10.0  # stops itself before our hard deadline
    assert "--seed" not in make_planner("kairos", seed=None).argv(DOMAIN, ONE, "/tmp/x.plan", 10.0)


def test_make_planner_unknown_name_lists_valid_ones():
    with pytest.raises(ValueError) as err:
        make_planner("fastdownward")
    msg = str(err.value)
    assert "'fastdownward'" in msg
    for name in ("portfolio", "kairos", "kairos-fast", "lpg"):
        assert name in msg


@pytest.mark.parametrize("template", ["popf {domain}", "{domain} {problem} 'unclosed", "{problem}"])
def test_bad_templates(template):
    with pytest.raises(ValueError):
        make_planner(template)


def test_timeout_kills_the_whole_process_group(tmp_path):
    pidfile = tmp_path / "grandchild.pid"
    planner = make_planner("%s %s %s {domain} {problem}" % (PY, shlex.quote(os.path.join(DATA, "fake_sleeper.py")),
                                                            shlex.quote(str(pidfile))))
    res = planner.solve(DOMAIN, ONE, str(tmp_path / "out"), 2.0)
    assert res.status == "timeout"
    assert res.actions == [] and res.plan_file is None
    assert pidfile.exists(), "the fake planner did not start its grandchild"
    grandchild = int(pidfile.read_text())
    assert wait_gone(grandchild), "grandchild %d survived the timeout" % grandchild


def test_timeout_escalates_to_sigkill(tmp_path):
    marker = tmp_path / "started"
    res = run_child([sys.executable, os.path.join(DATA, "fake_stubborn.py"), str(marker)], 1.5, str(tmp_path),
                    grace_s=0.5)
    assert res.timed_out and marker.exists()
    assert res.returncode == -9  # SIGTERM was ignored, SIGKILL ended it
    assert not pid_alive(res.pid)


def test_wait_exit_returns_the_status_or_times_out():
    """The pidfd wait behaves as ``Popen.wait``: a status once the child is gone,
    TimeoutExpired (the child left running) before that."""
    import subprocess
    done = subprocess.Popen([sys.executable, "-c", "import sys; sys.exit(3)"])
    assert wait_exit(done, 30.0) == 3 and done.returncode == 3
    assert wait_exit(done, 0.0) == 3  # already reaped: the status again
    slow = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(30)"])
    try:
        with pytest.raises(subprocess.TimeoutExpired):
            wait_exit(slow, 0.2)
        assert slow.poll() is None
    finally:
        slow.kill()
    assert wait_exit(slow, 30.0) == -9


def test_crashing_planner_reports_error_with_stderr_tail(tmp_path):
    planner = make_planner("%s %s {domain} {problem}" % (PY, shlex.quote(os.path.join(DATA, "fake_crash.py"))))
    res = planner.solve(DOMAIN, ONE, str(tmp_path), 10.0)
    assert res.status == "error"
    assert "exit 3" in res.message
    assert "fatal: planner exploded" in res.message
    assert "diagnostic line 39" in res.message
    assert "diagnostic line 5\n" not in res.message  # only the tail
    assert res.plan_file is None


def test_missing_binary_is_a_clear_error(tmp_path):
    res = make_planner("/nonexistent/planner-xyz {domain} {problem}").solve(DOMAIN, ONE, str(tmp_path), 5.0)
    assert res.status == "error"
    assert "/nonexistent/planner-xyz" in res.message and "not found" in res.message
    res = KairosPlanner(binary="/nonexistent/kairos").solve(DOMAIN, ONE, str(tmp_path), 5.0)
    assert res.status == "error" and "not found" in res.message
    res = LpgPlanner(binary="/nonexistent/lpg").solve(DOMAIN, ONE, str(tmp_path), 5.0)
    assert res.status == "error" and "not found" in res.message


def test_template_words_are_argv_not_shell(tmp_path):
    """Paths with spaces and ';' stay one argv word; nothing goes through a shell."""
    weird = tmp_path / "dir with space; touch PWNED"
    weird.mkdir()
    domain = weird / "d; rm -rf x.pddl"
    problem = weird / "p $(echo hi).pddl"
    domain.write_text(open(DOMAIN).read())
    problem.write_text(open(ONE).read())
    record = tmp_path / "argv.json"
    out = weird / "out"
    planner = make_planner("%s %s %s {domain} {problem} {plan}" % (
        PY, shlex.quote(os.path.join(DATA, "fake_plan.py")), shlex.quote(str(record))))
    res = planner.solve(str(domain), str(problem), str(out), 10.0)
    argv = json.loads(record.read_text())
    assert argv[1:] == [str(domain), str(problem), str(out / "command.plan")]
    assert not (tmp_path / "PWNED").exists() and not os.path.exists("PWNED")
    assert res.status == "solved"
    assert [a.name for a in res.actions] == ["navigate", "take-image"]
    assert res.plan_file == str(out / "plan.txt")
    assert parse_plan(open(res.plan_file).read()) == res.actions


def test_template_plan_from_stdout_takes_the_last_plan(tmp_path):
    record = tmp_path / "argv.json"
    planner = make_planner("%s %s %s {domain} {problem}" % (
        PY, shlex.quote(os.path.join(DATA, "fake_plan.py")), shlex.quote(str(record))))
    res = planner.solve(DOMAIN, ONE, str(tmp_path / "o"), 10.0)
    assert res.status == "solved"
    assert res.actions[0] == TimedAction(0.0, "navigate", ("r1", "w0", "w1"), 10.0)  # the better, later plan
    assert res.makespan == 20.0


def test_kairos_fast_solves_and_plan_validates(tmp_path):
    res = make_planner("kairos-fast").solve(DOMAIN, ONE, str(tmp_path), 20.0)
    assert res.status == "solved", res.message
    assert res.plan_file == str(tmp_path / "plan.txt")
    assert res.makespan == pytest.approx(60.0, abs=0.01)
    assert validate_plan(DOMAIN, ONE, res.plan_file).valid
    # every file the run made is inside out_dir
    assert all(os.path.dirname(os.path.join(str(tmp_path), f)) == str(tmp_path) for f in os.listdir(tmp_path))


def test_kairos_unsolvable(tmp_path):
    res = make_planner("portfolio").solve(DOMAIN, os.path.join(DATA, "p_unsolvable.pddl"), str(tmp_path), 10.0)
    assert res.status == "unsolvable"
    assert "imaged w1" in res.message
    assert not (tmp_path / "plan.txt").exists()


def test_goals_search_ignores_listed_order(tmp_path):
    """Pins what planners.py documents: Kairos' goals search visits nearest-next."""
    res = make_planner("kairos-fast").solve(DOMAIN, os.path.join(DATA, "p_order.pddl"), str(tmp_path), 20.0)
    assert res.status == "solved", res.message
    visits = [a.args[2] for a in res.actions if a.name == "navigate"]
    assert visits == ["wa", "wc", "wb"]  # listed order was wb, wa, wc


class _Fake(Planner):
    def __init__(self, name, result_makespan=None, status="solved"):
        self.name = name
        self.makespan = result_makespan
        self.status = status
        self.calls = []

    def solve(self, domain, problem, out_dir, timeout_s):
        self.calls.append(timeout_s)
        os.makedirs(out_dir, exist_ok=True)
        if self.status != "solved":
            return PlanResult(self.status, planner=self.name, message="%s failed" % self.name, time_s=0.01)
        actions = [TimedAction(0.0, "navigate", ("r1", "w0", "w1"), self.makespan)]
        path = os.path.join(out_dir, "plan.txt")
        with open(path, "w") as f:
            f.write("0: (navigate r1 w0 w1) [%f]\n" % self.makespan)
        return PlanResult("solved", actions, path, self.makespan, 0.01, self.name, "")


def test_portfolio_falls_back_when_fast_fails(tmp_path):
    fast = _Fake("fast", status="timeout")
    slow = _Fake("slow", 42.0)
    res = PortfolioPlanner(fast=fast, improvers=[slow], validate=False).solve(DOMAIN, ONE, str(tmp_path), 4.0)
    assert res.status == "solved" and res.planner == "slow" and res.makespan == 42.0
    assert slow.calls and slow.calls[0] > 1.0  # the fallback gets the rest of the budget
    assert (tmp_path / "plan.txt").exists()


def test_portfolio_stops_at_a_proof_of_unsolvability(tmp_path):
    """The incomplete fast search ends without a plan; the first fallback proves
    there is none: the next fallback does not run, and the answer is unsolvable."""
    fast = _Fake("fast", status="error")
    prover = _Fake("prover", status="unsolvable")
    never = _Fake("never", 42.0)
    res = PortfolioPlanner(fast=fast, improvers=[prover, never], validate=False).solve(DOMAIN, ONE,
                                                                                       str(tmp_path), 8.0)
    assert res.status == "unsolvable" and prover.calls and not never.calls


class _Stalls(_Fake):
    """Times out until it is given more than ``needs`` seconds (a goals search that stalls)."""
    def __init__(self, name, needs, makespan=30.0):
        super().__init__(name, makespan)
        self.needs = needs

    def solve(self, domain, problem, out_dir, timeout_s):
        if timeout_s <= self.needs:
            self.calls.append(timeout_s)
            return PlanResult("timeout", planner=self.name, message="no plan", time_s=timeout_s)
        return super().solve(domain, problem, out_dir, timeout_s)


def test_portfolio_probes_the_default_search_when_the_fast_one_stalls(tmp_path):
    """Past its short leash the fast search gives way to the probe, whose plan ends the
    run; the fast search does not start again and the improvers get no window."""
    fast, probe, improver = _Stalls("fast", needs=5.0), _Fake("probe", 40.0), _Fake("improver", 10.0)
    p = PortfolioPlanner(fast=fast, improvers=[improver], probe=probe, probe_after_s=0.5, validate=False)
    res = p.solve(DOMAIN, ONE, str(tmp_path), 20.0)
    assert res.status == "solved" and res.planner == "probe" and res.makespan == 40.0
    assert fast.calls == [0.5] and probe.calls == [0.5] and not improver.calls
    assert [c["kind"] for c in res.profile] == ["fast", "probe"]


def test_portfolio_resumes_the_fast_search_when_the_probe_finds_nothing(tmp_path):
    fast, probe = _Stalls("fast", needs=5.0), _Fake("probe", status="timeout")
    p = PortfolioPlanner(fast=fast, improvers=[], probe=probe, probe_after_s=0.5, validate=False)
    res = p.solve(DOMAIN, ONE, str(tmp_path), 20.0)
    assert res.status == "solved" and res.planner == "fast" and res.makespan == 30.0
    assert len(fast.calls) == 2 and fast.calls[0] == 0.5 and fast.calls[1] > 10.0 and probe.calls == [0.5]
    assert os.path.isdir(tmp_path / "fast.2")  # the second fast run works in a directory of its own
    # a budget too short for two leashes and a real run: the fast search alone
    fast = _Stalls("fast", needs=0.1)
    res = PortfolioPlanner(fast=fast, improvers=[], probe=_Fake("probe", 40.0), probe_after_s=0.5,
                           validate=False).solve(DOMAIN, ONE, str(tmp_path / "short"), 1.0)
    assert res.planner == "fast" and fast.calls == [1.0]


def test_portfolio_keeps_best_valid_plan(tmp_path):
    fast = _Fake("fast", 30.0)
    better = _Fake("better", 20.0)
    worse = _Fake("worse", 50.0)
    p = PortfolioPlanner(fast=fast, improvers=[worse, better], improve_factor=None, validate=False)
    res = p.solve(DOMAIN, ONE, str(tmp_path), 4.0)
    assert res.status == "solved" and res.planner == "better" and res.makespan == 20.0
    # the improvers' candidates are invalid for the real problem: validation keeps the fast one out too,
    # so with validation the least-bad unvalidated plan is returned and the message says so
    res = PortfolioPlanner(fast=_Fake("fast", 30.0), improvers=[_Fake("better", 20.0)], improve_factor=None) \
        .solve(DOMAIN, ONE, str(tmp_path / "v"), 4.0)
    assert res.status == "solved" and "no candidate passed kairos validate" in res.message


def test_portfolio_real_planners_validate(tmp_path):
    # a fast solve leaves no time worth improving with (4x a few ms): the fast plan, unchecked
    res = make_planner("portfolio").solve(DOMAIN, ONE, str(tmp_path / "p"), 10.0)
    assert res.status == "solved", res.message
    assert res.planner == "kairos-fast" and res.message == "kairos-fast: solved 60.000"
    assert validate_plan(DOMAIN, ONE, res.plan_file).valid
    # portfolio-full runs the improvers too; every candidate is validated to choose
    res = make_planner("portfolio-full").solve(DOMAIN, ONE, str(tmp_path / "f"), 4.0)
    assert res.status == "solved", res.message
    assert res.makespan == pytest.approx(60.0, abs=0.01)
    assert "kairos-fast: solved 60.000 valid" in res.message
    assert "kairos:" in res.message and "lpg-quality:" in res.message
    assert validate_plan(DOMAIN, ONE, res.plan_file).valid


def test_plan_many_separate_dirs_all_results(tmp_path):
    jobs = [PlanJob("r%d" % i, DOMAIN, ONE if i != 2 else os.path.join(DATA, "p_unsolvable.pddl"),
                    str(tmp_path / ("r%d" % i))) for i in range(4)]
    results = plan_many(jobs, make_planner("kairos-fast"), 20.0)
    assert sorted(results) == ["r0", "r1", "r2", "r3"]
    for i in (0, 1, 3):
        r = results["r%d" % i]
        assert r.status == "solved" and r.plan_file == str(tmp_path / ("r%d" % i) / "plan.txt")
        assert validate_plan(DOMAIN, ONE, r.plan_file).valid
    assert results["r2"].status == "unsolvable"


def test_plan_many_rejects_shared_out_dir(tmp_path):
    with pytest.raises(ValueError):
        plan_many([PlanJob("a", DOMAIN, ONE, str(tmp_path)), PlanJob("b", DOMAIN, ONE, str(tmp_path))],
                  make_planner("kairos-fast"), 5.0)
    assert plan_many([], make_planner("kairos-fast"), 5.0) == {}


def test_plan_many_contains_a_raising_planner(tmp_path):
    class Boom(Planner):
        name = "boom"

        def solve(self, domain, problem, out_dir, timeout_s):
            raise RuntimeError("bug")

    res = plan_many([PlanJob("a", DOMAIN, ONE, str(tmp_path / "a"))], Boom(), 1.0, workers=1)
    assert res["a"].status == "error" and "bug" in res["a"].message


def test_plan_many_timeouts_in_parallel_leave_no_grandchildren(tmp_path):
    jobs = [PlanJob("r%d" % i, DOMAIN, ONE, str(tmp_path / ("r%d" % i))) for i in range(2)]
    planner = make_planner("%s %s {plan} {domain} {problem}" % (PY, shlex.quote(os.path.join(DATA, "fake_sleeper.py"))))
    results = plan_many(jobs, planner, 1.5)
    assert {r.status for r in results.values()} == {"timeout"}
    for i in range(2):
        pid = int((tmp_path / ("r%d" % i) / "command.plan").read_text())
        assert wait_gone(pid)


def test_interrupted_caller_kills_its_child_group(tmp_path):
    """If the process driving a planner is terminated, the planner's group goes too."""
    import signal
    import subprocess

    pidfile = tmp_path / "grandchild.pid"
    src = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "src")
    code = ("import signal, sys; sys.path.insert(0, %r)\n"
            "signal.signal(signal.SIGTERM, lambda s, f: sys.exit(143))\n"
            "from dhrta.util.process import run_child\n"
            "run_child([sys.executable, %r, %r], 60.0, %r)\n" % (
                src, os.path.join(DATA, "fake_sleeper.py"), str(pidfile), str(tmp_path)))
    driver = subprocess.Popen([sys.executable, "-c", code])
    try:
        end = time.monotonic() + 20
        while not pidfile.exists() and time.monotonic() < end:
            time.sleep(0.05)
        assert pidfile.exists()
        grandchild = int(pidfile.read_text())
        driver.send_signal(signal.SIGTERM)
        assert driver.wait(timeout=20) == 143
        assert wait_gone(grandchild)
    finally:
        if driver.poll() is None:
            driver.kill()
            driver.wait()


def _write(path, text, age_s=0.0):
    with open(path, "w") as f:
        f.write(text)
    if age_s:
        t = time.time() - age_s
        os.utime(path, (t, t))
    return str(path)


def test_only_complete_numbered_plans_are_read_after_a_kill(tmp_path):
    good = "; makespan = 20.000\n0.000: (navigate r1 w0 w1) [10.000]\n10.000: (take-image r1 w1) [10.000]\n"
    better_but_cut = "; makespan = 15.000\n0.000: (navigate r1 w0 w1) [5.000]\n"  # the kill hit mid-write
    f1 = _write(tmp_path / "k.plan.1", good)
    f2 = _write(tmp_path / "k.plan.2", better_but_cut)
    files = [(1, f1), (2, f2)]
    now = time.time()
    assert planners._best_plan(files, killed=True, killed_at=now)[-1].end == 20.0
    # a file whose steps do not reach its stated makespan is never read
    assert planners._best_plan(files, killed=False, killed_at=now)[-1].end == 20.0
    # a complete last file (its steps reach its stated makespan) is read after a kill too
    f3 = _write(tmp_path / "k.plan.3", "; makespan = 12.000\n0.000: (navigate r1 w0 w1) [12.000]\n")
    assert planners._best_plan(files + [(3, f3)], killed=True, killed_at=now)[-1].end == 12.0
    # without makespan headers: a planner that stopped by itself finished its files
    n1 = _write(tmp_path / "n.1", "0.0: (navigate r1 w0 w1) [30.0]\n")
    n2 = _write(tmp_path / "n.2", "0.0: (navigate r1 w0 w1) [25.0]\n")
    assert planners._best_plan([(1, n1), (2, n2)], killed=False, killed_at=time.time())[-1].end == 25.0
    # LPG files state no makespan: the last one counts only if it was not being written at the kill
    l1 = _write(tmp_path / "l_1.SOL", "0.0: (navigate r1 w0 w1) [30.0]\n", age_s=5)
    l2 = _write(tmp_path / "l_2.SOL", "0.0: (navigate r1 w0 w1) [25.0]\n")
    assert planners._best_plan([(1, l1), (2, l2)], killed=True, killed_at=time.time())[-1].end == 30.0
    assert planners._best_plan([(1, l1)], killed=True, killed_at=time.time())[-1].end == 30.0


def test_kairos_is_reproducible_by_default(tmp_path):
    a = make_planner("kairos-fast").solve(DOMAIN, os.path.join(DATA, "p_order.pddl"), str(tmp_path / "a"), 20.0)
    b = make_planner("kairos-fast").solve(DOMAIN, os.path.join(DATA, "p_order.pddl"), str(tmp_path / "b"), 20.0)
    assert a.status == b.status == "solved"
    assert open(a.plan_file).read() == open(b.plan_file).read()


def test_kairos_own_timeout_is_status_timeout(tmp_path):
    repo = os.path.abspath(os.path.join(DATA, "..", "..", "..", "..", ".."))
    domain = os.path.join(repo, "pddl", "dhrta_auv.pddl")
    problem = os.path.join(repo, "pddl", "examples", "experiment1.pddl")
    # lama finds no plan for this 17-goal problem in seconds (measured: none in 8 s)
    res = KairosPlanner("kairos-lama", search="lama", anytime=False).solve(domain, problem, str(tmp_path), 1.0)
    assert res.status == "timeout", res.message
    assert res.plan_file is None and not (tmp_path / "plan.txt").exists()
