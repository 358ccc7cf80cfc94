"""``planner_interface`` node: runs the planning side's planner on the problem file.

Parameters: ``~domain_path`` (required), ``~data_path`` (default
``/tmp/dhrta/<namespace>/``; the planner writes ``plan.txt`` and its temporary
files there), ``~problem_path`` (default ``problem.pddl`` in data_path),
``~planner`` (a name of :data:`dhrta.planning.PLANNER_NAMES` or a command
template; default ``portfolio``), ``~timeout`` (s, hard deadline, default 30),
``~seed`` (default 0).

Services: ``~planning_server`` (std_srvs/Empty: a failure or timeout is a
service error with the reason) and ``~planning_server_params``
(PlanningService: ``plan_found`` false with the reason in ``message``).
Topic: ``~planner_output`` (std_msgs/String, latched): the plan, IPC text.
"""
from __future__ import annotations

import os
import sys
import threading

import rospy
from dhrta_msgs.srv import PlanningService, PlanningServiceResponse
from std_msgs.msg import String
from std_srvs.srv import Empty, EmptyResponse

from dhrta.planning import format_plan, make_planner
from dhrta.rosplan.config import ConfigError, PlannerInterfaceConfig, _inside
from dhrta.util import cli
from dhrta.util.node_init_ros import init_node


def planner_from_command(command: str, seed):
    """A planner from PlanningService.planner_command: a name, or a template with
    ROSPlan's DOMAIN / PROBLEM placeholders or ours ({domain} {problem} {plan})."""
    cmd = command.strip()
    if "{" not in cmd:
        words = cmd.split()
        if "DOMAIN" in words or "PROBLEM" in words:
            cmd = " ".join({"DOMAIN": "{domain}", "PROBLEM": "{problem}"}.get(w, w) for w in words)
    return make_planner(cmd, seed=seed)


class PlannerInterfaceNode:
    def __init__(self, cfg: PlannerInterfaceConfig, planner):
        self.cfg = cfg
        self.planner = planner
        self.busy = threading.Lock()
        self.pub = None
        self.services = []

    def advertise(self) -> None:
        self.pub = rospy.Publisher("~planner_output", String, queue_size=1, latch=True)
        self.services.append(rospy.Service("~planning_server", Empty, self.on_plan))
        self.services.append(rospy.Service("~planning_server_params", PlanningService, self.on_plan_params))

    def plan(self, domain: str, problem: str, data_path: str, planner):
        """``(found, message)``; publishes the plan when found."""
        if not os.path.isfile(problem):
            return False, "no problem file %s (call problem_generation_server first)" % problem
        if not self.busy.acquire(blocking=False):
            return False, "already planning"
        try:
            os.makedirs(data_path, exist_ok=True)
            res = planner.solve(domain, problem, data_path, self.cfg.timeout)
        finally:
            self.busy.release()
        if not res.solved:
            why = "%s planning %s: %s after %.2f s%s" % (res.planner or planner.name, problem, res.status, res.time_s,
                                                         (": " + res.message.strip()[-500:]) if res.message else "")
            rospy.logerr("no plan: %s", why)
            return False, why
        text = format_plan(res.actions)
        self.pub.publish(String(data=text))
        rospy.loginfo("plan found by %s in %.2f s: %d actions, makespan %.1f s (%s)", res.planner, res.time_s,
                      len(res.actions), res.makespan, res.plan_file)
        return True, res.plan_file or ""

    def on_plan(self, _req):
        found, why = self.plan(self.cfg.domain_path, self.cfg.problem_path, self.cfg.data_path, self.planner)
        if not found:
            raise rospy.ServiceException("no plan: " + why)
        return EmptyResponse()

    def on_plan_params(self, req):
        data = os.path.abspath(req.data_path) if req.data_path.strip() else self.cfg.data_path
        domain = req.domain_path.strip() or self.cfg.domain_path
        problem = _inside(data, req.problem_path) if req.problem_path.strip() else self.cfg.problem_path
        planner = self.planner
        if req.planner_command.strip():
            try:
                planner = planner_from_command(req.planner_command, self.cfg.seed)
            except ValueError as exc:
                return PlanningServiceResponse(plan_found=False, message=str(exc))
        found, why = self.plan(domain, problem, data, planner)
        return PlanningServiceResponse(plan_found=found, message=why)


def main() -> None:
    cli.node_cli("planner_interface", "One AUV's ROSPlan-style planner interface: plans within a time budget.")
    init_node("planner_interface")
    try:
        cfg = PlannerInterfaceConfig.from_params(lambda n, d: rospy.get_param("~" + n, d), rospy.get_namespace())
        try:
            planner = make_planner(cfg.planner, seed=cfg.seed)
        except ValueError as exc:
            raise ConfigError("parameter ~planner: %s" % exc)
    except ConfigError as exc:
        rospy.logfatal("planner_interface: %s", exc)
        sys.stderr.write("planner_interface: %s\n" % exc)
        sys.exit(cli.EXIT_BAD_INPUT)
    node = PlannerInterfaceNode(cfg, planner)
    node.advertise()
    rospy.loginfo("planner interface: %s, timeout %.1f s, files in %s", cfg.planner, cfg.timeout, cfg.data_path)
    rospy.spin()
