"""One goal that makes a robot's planner fail costs only that goal: the robot
bisects its goal set, keeps and runs the goals it can plan, and only the culprit
is reallocated (never back to a robot that could not plan it) or named
unachievable.  Over the fake fleet of test_coordinator_core (no ROS)."""
import pytest

from dhrta.coordinator.config import EXIT_INCOMPLETE, EXIT_OK
from dhrta.coordinator.recovery import isolate_goals

from test_coordinator_core import ALLOCATION, FakeFleet, PlanOutcome, _setup, coordinator_for, no_plots  # noqa: F401


class PoisonFleet(FakeFleet):
    """``poison[robot]``: goals whose presence among that robot's knowledge-base
    goals makes its planner fail ("search ended without a plan"), whatever else is there."""

    def __init__(self, *a, poison=None, **kw):
        super().__init__(*a, **kw)
        self.poison = {r: set(gs) for r, gs in (poison or {}).items()}

    def plan(self, robot, planner):
        goals = {k.args()[0] for k in self.kbs[robot].goals()}
        wps = {self.mission.goal(g).waypoint: g for g in self.poison.get(robot, ())}
        if set(wps) & goals:
            self._log("plan", robot, "none")
            return PlanOutcome(False, "no plan (kairos): search ended without a plan")
        return super().plan(robot, planner)


def _dispatched_goals(fleet, robot):
    return sorted(a["args"][1] for a in fleet.plans.get(robot, []))


def test_bisection_finds_the_culprit_and_keeps_the_rest():
    calls = []

    def attempt(subset):
        calls.append(list(subset))
        return ("c" not in subset, "no plan")
    kept, culprits, tries = isolate_goals(list("abcdefgh"), attempt, "no plan")
    assert kept == list("abdefgh") and culprits == [("c", "no plan")]
    assert tries == len(calls) <= 6 and calls[-1] == kept


def test_bisection_catches_goals_that_fail_only_together_and_is_bounded():
    # any two of x, y, z together are too much for the robot: one is kept
    kept, culprits, _ = isolate_goals(["x", "y", "z", "w"], lambda s: (len({"x", "y", "z"} & set(s)) < 2, "energy"))
    assert kept == ["x", "w"] and [g for g, _ in culprits] == ["y", "z"]
    kept, culprits, tries = isolate_goals(["g%d" % i for i in range(64)], lambda s: (False, "lies"),
                                          max_tries=5)
    assert not kept and tries == 5 and len(culprits) == 64
    assert any("not isolated" in why for _, why in culprits)


def test_one_goal_that_sinks_the_first_plan_costs_only_that_goal(tmp_path):
    # g1 (take-image at pipe1) makes auv1's planner fail; auv3 can image too
    cfg, m, d, fleet = _setup(tmp_path, cls=PoisonFleet, poison={"auv1": ["g1"]})
    core = coordinator_for(cfg, m, d, fleet, emit=lambda line: None)
    assert core.run() == EXIT_OK
    tr = core.tracker
    assert {g: s.status for g, s in tr.goals.items()} == {g: "achieved" for g in tr.goals}
    assert tr.goals["g1"].robot == "auv3" and tr.goals["g1"].reallocated_from == ["auv1"]
    for g in ALLOCATION["auv1"][1:]:
        assert tr.goals[g].robot == "auv1"
    assert fleet.count("dispatch", "auv1") == 1 and not tr.robots["auv1"].lost
    assert [e["robot"] for e in tr.events if e["kind"] == "cannot-plan"] == []
    iso = [e["info"] for e in tr.events if e["kind"] == "isolated"]
    assert len(iso) == 1 and iso[0].startswith("g1: no plan")
    assert fleet.count("plan", "auv1") <= 6


def test_a_culprit_nobody_can_plan_is_named_and_the_rest_is_achieved(tmp_path):
    # g1 sinks the plans of both robots able to image: it is unachievable, named, and
    # never handed back to auv1; every other goal is achieved once
    cfg, m, d, fleet = _setup(tmp_path, cls=PoisonFleet, poison={"auv1": ["g1"], "auv3": ["g1"]})
    core = coordinator_for(cfg, m, d, fleet, emit=lambda line: None)
    assert core.run() == EXIT_INCOMPLETE
    tr = core.tracker
    assert tr.goals["g1"].status == "unachievable" and tr.goals["g1"].reallocated_from == ["auv1"]
    assert tr.goals["g1"].reason.startswith("robot auv3 could not plan it (g1: no plan")
    assert [g for g, s in tr.goals.items() if s.status != "achieved"] == ["g1"]
    # auv3 gained g1 before its first dispatch, isolated it again, and ran only g8
    assert fleet.count("dispatch", "auv3") == 1 and _dispatched_goals(fleet, "auv3") == ["bop1_e"]
    robots_of_realloc = [robots for robots, goals, init in fleet.allocations[1:]]
    assert all("auv1" not in rs for rs in robots_of_realloc)


def test_a_culprit_found_while_replanning_costs_only_that_goal(tmp_path):
    # auv2's first plan fails in execution; its replan then cannot include g5 (valve v2)
    class LatePoison(PoisonFleet):
        def plan(self, robot, planner):
            if robot == "auv2" and self.count("plan", "auv2") == 0:
                return FakeFleet.plan(self, robot, planner)
            return super().plan(robot, planner)
    cfg, m, d, fleet = _setup(tmp_path, cls=LatePoison, poison={"auv2": ["g5"]}, script={"auv2": ["fail"]})
    core = coordinator_for(cfg, m, d, fleet, emit=lambda line: None)
    assert core.run() == EXIT_OK
    tr = core.tracker
    assert tr.goals["g5"].status == "achieved" and tr.goals["g5"].robot in ("auv1", "auv3")
    assert tr.goals["g6"].robot == "auv2" and tr.goals["g7"].robot == "auv2"
    assert _dispatched_goals(fleet, "auv2") == ["rock1", "soil1"]
