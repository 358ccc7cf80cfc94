"""The install space works on its own: ``make install``, then from a folder outside
the repository, with only ``INSTALL/setup.bash`` sourced (no devel space, no
source tree on any path), the README's commands find their files through the
installed packages and run with the interpreter that has the planners."""
import json
import os
import subprocess

import pytest

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
INSTALL = os.environ.get("INSTALL_DIR", os.path.join(REPO, "install"))


@pytest.fixture(scope="module")
def install_space():
    """Runs ``make install`` (an up-to-date build only installs: a few seconds)."""
    env = dict(os.environ)
    env.setdefault("BUILD_DIR", os.path.join(REPO, "build"))
    env.setdefault("DEVEL_DIR", os.path.join(REPO, "devel"))
    env["INSTALL_DIR"] = INSTALL
    res = subprocess.run(["make", "-C", REPO, "install"], env=env, stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, universal_newlines=True)
    assert res.returncode == 0, res.stdout[-4000:]
    return INSTALL


def in_install(cwd, command, timeout=240):
    """``command`` in bash, in ``cwd``, in a clean environment with only the install space sourced."""
    env = {"HOME": os.environ.get("HOME", "/tmp"), "PATH": "/usr/bin:/bin", "LANG": "C.UTF-8",
           "ROS_IP": "127.0.0.1", "ROS_HOSTNAME": "localhost"}
    script = "source %s/setup.bash && %s" % (INSTALL, command)
    return subprocess.run(["bash", "-c", script], cwd=str(cwd), env=env, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, universal_newlines=True, timeout=timeout)


def test_packages_and_files_come_from_the_install_space(install_space, tmp_path):
    res = in_install(tmp_path, "for p in dhrta dhrta_msgs auv_sim dhrta_bringup dhrta_pddl; do rospack find $p; done;"
                     " echo PYTHONPATH=$PYTHONPATH")
    assert res.returncode == 0, res.stdout
    lines = res.stdout.split()
    share = os.path.join(install_space, "share")
    assert lines[:5] == [os.path.join(share, p) for p in ("dhrta", "dhrta_msgs", "auv_sim", "dhrta_bringup",
                                                          "dhrta_pddl")]
    assert REPO + "/dhrta" not in res.stdout
    for f in ("dhrta_bringup/mission.launch", "dhrta_bringup/auv.launch", "dhrta_bringup/mission.rviz",
              "dhrta_pddl/dhrta_auv.pddl", "dhrta_pddl/missions/default.yaml", "dhrta_pddl/missions/small.yaml",
              "dhrta_pddl/examples/small.pddl", "dhrta/config/allocation.yaml", "dhrta/launch/allocation.launch"):
        assert os.path.isfile(os.path.join(share, f)), f
    # every file the launch tree loads resolves inside the install space
    res = in_install(tmp_path, "roslaunch --files dhrta_bringup mission.launch data_dir:=data"
                               " mission:=$(rospack find dhrta_pddl)/missions/small.yaml")
    assert res.returncode == 0, res.stdout
    files = res.stdout.split()
    assert os.path.join(share, "dhrta_bringup", "mission.launch") in files
    assert os.path.join(share, "dhrta_bringup", "auv.launch") in files
    assert os.path.join(share, "dhrta", "launch", "allocation.launch") in files
    # the fleet's launch file, written by the installed fleet_launch, includes the installed auv.launch
    fleet = str(tmp_path / "data" / "launch" / "fleet.launch")
    assert fleet in files
    with open(fleet) as f:
        assert f.read().count('<include file="%s/dhrta_bringup/auv.launch">' % share) == 3
    # the Python package is the installed one, run by the build's interpreter (the .venv with the planners)
    res = in_install(tmp_path, "python3 -c 'import dhrta.util.paths as p; print(p.__file__); print(p.domain_file())';"
                     " head -1 $(catkin_find --first-only dhrta dhrta_plan)")
    assert res.returncode == 0, res.stdout
    mod, domain, shebang = res.stdout.split()
    assert mod.startswith(install_space) and domain == os.path.join(share, "dhrta_pddl", "dhrta_auv.pddl")
    interpreter = shebang[2:]
    assert os.path.isabs(interpreter)
    check = subprocess.run([interpreter, "-c", "import kairos"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    assert check.returncode == 0, "the installed scripts' interpreter %s cannot import kairos" % interpreter


def test_dhrta_plan_from_the_install_space(install_space, tmp_path):
    res = in_install(tmp_path, "rosrun dhrta dhrta_plan --domain $(rospack find dhrta_pddl)/dhrta_auv.pddl"
                     " --problem $(rospack find dhrta_pddl)/examples/small.pddl --out plan --json")
    assert res.returncode == 0, res.stdout
    out = json.loads(res.stdout.strip().splitlines()[-1])
    assert out["validation"]["val"]["valid"] and out["validation"]["kairos"]["valid"] and out["exit_status"] == 0
    assert os.path.isdir(str(tmp_path / "plan"))


def test_a_mission_from_the_install_space(install_space, tmp_path):
    res = in_install(tmp_path, "rosrun dhrta run_mission --fast --run-timeout 200 --out run --json"
                     " --mission $(rospack find dhrta_pddl)/missions/small.yaml", timeout=260)
    assert res.returncode == 0, res.stdout[-4000:]
    last = json.loads(res.stdout.strip().splitlines()[-1])   # --json: the run's summary, last
    assert last["complete"] is True and last["exit_status"] == 0 and last["totals"]["achieved"] == 8
    assert last["report"] == str(tmp_path / "run" / "report" / "report.json")
    with open(str(tmp_path / "run" / "report" / "report.json")) as f:
        report = json.load(f)
    assert report["complete"] is True
    assert report["mission_file"] == os.path.join(install_space, "share", "dhrta_pddl", "missions", "small.yaml")
    assert len(report["goals"]) == 8 and all(g["status"] == "achieved" for g in report["goals"].values())
    # the launch ended quietly: the coordinator stopped it, it did not die as a required node
    with open(str(tmp_path / "run" / "launch.log")) as f:
        log = f.read()
    assert "mission over: stopping the launch" in log and "REQUIRED process" not in log


def test_roslaunch_mission_launch_from_the_install_space(install_space, tmp_path):
    """The README's ``roslaunch dhrta_bringup mission.launch mission:=...`` (roslaunch starts the
    master itself, on a free port): the mission runs to its end and the launch ends by itself."""
    import socket
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    res = in_install(tmp_path, "ROS_MASTER_URI=http://localhost:%d roslaunch dhrta_bringup mission.launch fast:=true"
                               " data_dir:=$PWD/data mission:=$(rospack find dhrta_pddl)/missions/small.yaml" % port,
                     timeout=260)
    assert res.returncode == 0, res.stdout[-4000:]
    assert "mission over: stopping the launch" in res.stdout and "REQUIRED process" not in res.stdout
    with open(str(tmp_path / "data" / "report" / "report.json")) as f:
        report = json.load(f)
    assert report["complete"] is True and len(report["goals"]) == 8
