"""The coordinator core (dhrta.coordinator.decentralised / centralised) over a fake
fleet: every robot's knowledge base is a real dhrta.rosplan.kb.KnowledgeBase, its
"planner" plans one goal action per goal in that knowledge base, and its
"dispatcher" executes the last plan by adding the goal atoms to it; the simulator
answers whether a vehicle is lost.  No ROS, no master."""
import dataclasses
import os
import threading

import pytest

from dhrta.coordinator.centralised import FIRST_PLAN_ID, CentralisedCoordinator
from dhrta.coordinator.client import AllocationOutcome, PlanOutcome, StackClient, StackUnavailable, VehicleLost
from dhrta.coordinator.config import EXIT_INCOMPLETE, EXIT_OK, CoordinatorConfig
from dhrta.coordinator import core as core_module
from dhrta.coordinator.decentralised import DecentralisedCoordinator as _Decentralised
from dhrta.coordinator.tracker import PREDICATE_OF_ACTION, MissionTracker
from dhrta.mission.model import load_mission
from dhrta.mission.pddl import ACTION_OF_PREDICATE, euclidean_matrix
from dhrta.pddl import read_domain, read_problem
from dhrta.planning import TimedAction
from dhrta.planning.validate import ValidationResult, Verdict
from dhrta.rosplan.kb import ADD_KNOWLEDGE, REMOVE_KNOWLEDGE, Knowledge, KnowledgeBase, Update

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
SMALL = os.path.join(ROOT, "pddl", "missions", "small.yaml")
DOMAIN = os.path.join(ROOT, "pddl", "dhrta_auv.pddl")
#: small.yaml: auv1 images/structures/valves, auv2 rock/soil/valve inspection, auv3 image/soil/valves
ALLOCATION = {"auv1": ["g1", "g2", "g3", "g4"], "auv2": ["g5", "g6", "g7"], "auv3": ["g8"]}


@pytest.fixture(autouse=True)
def no_plots(monkeypatch):
    """The report's PNGs (matplotlib) are test_report's business: seconds each here."""
    from dhrta.coordinator import report
    for name in ("plot_allocation_map", "plot_gantt", "plot_energy"):
        monkeypatch.setattr(report, name, lambda data, path: None)


def accept_plan(domain_path, problem, plan_file):
    """The fake plans are goal actions only (no navigation): VAL would reject them."""
    return ValidationResult(True, "accepted by the test", Verdict(True, "test"), Verdict(True, "test"))


def coordinator_for(*args, **kw):
    kw.setdefault("validator", accept_plan)
    return core_module.coordinator_for(*args, **kw)


def DecentralisedCoordinator(*args, **kw):
    kw.setdefault("validator", accept_plan)
    return _Decentralised(*args, **kw)


class FakeFleet(StackClient):
    """Every robot's stack, the allocator and the simulator, in memory.

    ``script[robot]``: what its successive dispatches do — ``"ok"`` (the default:
    the last plan runs to its end), ``"fail"`` (an action fails, the vehicle is
    fine), ``"lose"`` (the vehicle stops for good mid-plan)."""

    def __init__(self, mission, domain, script=None, allocation=None):
        self.mission = mission
        self.kbs = {v.name: KnowledgeBase(domain) for v in mission.vehicles}
        self.script = {r: list(s) for r, s in (script or {}).items()}
        self.allocation = allocation or ALLOCATION
        self.plans = {}            # robot -> last plan (its dispatcher's)
        self.lost = {}             # robot -> reason (the simulator's record)
        self.calls = []            # (what, robot, detail)
        self.allocations = []      # (robots, goals, initial_state) of every allocate call
        self.lock = threading.Lock()

    def _log(self, what, robot, detail=None):
        with self.lock:
            self.calls.append((what, robot, detail))

    def count(self, what, robot=None):
        return sum(1 for w, r, _ in self.calls if w == what and (robot is None or r == robot))

    def now(self):
        return 0.0

    def knowledge_base(self, robot):
        return self.kbs[robot]

    def plan(self, robot, planner):
        goals = [k.args()[0] for k in self.kbs[robot].goals() if not k.is_negative]
        atoms = [(k.attribute_name,) + k.args() for k in self.kbs[robot].goals()]
        acts = [{"start": 10.0 * i, "name": ACTION_OF_PREDICATE[a[0]], "args": [robot, a[1]], "duration": 10.0}
                for i, a in enumerate(atoms)]
        self._log("plan", robot, sorted(goals))
        self.plans[robot] = acts
        return PlanOutcome(True, "%d actions" % len(acts), acts, problem_path="problem-of-" + robot,
                           plan_path="plan-of-" + robot)

    def send_plan(self, robot, dispatches):
        self._log("send_plan", robot, dispatches)
        self.plans[robot] = [{"name": d.name, "args": list(d.args)} for d in dispatches]

    def dispatch(self, robot):
        with self.lock:
            step = self.script.get(robot, []).pop(0) if self.script.get(robot) else "ok"
        self._log("dispatch", robot, step)
        if step == "lose":
            self.lost[robot] = "thruster fault"
            return False, "action navigation failed"
        if step == "fail":
            return False, "action failed"
        kb = self.kbs[robot]
        for a in self.plans.get(robot, []):
            pred = PREDICATE_OF_ACTION.get(a["name"])
            if pred is not None:
                ok, msg = kb.update_array([_fact_update(kb, pred, a["args"][1])])
                assert ok, msg
        return True, "plan executed"

    def cancel_dispatch(self, robot):
        self._log("cancel", robot)

    def distance_matrix(self, vehicle, names, points, time_budget):
        return euclidean_matrix(self.mission, names)

    def allocate(self, mission, matrices, robots, goals, initial_state):
        self.allocations.append((list(robots), list(goals), list(initial_state)))
        if not initial_state:
            return AllocationOutcome(True, allocations={r: list(g) for r, g in self.allocation.items()})
        # a reallocation: every robot keeps its goals; each new goal to the capable robot with the fewest
        out = {s.name: list(s.goals) for s in initial_state}
        kept = {g for gs in out.values() for g in gs}
        for g in goals:
            if g in kept:
                continue
            able = [r for r in robots if mission.goal(g).type in mission.vehicle(r).capabilities]
            r = min(able, key=lambda x: (len(out[x]), x))
            out[r].append(g)
        return AllocationOutcome(True, allocations=out)

    def fail_vehicle(self, robot, reason):
        self.lost[robot] = reason

    def vehicle_lost(self, robot):
        return VehicleLost(robot, self.lost[robot]) if robot in self.lost else None

    def world_state(self):
        raise StackUnavailable("no simulator in this test")


def _fact_update(kb, pred, wp):
    return Update(ADD_KNOWLEDGE, Knowledge.fact(pred, [wp]))


def _setup(tmp_path, mission=None, cls=None, **fleet):
    m = mission or load_mission(SMALL)
    if m.failures.actions:       # a scheduled failure waits for a mission time the fake clock never reaches
        m = dataclasses.replace(m, failures=dataclasses.replace(m.failures, actions=[]))
    d = read_domain(DOMAIN)
    cfg = CoordinatorConfig.from_params({"mission": SMALL, "data_dir": str(tmp_path), "domain_path": DOMAIN}.get)
    return cfg, m, d, (cls or FakeFleet)(m, d, **fleet)


def _statuses(core):
    return {g: s.status for g, s in core.tracker.goals.items()}


def test_every_robot_plans_once_and_every_goal_is_achieved(tmp_path):
    cfg, m, d, fleet = _setup(tmp_path)
    core = coordinator_for(cfg, m, d, fleet, emit=lambda line: None)
    assert isinstance(core, _Decentralised)
    assert core.run() == EXIT_OK
    assert set(_statuses(core).values()) == {"achieved"}
    assert {r: fleet.count("plan", r) for r in ALLOCATION} == {"auv1": 1, "auv2": 1, "auv3": 1}
    # each robot's knowledge base got its own goals only
    assert sorted(k.args()[0] for k in fleet.kbs["auv3"].goals()) == ["bop1_e"]
    assert os.path.isfile(os.path.join(str(tmp_path), "report", "report.json"))


def test_a_failing_robot_replans_while_the_others_go_on(tmp_path):
    cfg, m, d, fleet = _setup(tmp_path, script={"auv1": ["fail"]})
    lines = []
    core = coordinator_for(cfg, m, d, fleet, emit=lines.append)
    assert core.run() == EXIT_OK
    assert set(_statuses(core).values()) == {"achieved"}
    assert fleet.count("plan", "auv1") == 2 and fleet.count("dispatch", "auv1") == 2
    assert fleet.count("plan", "auv2") == 1 and fleet.count("dispatch", "auv2") == 1
    assert fleet.count("plan", "auv3") == 1 and fleet.count("dispatch", "auv3") == 1
    assert core.tracker.robots["auv1"].replans == 1 and core.tracker.robots["auv2"].replans == 0
    assert not any(r.lost for r in core.tracker.robots.values())
    assert fleet.allocations and len(fleet.allocations) == 1      # an action failure reallocates nothing
    assert any("replan" in l and "auv1" in l for l in lines)


def test_a_robot_that_keeps_failing_gives_up_after_its_attempts(tmp_path):
    cfg, m, d, fleet = _setup(tmp_path, script={"auv3": ["fail"] * 10})
    cfg = dataclasses.replace(cfg, replan_attempts=2)
    core = coordinator_for(cfg, m, d, fleet, emit=lambda line: None)
    assert core.run() == EXIT_INCOMPLETE
    assert fleet.count("dispatch", "auv3") == 3                  # the plan, then 2 replans
    st = _statuses(core)
    assert st["g8"] == "failed" and all(st[g] == "achieved" for g in st if g != "g8")


def test_a_lost_vehicles_goal_is_reallocated_and_achieved_by_a_capable_robot(tmp_path):
    cfg, m, d, fleet = _setup(tmp_path, script={"auv2": ["lose"]})
    core = coordinator_for(cfg, m, d, fleet, emit=lambda line: None)
    assert core.run() == EXIT_INCOMPLETE
    tr = core.tracker
    assert tr.robots["auv2"].lost
    # g7 (soil sample) moves to auv3, the only other robot with take-soil-sample; g5 (valve
    # inspection) to the capable robot with fewest goals; g6 (rock) nobody else can do
    assert tr.goals["g7"].status == "achieved" and tr.goals["g7"].robot == "auv3"
    assert tr.goals["g7"].reallocated_from == ["auv2"]
    assert tr.goals["g5"].status == "achieved" and tr.goals["g5"].robot in ("auv1", "auv3")
    assert tr.goals["g6"].status == "unachievable" and "auv2 was lost" in tr.goals["g6"].reason
    robots, goals, init = fleet.allocations[1]
    assert sorted(robots) == ["auv1", "auv3"] and "g6" not in goals and {"g5", "g7"} <= set(goals)
    assert ("valve_inspected", "bop1_s") not in fleet.kbs["auv2"].state.facts
    assert ("soil_sampled", "soil1") in fleet.kbs["auv3"].state.facts
    # the lost robot's vehicle was never asked to do anything again
    assert fleet.count("dispatch", "auv2") == 1 and fleet.count("plan", "auv2") == 1
    assert [e["kind"] for e in tr.events].count("vehicle-lost") == 1


class TextFleet(FakeFleet):
    """auv3's first dispatch fails with a message that reads like a lost vehicle."""

    def dispatch(self, robot):
        if robot == "auv3" and self.count("dispatch", "auv3") == 0:
            self._log("dispatch", robot, "fail")
            return False, "action navigation failed: reason=vehicle failed: test"
        return super().dispatch(robot)


def test_a_failure_message_naming_a_vehicle_failure_is_not_a_lost_vehicle(tmp_path):
    # only the simulator says whether a vehicle is lost; here it is fine
    cfg, m, d, fleet = _setup(tmp_path, cls=TextFleet)
    core = coordinator_for(cfg, m, d, fleet, emit=lambda line: None)
    assert core.run() == EXIT_OK
    assert not core.tracker.robots["auv3"].lost and core.tracker.robots["auv3"].replans == 1
    assert len(fleet.allocations) == 1


def test_an_injected_vehicle_loss_goes_through_the_simulator_and_reallocates(tmp_path):
    cfg, m, d, fleet = _setup(tmp_path)
    core = coordinator_for(cfg, m, d, fleet, emit=lambda line: None)
    core.allocate()
    ok, msg = core.inject("auv3", "vehicle", "test")
    assert ok and fleet.lost == {"auv3": "test"}
    core.wait_for_threads()                   # the reallocation and the dispatch it starts
    assert core.tracker.goals["g8"].robot == "auv1" and core.tracker.goals["g8"].reallocated_from == ["auv3"]
    assert core.inject("auv3", "action", "again") == (False, "robot auv3 is lost already")
    assert core.inject("auv9", "action", "x")[0] is False


def test_resume_skips_the_goals_achieved_before_the_restart(tmp_path):
    cfg, m, d, fleet = _setup(tmp_path)
    # each robot's knowledge base as a first run left it: its problem, with what it achieved
    first = DecentralisedCoordinator(dataclasses.replace(cfg, data_dir=str(tmp_path / "first")), m, d, fleet,
                                     emit=lambda line: None)
    first.distance_matrices()
    first.allocation = dict(ALLOCATION)
    assert first.load_knowledge_bases() == ["auv1", "auv2", "auv3"]
    for r, wp, pred in (("auv1", "pipe1", "image_taken"), ("auv1", "bop1_e", "structure_identified"),
                        ("auv2", "rock1", "rock_sampled")):
        assert fleet.kbs[r].update_array([_fact_update(fleet.kbs[r], pred, wp)])[0]
    # g3 was achieved too, but the status file did not record it before the kill
    assert fleet.kbs["auv1"].update_array([_fact_update(fleet.kbs["auv1"], "valve_inspected", "bop1_n")])[0]
    # its goal status file: g1, g2 and g6 achieved, then it died
    tr = MissionTracker(m, lambda: 0.0, lambda line: None, str(tmp_path / "goal_status.json"))
    tr.set_allocation(ALLOCATION, {})
    for g, r in (("g1", "auv1"), ("g2", "auv1"), ("g6", "auv2")):
        tr.goal_achieved(g, r)

    lines = []
    core = coordinator_for(cfg, m, d, fleet, emit=lines.append)
    assert core.resume_from is not None and set(core.resume_from.achieved) == {"g1", "g2", "g6"}
    assert core.run() == EXIT_OK
    assert not fleet.allocations                                   # nothing is allocated again
    # only the open goals are in the knowledge bases, so only they are planned
    assert [det for w, r, det in fleet.calls if w == "plan" and r == "auv1"] == [["bop1_n"]]
    assert [det for w, r, det in fleet.calls if w == "plan" and r == "auv2"] == [["bop1_s", "soil1"]]
    g = core.tracker.goals
    assert g["g1"].reason == "achieved before the restart" and g["g3"].status == "achieved"
    assert set(_statuses(core).values()) == {"achieved"}
    assert any("resuming" in l and "3 goals achieved" in l for l in lines)
    # every robot with open goals had its old dispatch cancelled first
    assert {r for w, r, _ in fleet.calls if w == "cancel"} == {"auv1", "auv2", "auv3"}


class FakeFleetPlanner:
    """The central planner: every goal of the problem to the first robot of the
    problem able to do it (by the mission's capabilities), one action after another."""

    def __init__(self, mission, domain):
        self.mission, self.domain, self.problems = mission, domain, []

    def __call__(self, name):
        return self

    def solve(self, domain_path, problem_path, out_dir, timeout):
        prob = read_problem(problem_path, self.domain)
        self.problems.append(prob)
        robots = [o for o, t in prob.objects.items() if t == "auv" or self.domain.is_subtype(t, "auv")]
        acts, t = [], 0.0
        for lit in prob.goal_literals():
            pred, wp = lit[0], lit[1]
            goal = next(g for g in self.mission.goals if g.atom == (pred, wp))
            r = next(x for x in sorted(robots) if goal.type in self.mission.vehicle(x).capabilities)
            act = self.domain.action(ACTION_OF_PREDICATE[pred])
            rest = [next(o for o, ot in sorted(prob.objects.items()) if self.domain.is_subtype(ot, pt))
                    for _, pt in act.params[2:]]        # any object of the right type (a camera, ...)
            acts.append(TimedAction(t, act.name, (r, wp) + tuple(rest), 10.0))
            t += 10.0
        return _Result(acts, plan_file=os.path.join(out_dir, "plan.txt"))


@dataclasses.dataclass
class _Result:
    actions: list
    status: str = "solved"
    message: str = ""
    plan_file: str = ""

    @property
    def solved(self):
        return True


def test_centralised_plan_is_split_per_robot_and_each_part_dispatched(tmp_path):
    cfg, m, d, fleet = _setup(tmp_path, mission=load_mission(os.path.join(ROOT, "pddl", "missions",
                                                                          "small_centralised.yaml")))
    planner = FakeFleetPlanner(m, d)
    core = coordinator_for(cfg, m, d, fleet, emit=lambda line: None, planners=planner)
    assert isinstance(core, CentralisedCoordinator)
    assert core.run() == EXIT_OK
    assert len(planner.problems) == 1 and not fleet.allocations     # one fleet plan, no allocation
    sent = {r: det for w, r, det in fleet.calls if w == "send_plan"}
    # auv1 (first capable, by name) takes images, structures and valves; auv2 the samples and nothing else
    assert sorted(sent) == ["auv1", "auv2"]
    assert {x.args[0] for x in sent["auv1"]} == {"auv1"} and {x.args[0] for x in sent["auv2"]} == {"auv2"}
    assert sorted(x.name for x in sent["auv2"]) == ["rock_inspection", "soil_inspection"]
    assert sorted({x.plan_id for ds in sent.values() for x in ds}) == [FIRST_PLAN_ID + 1, FIRST_PLAN_ID + 2]
    # each knowledge base holds its part's goals, the goals are recorded as its allocation
    assert sorted(k.args()[0] for k in fleet.kbs["auv2"].goals()) == ["rock1", "soil1"]
    assert core.tracker.robots["auv2"].goals == ["g6", "g7"]
    assert fleet.count("plan") == 0                                  # no robot plans on its own
    assert set(_statuses(core).values()) == {"achieved"}


def test_centralised_failure_stops_the_fleet_and_replans_the_rest_together(tmp_path):
    cfg, m, d, fleet = _setup(tmp_path, mission=load_mission(os.path.join(ROOT, "pddl", "missions",
                                                                          "small_centralised.yaml")),
                              script={"auv2": ["lose"]})
    planner = FakeFleetPlanner(m, d)
    core = coordinator_for(cfg, m, d, fleet, emit=lambda line: None, planners=planner)
    core.run()
    tr = core.tracker
    assert tr.robots["auv2"].lost and len(planner.problems) == 2
    assert "auv2" not in planner.problems[1].objects                 # replanned without the lost robot
    assert "fleet-stop" in [e["kind"] for e in tr.events]
    assert tr.goals["g7"].status == "achieved" and tr.goals["g7"].robot == "auv3"
    assert tr.goals["g6"].status == "unachievable"


def test_a_plan_the_validators_reject_is_never_dispatched(tmp_path):
    # auv3's planner prints a plan that does not solve its problem: a planning failure
    # of auv3 (replanned, then given up), never handed to its dispatcher
    checked = []

    def judge(domain_path, problem, plan_file):
        checked.append((problem, plan_file))
        if problem == "problem-of-auv3":
            return ValidationResult(False, "VAL: goal not satisfied", Verdict(False, "goal not satisfied"),
                                    Verdict(True, "valid"))
        return accept_plan(domain_path, problem, plan_file)

    cfg, m, d, fleet = _setup(tmp_path)
    cfg = dataclasses.replace(cfg, replan_attempts=1)
    core = coordinator_for(cfg, m, d, fleet, emit=lambda line: None, validator=judge)
    assert core.run() == EXIT_OK                  # auv3's goal went to a robot that can plan it
    assert fleet.count("dispatch", "auv3") == 0
    assert core.tracker.goals["g8"].robot == "auv1" and core.tracker.goals["g8"].reallocated_from == ["auv3"]
    assert ("problem-of-auv1", "plan-of-auv1") in checked
    assert core.tracker.robots["auv3"].validation["val"] == {"valid": False, "message": "goal not satisfied"}
    assert core.tracker.robots["auv1"].validation["val"]["valid"]


def test_a_central_plan_the_validators_reject_is_never_dispatched(tmp_path):
    cfg, m, d, fleet = _setup(tmp_path, mission=load_mission(os.path.join(ROOT, "pddl", "missions",
                                                                          "small_centralised.yaml")))
    planner = FakeFleetPlanner(m, d)
    reject = lambda dp, pr, pf: ValidationResult(False, "kairos: invalid")   # noqa: E731
    core = coordinator_for(cfg, m, d, fleet, emit=lambda line: None, planners=planner, validator=reject)
    assert core.run() == EXIT_INCOMPLETE
    assert fleet.count("send_plan") == 0 and fleet.count("dispatch") == 0
    assert any(e["kind"] == "planner-failure" and "rejected by validation" in e["info"]
               for e in core.tracker.events)


class NoPlanFleet(FakeFleet):
    """``no_plan[robot]``: its planner finds no plan from that call on (0: never one)."""

    def __init__(self, *a, no_plan=None, **kw):
        super().__init__(*a, **kw)
        self.no_plan = dict(no_plan or {})

    def plan(self, robot, planner):
        if robot in self.no_plan and self.count("plan", robot) >= self.no_plan[robot]:
            self._log("plan", robot, "none")
            return PlanOutcome(False, "no plan (kairos): search ended without a plan")
        return super().plan(robot, planner)


def test_a_robot_that_cannot_plan_gives_its_goals_to_a_capable_robot(tmp_path):
    cfg, m, d, fleet = _setup(tmp_path, cls=NoPlanFleet, no_plan={"auv3": 0})
    core = coordinator_for(cfg, m, d, fleet, emit=lambda line: None)
    assert core.run() == EXIT_OK
    tr = core.tracker
    assert tr.goals["g8"].status == "achieved" and tr.goals["g8"].robot == "auv1"
    assert tr.goals["g8"].reallocated_from == ["auv3"]
    assert fleet.count("dispatch", "auv3") == 0 and not tr.robots["auv3"].lost
    assert [e["robot"] for e in tr.events if e["kind"] == "cannot-plan"] == ["auv3"]
    robots, goals, _ = fleet.allocations[1]
    assert "auv3" not in robots and "g8" in goals


def test_a_robot_that_cannot_replan_gives_its_open_goals_away(tmp_path):
    # auv2's first plan fails in execution; it cannot plan again: g5 and g7 (others can do
    # them) move, g6 (rock samples: auv2 only) is unachievable, named so
    cfg, m, d, fleet = _setup(tmp_path, cls=NoPlanFleet, no_plan={"auv2": 1}, script={"auv2": ["fail"]})
    cfg = dataclasses.replace(cfg, replan_attempts=1)
    core = coordinator_for(cfg, m, d, fleet, emit=lambda line: None)
    assert core.run() == EXIT_INCOMPLETE
    tr = core.tracker
    assert tr.goals["g7"].status == "achieved" and tr.goals["g7"].robot == "auv3"
    assert tr.goals["g5"].status == "achieved" and tr.goals["g5"].robot in ("auv1", "auv3")
    assert tr.goals["g6"].status == "unachievable" and "auv2 could not plan it" in tr.goals["g6"].reason
    assert fleet.count("dispatch", "auv2") == 1 and not tr.robots["auv2"].lost


class CutTurnFleet(FakeFleet):
    """auv1's first dispatch is cut short during a valve turn: the old state of
    valve v1 (bop1_n) is gone from its knowledge base, the new one never came."""

    def __init__(self, *a, **kw):
        super().__init__(*a, **kw)
        self.valves = {"v1": "closed", "v2": "open"}

    def dispatch(self, robot):
        if robot == "auv1" and self.count("dispatch", "auv1") == 0:
            self._log("dispatch", robot, "cut turn")
            kb = self.kbs[robot]
            gone = Update(REMOVE_KNOWLEDGE, Knowledge.fact("valve_in_state", ["bop1_n", "valve_closed"]))
            assert kb.update_array([gone])[0]
            return False, "action turn_valve failed: cancelled"
        return super().dispatch(robot)

    def world_state(self):
        return {"valves": dict(self.valves)}


def test_a_valve_turn_cut_short_gets_the_simulators_valve_state_before_replanning(tmp_path):
    cfg, m, d, fleet = _setup(tmp_path, cls=CutTurnFleet)
    core = coordinator_for(cfg, m, d, fleet, emit=lambda line: None)
    assert core.run() == EXIT_OK
    assert ("valve_in_state", "bop1_n", "valve_closed") in fleet.kbs["auv1"].state.facts
    ev = [e for e in core.tracker.events if e["kind"] == "valve-state"]
    assert len(ev) == 1 and ev[0]["robot"] == "auv1" and "v1" in ev[0]["info"]
    assert fleet.count("plan", "auv1") == 2
