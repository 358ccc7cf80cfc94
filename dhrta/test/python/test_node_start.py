"""How dhrta's ROS nodes start and end: the AUV stack's nodes start without numpy,
and a node's shutdown wakes rospy's registration thread (dhrta.util.lean_start,
dhrta.util.node_init_ros)."""
import os
import subprocess
import sys
import time

import pytest

from dhrta.system import run_mission as rm
from dhrta.util.process import stop_groups

SCRIPTS = os.path.join(os.path.dirname(__file__), "..", "..", "scripts")
#: the AUV stack's nodes: script -> module
STACK_NODES = {
    "knowledge_base": "dhrta.rosplan.knowledge_base_ros",
    "problem_interface": "dhrta.rosplan.problem_interface_ros",
    "planner_interface": "dhrta.rosplan.planner_interface_ros",
    "parsing_interface": "dhrta.rosplan.parsing_interface_ros",
    "plan_dispatcher": "dhrta.rosplan.plan_dispatcher_ros",
    "action_executor": "dhrta.execution.executor_ros",
}


@pytest.mark.parametrize("script", sorted(STACK_NODES))
def test_stack_node_starts_without_numpy(script):
    with open(os.path.join(SCRIPTS, script)) as fh:
        lines = [ln for ln in fh.read().splitlines() if ln.strip() and not ln.startswith("#")]
    # numpy is kept out before the node's module (and rospy with it) is imported
    assert lines[0].startswith("from dhrta.util.lean_start import skip_numpy; skip_numpy()")
    assert STACK_NODES[script] in lines[1]
    code = ("from dhrta.util.lean_start import skip_numpy; skip_numpy()\n"
            "import sys, %s\n"
            "assert sys.modules['numpy'] is None, 'numpy was imported'\n" % STACK_NODES[script])
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert res.returncode == 0, res.stderr


def test_skip_numpy_keeps_an_imported_numpy():
    code = ("import numpy\nfrom dhrta.util.lean_start import skip_numpy; skip_numpy()\n"
            "import sys; assert sys.modules['numpy'] is numpy\n")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert res.returncode == 0, res.stderr


@pytest.fixture
def master():
    port = rm.free_port()
    env = rm.ros_env(port)
    p = subprocess.Popen(rm.master_argv(port), env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                         start_new_session=True)
    try:
        assert rm.wait_for_master(env["ROS_MASTER_URI"], time.monotonic() + 30, p), "no master"
        yield env
    finally:
        stop_groups([p], rm.STOP_STEPS)


def test_shutdown_wakes_the_registration_thread(master):
    # rospy's own wake-up (its cleanup) comes before the shutdown flag is up, so the
    # thread would sleep once more: the hook must wake it again once the flag is up
    code = """
import time, rospy, rospy.core
from std_msgs.msg import String
from dhrta.util import node_init_ros
node_init_ros.init_node("start_test")
managers = node_init_ros._registration_managers()
assert len(managers) == 1, managers
cond, woken = managers[0].cond, []
plain = cond.notify_all
def notify_all(n=None):
    woken.append(rospy.core.is_shutdown())
    plain()
cond.notify_all = notify_all
pub = rospy.Publisher("/start_test/x", String, queue_size=1)
end = time.monotonic() + 20
while not managers[0].is_registered() and time.monotonic() < end:
    time.sleep(0.05)
assert managers[0].is_registered()
rospy.signal_shutdown("test")
assert True in woken, woken
print("ok")
"""
    res = subprocess.run([sys.executable, "-c", code], env=master, capture_output=True, text=True, timeout=60)
    assert res.returncode == 0 and res.stdout.strip().endswith("ok"), res.stderr
