"""Fleet launcher core (no ROS): vehicle names, per-AUV roslaunch argv, child
processes started, restarted and stopped (fake children instead of roslaunch)."""
import json
import os
import sys
import time

import pytest
from ci_deps import import_required
import yaml

from dhrta.system.fleet_launcher import Fleet, FleetError, child_argv, fleet_args, vehicle_names

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..")
SMALL = os.path.join(ROOT, "pddl", "missions", "small.yaml")

# a child that records its argv, then waits for SIGINT and exits 0 (as roslaunch does)
WAITER = """
import json, os, signal, sys, time
out = os.environ["FLEET_TEST_DIR"]
auv = [a for a in sys.argv[1:] if a.startswith("auv:=")][0][5:]
stop = []
signal.signal(signal.SIGINT, lambda *a: stop.append(1))
with open(os.path.join(out, auv + ".json"), "w") as f:
    json.dump(sys.argv[1:], f)
deadline = time.monotonic() + 60
while not stop and time.monotonic() < deadline:
    time.sleep(0.02)
sys.exit(0 if stop else 9)
"""


def test_vehicle_names_of_the_small_mission():
    with open(SMALL) as f:
        assert vehicle_names(yaml.safe_load(f)) == ["auv1", "auv2", "auv3"]


@pytest.mark.parametrize("data,match", [
    ([], "not a mapping"),
    ({"vehicles": []}, "vehicles: a non-empty list"),
    ({"vehicles": [{"name": "1auv"}]}, r"vehicles\[0\]\.name: a valid name"),
    ({"vehicles": [{"name": "a; rm -rf /"}]}, r"vehicles\[0\]\.name"),
    ({"vehicles": [{"name": "a"}, {"name": "a"}]}, r"vehicles\[1\]\.name: duplicate"),
])
def test_bad_vehicles(data, match):
    with pytest.raises(FleetError, match=match):
        vehicle_names(data, "m.yaml")


def test_child_argv_is_a_word_list():
    argv = child_argv(["roslaunch", "--wait"], "/l/auv.launch", "auv2",
                      {"mission": "/m y.yaml", "respawn": True, "timeout": 20, "auv": "ignored"})
    assert argv == ["roslaunch", "--wait", "/l/auv.launch", "auv:=auv2", "mission:=/m y.yaml", "respawn:=true",
                    "timeout:=20"]
    with pytest.raises(FleetError, match="not valid"):
        child_argv(["roslaunch"], "f", "a", {"bad name": 1})


def test_fleet_args_take_planner_and_timeout_from_the_mission():
    m = {"planning": {"planner": "kairos-fast", "timeout": 20}}
    assert fleet_args(m, {"planner": "", "timeout": 0, "x": 1}) == {"planner": "kairos-fast", "timeout": 20, "x": 1}
    assert fleet_args(m, {"planner": "lpg", "timeout": 5}) == {"planner": "lpg", "timeout": 5}
    assert fleet_args({}, {"planner": "", "timeout": 0}) == {}  # auv.launch's defaults


def test_auv_args_must_name_vehicles():
    with pytest.raises(FleetError, match="auv_args: auv9 not a vehicle"):
        Fleet("f", ["auv1"], {}, {"auv9": {"machine": "m"}})


def _wait_files(d, names):
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline:
        if all(os.path.exists(os.path.join(d, n + ".json")) for n in names):
            return
        time.sleep(0.02)
    raise AssertionError("children did not start: %s" % os.listdir(d))


def test_fleet_starts_one_child_per_auv_and_stops_them(tmp_path, monkeypatch):
    monkeypatch.setenv("FLEET_TEST_DIR", str(tmp_path))
    fleet = Fleet("/l/auv.launch", ["auv1", "auv2"], {"mission": "/m.yaml"},
                  {"auv2": {"machine": "m2"}}, command=[sys.executable, "-c", WAITER],
                  log_dir=str(tmp_path / "logs"))
    fleet.start()
    try:
        _wait_files(str(tmp_path), ["auv1", "auv2"])
        assert sorted(fleet.running()) == ["auv1", "auv2"]
        assert fleet.poll() == []
    finally:
        codes = fleet.stop(sigint_wait=10)
    assert codes == {"auv1": 0, "auv2": 0}  # each stopped by SIGINT, not killed
    args1 = json.load(open(tmp_path / "auv1.json"))
    args2 = json.load(open(tmp_path / "auv2.json"))
    assert args1 == ["/l/auv.launch", "auv:=auv1", "mission:=/m.yaml"]
    assert args2 == ["/l/auv.launch", "auv:=auv2", "machine:=m2", "mission:=/m.yaml"]
    assert sorted(os.listdir(tmp_path / "logs")) == ["auv1.log", "auv2.log"]
    assert fleet.running() == []


def test_a_dead_child_is_restarted_a_bounded_number_of_times(tmp_path):
    fleet = Fleet("f", ["auv1"], {}, command=[sys.executable, "-c", "import sys; sys.exit(3)"], max_restarts=2)
    fleet.start()
    events = []
    deadline = time.monotonic() + 30
    while not fleet.children[0].gave_up and time.monotonic() < deadline:
        fleet.children[0].proc.wait()
        events += fleet.poll()
    assert fleet.children[0].gave_up
    assert len(events) == 3
    assert "restart 1 of 2" in events[0] and "restart 2 of 2" in events[1]
    assert "not restarted again" in events[2]
    fleet.stop()


def test_stop_escalates_when_sigint_is_ignored(tmp_path):
    ignore = "import signal, time; signal.signal(signal.SIGINT, signal.SIG_IGN); print('up', flush=True); time.sleep(60)"
    fleet = Fleet("f", ["auv1"], {}, command=[sys.executable, "-u", "-c", ignore], log_dir=str(tmp_path))
    fleet.start()
    deadline = time.monotonic() + 30
    while "up" not in open(tmp_path / "auv1.log").read() and time.monotonic() < deadline:
        time.sleep(0.02)
    codes = fleet.stop(sigint_wait=0.3, sigterm_wait=10)
    assert codes["auv1"] is not None and codes["auv1"] < 0  # ended by a signal after SIGINT was ignored


LAUNCH = os.path.join(ROOT, "launch")


def _load_launch(path, argv):
    roslaunch_config = import_required("roslaunch.config", "roslaunch (Debian's python3-roslaunch)")
    xmlloader = import_required("roslaunch.xmlloader", "roslaunch (Debian's python3-roslaunch)")
    cfg = roslaunch_config.ROSLaunchConfig()
    xmlloader.XmlLoader().load(path, cfg, argv=argv, verbose=False)
    return cfg


def test_auv_launch_puts_six_respawning_nodes_in_the_auv_namespace():
    cfg = _load_launch(os.path.join(LAUNCH, "auv.launch"),
                       ["auv:=auv7", "mission:=/m.yaml", "domain:=/d.pddl", "data_dir:=/data", "planner:=lpg",
                        "timeout:=12"])
    names = sorted(n.namespace + n.name for n in cfg.nodes)
    assert names == ["/auv7/" + n for n in sorted(["knowledge_base", "problem_interface", "planner_interface",
                                                    "parsing_interface", "plan_dispatcher", "action_executor"])]
    assert all(n.respawn for n in cfg.nodes)
    p = cfg.params
    assert p["/auv7/planner_interface/data_path"].value == "/data/auv7"
    assert p["/auv7/planner_interface/planner"].value == "lpg"
    assert p["/auv7/planner_interface/timeout"].value == 12
    assert p["/auv7/action_executor/mission"].value == "/m.yaml"
    assert p["/auv7/action_executor/robot"].value == "auv7"
    assert p["/auv7/knowledge_base/domain_path"].value == "/d.pddl"
    cfg.assign_machines()
    assert all(n.machine.address == "localhost" for n in cfg.nodes)  # no machine: local


def test_auv_launch_runs_on_a_named_machine():
    cfg = _load_launch(os.path.join(LAUNCH, "auv.launch"),
                       ["auv:=auv1", "mission:=/m.yaml", "domain:=/d.pddl", "machine:=vehicle1",
                        "machine_address:=127.0.0.1", "env_loader:=/opt/dhrta/env.sh"])
    cfg.assign_machines()
    assert {(n.machine.name, n.machine.address, n.machine.env_loader) for n in cfg.nodes} == {
        ("vehicle1", "127.0.0.1", "/opt/dhrta/env.sh")}


def test_fleet_launcher_parameters_are_checked(tmp_path):
    from dhrta.system.fleet_launcher import FleetConfig
    launch = tmp_path / "auv.launch"
    launch.write_text("<launch/>")
    ok = {"mission": "m.yaml", "launch_file": str(launch)}
    cfg = FleetConfig.from_params(ok.get)
    assert cfg.max_restarts == 3 and cfg.vehicles == [] and cfg.mission.endswith("/m.yaml")
    assert FleetConfig.from_params({"/mission_file": "x.yaml", "launch_file": str(launch)}.get).mission.endswith("x.yaml")
    for bad, word in (({"launch_file": str(launch)}, "~mission"), ({**ok, "launch_file": "/no/such"}, "~launch_file"),
                      ({**ok, "max_restarts": "3"}, "~max_restarts"), ({**ok, "max_restarts": True}, "~max_restarts"),
                      ({**ok, "args": ["a"]}, "~args"), ({**ok, "vehicles": "auv1"}, "~vehicles"),
                      ({**ok, "log_dir": 3}, "~log_dir")):
        with pytest.raises(FleetError, match=word):
            FleetConfig.from_params(bad.get)
