"""Faults of a robot's planning with the real planner and validators (kairos, VAL),
over the fake fleet of test_coordinator_core (no ROS): each robot's problem is made
from its own knowledge base as its problem interface makes it, planned by kairos, and
checked by VAL and kairos before dispatch.  A robot whose battery is empty
(``energy 0`` in its knowledge base) cannot plan: its goals go to a capable idle
robot; a goal that sinks one robot's real plan costs only that goal."""
import dataclasses
import os

from dhrta.coordinator.config import EXIT_OK
from dhrta.planning import make_planner
from dhrta.rosplan.kb import ADD_KNOWLEDGE, Knowledge, Update
from dhrta.rosplan.problem_interface import build_problem, write_problem_file

from test_coordinator_core import FakeFleet, PlanOutcome, _setup, no_plots  # noqa: F401
from dhrta.coordinator import core as core_module


class KairosFleet(FakeFleet):
    """Every robot's planner is kairos on the problem of its knowledge base."""

    def __init__(self, *a, out=None, **kw):
        super().__init__(*a, **kw)
        self.out = out
        self.planner = make_planner("kairos-fast")

    def plan(self, robot, planner):
        kb = self.kbs[robot]
        d = os.path.join(self.out, robot, "plan%d" % self.count("plan", robot))
        problem = os.path.join(d, "problem.pddl")
        write_problem_file(build_problem(kb.domain.name, kb.state, "p_" + robot), problem)
        res = self.planner.solve(os.path.join(os.path.dirname(__file__), "..", "..", "..", "pddl",
                                              "dhrta_auv.pddl"), problem, d, 8.0)
        self._log("plan", robot, res.status)
        if not res.solved:
            return PlanOutcome(False, "no plan (kairos): %s" % (res.message or res.status))
        acts = [{"start": a.start, "name": a.name, "args": list(a.args), "duration": a.duration}
                for a in res.actions]
        self.plans[robot] = acts
        return PlanOutcome(True, "%d actions" % len(acts), acts, problem_path=problem, plan_path=res.plan_file)


def _run(tmp_path, **fleet):
    cfg, m, d, fl = _setup(tmp_path / "data", cls=KairosFleet, out=str(tmp_path / "plans"), **fleet)
    cfg = dataclasses.replace(cfg, replan_attempts=0)
    return core_module.coordinator_for(cfg, m, d, fl, emit=lambda line: None), fl


def test_a_robot_with_an_empty_battery_gives_its_goal_to_a_capable_idle_robot(tmp_path):
    core, fleet = _run(tmp_path)
    load = core.load_knowledge_bases

    def drained():        # auv3's battery is empty when its stack is loaded
        loaded = load()
        kb = fleet.kbs["auv3"]
        assert kb.update_array([Update(ADD_KNOWLEDGE, Knowledge.function("energy", ["auv3"], 0.0))])[0]
        return loaded
    core.load_knowledge_bases = drained
    assert core.run() == EXIT_OK
    tr = core.tracker
    assert tr.goals["g8"].status == "achieved" and tr.goals["g8"].robot == "auv1"
    assert tr.goals["g8"].reallocated_from == ["auv3"]
    assert fleet.count("dispatch", "auv3") == 0
    assert [e["robot"] for e in tr.events if e["kind"] == "cannot-plan"] == ["auv3"]
    assert tr.robots["auv1"].validation["val"]["valid"]          # VAL accepted what auv1 ran


def test_a_goal_beyond_a_robots_battery_costs_only_that_goal(tmp_path):
    # every way to pipe1 needs more energy than auv1's whole battery holds: the
    # real planner finds no plan for all four; bisection keeps three, g1 goes to auv3
    core, fleet = _run(tmp_path)
    load = core.load_knowledge_bases

    def low():
        loaded = load()
        kb = fleet.kbs["auv1"]
        far = Update(ADD_KNOWLEDGE, Knowledge.function("distance", ["deploy1", "pipe1"], 20000.0))
        far2 = [Update(ADD_KNOWLEDGE, Knowledge.function("distance", [w, "pipe1"], 20000.0))
                for w, _ in kb.instances("waypoint") if w != "pipe1"]
        assert kb.update_array([far] + far2)[0]
        return loaded
    core.load_knowledge_bases = low
    assert core.run() == EXIT_OK
    tr = core.tracker
    assert all(s.status == "achieved" for s in tr.goals.values()), {g: (s.status, s.reason)
                                                                    for g, s in tr.goals.items()}
    assert tr.goals["g1"].robot == "auv3" and tr.goals["g1"].reallocated_from == ["auv1"]
    assert {g for g in ("g2", "g3", "g4") if tr.goals[g].robot == "auv1"} == {"g2", "g3", "g4"}
    assert fleet.count("dispatch", "auv1") == 1
