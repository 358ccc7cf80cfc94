"""Parsing interface: plan text -> ActionDispatch entries (core, and the message
conversion when the generated dhrta_msgs are importable); node configs."""
import os

import pytest
from ci_deps import import_required

from dhrta.pddl import read_domain
from dhrta.rosplan.config import (ConfigError, DispatcherConfig, KnowledgeBaseConfig, PlannerInterfaceConfig,
                                  ProblemInterfaceConfig, default_data_path, namespace_tag)
from dhrta.rosplan.plan_parser import PlanError, parse_dispatches

HERE = os.path.dirname(os.path.abspath(__file__))
DOMAIN_PATH = os.path.join(HERE, "..", "..", "..", "pddl", "dhrta_auv.pddl")

PLAN = """; a plan of auv1
0.000000: (navigation auv1 start poi2) [127.333333]
137.336333: (structure_id auv1 poi2 sonar_auv1) [20.000000]
127.334333: (take_image auv1 poi2 camera_auv1) [10.000000]
"""


@pytest.fixture(scope="module")
def domain():
    return read_domain(DOMAIN_PATH)


def test_dispatches_sorted_by_time_with_domain_parameter_names(domain):
    ds = parse_dispatches(PLAN, domain, plan_id=4)
    assert [d.name for d in ds] == ["navigation", "take_image", "structure_id"]
    assert [d.action_id for d in ds] == [0, 1, 2]
    assert all(d.plan_id == 4 for d in ds)
    assert ds[0].parameters == [("auv", "auv1"), ("from", "start"), ("to", "poi2")]
    assert ds[1].parameters == [("auv", "auv1"), ("poi", "poi2"), ("camera", "camera_auv1")]
    assert ds[0].duration == pytest.approx(127.333333)
    assert ds[2].dispatch_time == pytest.approx(137.336333)


def test_ties_keep_the_planner_order(domain):
    text = "0: (navigation auv1 a b) [1]\n0: (refuel auv1 b) [60]\n"
    assert [d.name for d in parse_dispatches(text, domain)] == ["navigation", "refuel"]


def test_unknown_action_and_wrong_arity_are_errors(domain):
    with pytest.raises(PlanError, match="action 'fly' is not in domain"):
        parse_dispatches("0.0: (fly auv1 a) [1.0]\n", domain)
    with pytest.raises(PlanError, match="navigation takes 3 arguments"):
        parse_dispatches("0.0: (navigation auv1 a) [1.0]\n", domain)


def test_malformed_step_names_the_line(domain):
    with pytest.raises(PlanError, match=r"plan.txt:2:"):
        parse_dispatches("0.0: (navigation auv1 a b) [1.0]\n1.0: navigation auv1\n", domain, source="plan.txt")


def test_last_block_of_raw_planner_output(domain):
    raw = ("; Plan found\n0.0: (navigation auv1 a b) [9.0]\n; Better plan\n"
           "0.0: (navigation auv1 a c) [5.0]\n")
    ds = parse_dispatches(raw, domain, last_block=True)
    assert len(ds) == 1 and ds[0].args == ("auv1", "a", "c")


def test_messages_round_trip(domain):
    convert = import_required("dhrta.rosplan.convert_ros", "dhrta_msgs (its Python modules)")
    d = parse_dispatches(PLAN, domain)[1]
    m = convert.dispatch_to_msg(d)
    assert m.name == "take_image" and m.parameters[1].key == "poi" and m.parameters[1].value == "poi2"
    back = convert.msg_to_dispatch(m)
    assert back.parameters == d.parameters and back.action_id == d.action_id
    assert back.dispatch_time == pytest.approx(d.dispatch_time, abs=1e-4)


# -- node configurations -------------------------------------------------------------

def test_data_paths_are_per_namespace():
    assert namespace_tag("/auv1/") == "auv1"
    assert namespace_tag("/fleet/auv2") == "fleet_auv2"
    assert namespace_tag("/") == "default"
    assert default_data_path("/auv1/") != default_data_path("/auv2/")


def test_problem_interface_config_defaults(tmp_path):
    params = {"data_path": str(tmp_path / "auv1")}
    cfg = ProblemInterfaceConfig.from_params(params.get, "/auv1/")
    assert cfg.problem_path == str(tmp_path / "auv1" / "problem.pddl")
    assert cfg.problem_name == "auv1_problem"
    assert os.path.isdir(cfg.data_path)


def test_missing_or_bad_parameters_name_the_parameter(tmp_path):
    with pytest.raises(ConfigError, match="~domain_path is required"):
        KnowledgeBaseConfig.from_params({}.get)
    with pytest.raises(ConfigError, match="~domain_path: no such file"):
        KnowledgeBaseConfig.from_params({"domain_path": str(tmp_path / "none.pddl")}.get)
    base = {"domain_path": DOMAIN_PATH, "data_path": str(tmp_path)}
    with pytest.raises(ConfigError, match="~speed_factor must be > 0"):
        DispatcherConfig.from_params(dict(base, speed_factor=0.0).get, "/auv1/")
    with pytest.raises(ConfigError, match="~timeout must be a number"):
        PlannerInterfaceConfig.from_params(dict(base, timeout="soon").get, "/auv1/")
    with pytest.raises(ConfigError, match="~problem_name"):
        ProblemInterfaceConfig.from_params(dict(base, problem_name="auv 1").get, "/auv1/")


def test_dispatcher_config_every_action_has_a_deadline_by_default(tmp_path):
    from dhrta.rosplan.dispatcher import Dispatcher
    from dhrta.rosplan.plan_parser import Dispatch
    cfg = DispatcherConfig.from_params({"domain_path": DOMAIN_PATH}.get, "/auv1/")
    assert (cfg.timeout_factor, cfg.timeout_slack) == (3.0, 60.0) and cfg.speed_factor == 1.0
    # an action whose executor never answers (it died) ends the dispatch at 3 * 20 + 60 s
    now = [0.0]
    d = Dispatcher([Dispatch(0, 1, "take_image", [("v", "auv1"), ("wp", "wp1")], 20.0, 0.0)], lambda: now[0],
                   lambda a: None, timeout_factor=cfg.timeout_factor, timeout_slack=cfg.timeout_slack)
    d.start()
    now[0] = 119.0
    d.step()
    assert not d.finished
    now[0] = 120.5
    d.step()
    assert d.finished and not d.result.success and "timed out" in d.result.message
    off = DispatcherConfig.from_params({"domain_path": DOMAIN_PATH, "action_timeout_factor": 0.0}.get, "/auv1/")
    assert off.timeout_factor is None
    assert cfg.plan_topic == "parsing_interface/complete_plan"


def test_a_wait_on_another_robots_action_has_a_deadline_by_default(tmp_path):
    # auv1's plan holds an action of auv2 (a lying planner, or a fleet plan): nobody here
    # executes it, so the dispatch would wait for it for ever without the default deadline
    from dhrta.rosplan.dispatcher import ACTION_ENABLED, ACTION_SUCCEEDED_TO_GOAL_STATE, Dispatcher
    from dhrta.rosplan.plan_parser import Dispatch
    cfg = DispatcherConfig.from_params({"domain_path": DOMAIN_PATH}.get, "/auv1/")
    now = [0.0]
    plan = [Dispatch(0, 1, "take_image", [("v", "auv1"), ("wp", "wp1")], 10.0, 0.0),
            Dispatch(1, 1, "take_image", [("v", "auv2"), ("wp", "wp2")], 10.0, 0.0)]
    d = Dispatcher(plan, lambda: now[0], lambda a: None, robot_of=lambda a: a.args[0],
                   timeout_factor=cfg.timeout_factor, timeout_slack=cfg.timeout_slack)
    d.start()
    assert d.feedback(0, ACTION_ENABLED) and d.feedback(0, ACTION_SUCCEEDED_TO_GOAL_STATE)   # auv1's own
    now[0] = 91.0
    d.step()
    assert d.finished and "action 1" in d.result.message and "timed out" in d.result.message
