"""The fleet's launch file (no ROS): vehicle names, one auv.launch include per AUV
with its args, bad input refused with exit 2 naming it; auv.launch itself."""
import io
import os
import re
import xml.etree.ElementTree as ET

import pytest
from ci_deps import import_required
import yaml

from dhrta.system.fleet_launcher import FleetError, fleet_args, fleet_launch_xml, vehicle_names
from dhrta.system.fleet_launcher import main as fleet_main

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..")
SMALL = os.path.join(ROOT, "pddl", "missions", "small.yaml")
LAUNCH = os.path.join(ROOT, "launch")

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


def test_fleet_args_take_planner_and_timeout_from_the_mission():
    m = {"planning": {"planner": "kairos-fast", "timeout": 20}}
    assert fleet_args(m, {"planner": "", "timeout": 0, "x": 1}) == {"planner": "kairos-fast", "timeout": 20, "x": 1}
    assert fleet_args(m, {"planner": "", "timeout": "0"}) == {"planner": "kairos-fast", "timeout": 20}
    assert fleet_args(m, {"planner": "lpg", "timeout": 5}) == {"planner": "lpg", "timeout": 5}
    assert fleet_args({}, {"planner": "", "timeout": 0}) == {}  # auv.launch's defaults


def test_fleet_launch_xml_is_one_include_per_auv():
    text = fleet_launch_xml("/l/auv.launch", ["auv1", "auv2"], {"mission": "/m y.yaml", "respawn": True, "timeout": 20},
                            {"auv2": {"machine": "m2"}})
    root = ET.fromstring(text)
    incs = root.findall("include")
    assert [i.get("file") for i in incs] == ["/l/auv.launch"] * 2
    args = [[(a.get("name"), a.get("value")) for a in i.findall("arg")] for i in incs]
    assert args[0] == [("auv", "auv1"), ("mission", "/m y.yaml"), ("respawn", "true"), ("timeout", "20")]
    assert args[1] == [("auv", "auv2"), ("machine", "m2"), ("mission", "/m y.yaml"), ("respawn", "true"),
                       ("timeout", "20")]
    with pytest.raises(FleetError, match="not valid"):
        fleet_launch_xml("f", ["a"], {"bad name": 1})
    with pytest.raises(FleetError, match="'colour': f has no such arg"):
        fleet_launch_xml("f", ["a"], {"colour": 1}, declared=["auv", "mission"])


def test_auv_args_must_name_vehicles():
    with pytest.raises(FleetError, match="auv_args: auv9 not a vehicle"):
        fleet_launch_xml("f", ["auv1"], {}, {"auv9": {"machine": "m"}})
    with pytest.raises(FleetError, match="auv_args.auv1 must be a mapping"):
        fleet_launch_xml("f", ["auv1"], {}, {"auv1": "m"})


def test_fleet_launch_writes_the_file_and_prints_the_vehicles(tmp_path):
    out = io.StringIO()
    code = fleet_main(["--mission", SMALL, "--auv-launch", os.path.join(LAUNCH, "auv.launch"), "--out",
                       str(tmp_path / "l"), "--vehicles", "auv3,auv1", "--auv-args", "{auv3: {machine: pc3}}",
                       "planner:=", "timeout:=0", "respawn:=true"], stdout=out)
    assert code == 0 and out.getvalue() == "[auv1, auv3]\n"
    root = ET.parse(str(tmp_path / "l" / "fleet.launch")).getroot()
    got = [{a.get("name"): a.get("value") for a in i.findall("arg")} for i in root.findall("include")]
    assert [g["auv"] for g in got] == ["auv1", "auv3"]
    assert got[1]["machine"] == "pc3" and "machine" not in got[0]
    assert all(g["planner"] == "kairos-fast" and g["mission"] == os.path.abspath(SMALL) for g in got)


@pytest.mark.parametrize("argv,match", [
    (["--vehicles", "auv9"], r"--vehicles: auv9 not a vehicle of .*small.yaml"),
    (["--auv-args", "[1"], "--auv-args: not valid YAML"),
    (["--auv-args", "[1]"], "--auv-args: a mapping"),
    (["colour:=red"], "launch argument 'colour': .*auv.launch has no such arg"),
])
def test_fleet_launch_bad_input_is_exit_2_naming_it(tmp_path, argv, match):
    err = io.StringIO()
    code = fleet_main(["--mission", SMALL, "--auv-launch", os.path.join(LAUNCH, "auv.launch"), "--out",
                       str(tmp_path)] + argv, stdout=io.StringIO(), stderr=err)
    assert code == 2 and re.search(match, err.getvalue()), err.getvalue()
    assert not (tmp_path / "fleet.launch").exists()


def test_fleet_launch_checks_the_whole_mission(tmp_path):
    bad = tmp_path / "bad.yaml"
    with open(SMALL) as f:
        bad.write_text(f.read().replace("    speed: 1.2", "    speed: fast"))
    err = io.StringIO()
    code = fleet_main(["--mission", str(bad), "--auv-launch", os.path.join(LAUNCH, "auv.launch"), "--out",
                       str(tmp_path)], stdout=io.StringIO(), stderr=err)
    assert code == 2 and re.search(r"bad.yaml:\d+: vehicles\[1\]\.speed: must be a number", err.getvalue()), \
        err.getvalue()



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
