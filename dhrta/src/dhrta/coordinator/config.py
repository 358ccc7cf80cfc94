"""The mission coordinator's parameters (no ROS): read once through an injected
getter (``rospy.get_param`` in the node, ``dict.get`` in tests) into a checked
:class:`CoordinatorConfig`; a wrong type or value is a
:class:`CoordinatorConfigError` naming the parameter."""
from __future__ import annotations

import os
from dataclasses import dataclass
from typing import Any, Callable

from dhrta.mission.problem_gen import domain_path as default_domain_path
from dhrta.util import cli

__all__ = ["CoordinatorConfig", "CoordinatorConfigError", "EXIT_OK", "EXIT_INCOMPLETE", "EXIT_BAD_MISSION"]

#: exit status of the node (dhrta.util.cli's table): every goal achieved / some goal not /
#: the mission or a parameter is bad
EXIT_OK, EXIT_INCOMPLETE, EXIT_BAD_MISSION = cli.EXIT_OK, cli.EXIT_FAILED, cli.EXIT_BAD_INPUT


class CoordinatorConfigError(ValueError):
    pass


@dataclass
class CoordinatorConfig:
    mission: str
    data_dir: str
    report_dir: str
    planner: str
    timeout: float
    domain_path: str
    robot_namespace: str
    wait_timeout: float
    distance_time_budget: float
    replan_attempts: int
    exit_when_done: bool
    speed_factor: float = 1.0
    resume: bool = True
    #: start again although the data folder holds a run (the old status and report are kept aside)
    fresh: bool = False
    #: a new mission on a graph that ran one before: stop what the stacks still dispatch and
    #: put the simulated world back to its start (/sim/reset) before anything else
    reset_world: bool = False
    #: draw the report's figures (False: report.json only)
    plots: bool = True

    def ns(self, robot: str) -> str:
        """The namespace of ``robot``'s stack (``/auv1``)."""
        return self.robot_namespace.format(robot=robot).rstrip("/")

    @staticmethod
    def from_params(get: Callable[[str, Any], Any]) -> "CoordinatorConfig":
        def s(name, default=""):
            v = get(name, default)
            if v is None:
                v = ""
            if not isinstance(v, str):
                raise CoordinatorConfigError("parameter ~%s must be a string, got %r" % (name, v))
            return v.strip()

        def num(name, default, allow_zero=True):
            v = get(name, default)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or v < 0 or (v == 0 and not allow_zero):
                raise CoordinatorConfigError("parameter ~%s must be a number %s 0, got %r"
                                             % (name, ">=" if allow_zero else ">", v))
            return float(v)

        def flag(name, default):
            v = get(name, default)
            if not isinstance(v, bool):
                raise CoordinatorConfigError("parameter ~%s must be true or false, got %r" % (name, v))
            return v

        mission = s("mission")
        if not mission:
            raise CoordinatorConfigError("parameter ~mission is required (the mission YAML file)")
        data = os.path.abspath(os.path.expanduser(s("data_dir") or "/tmp/dhrta/coordinator"))
        report = os.path.abspath(os.path.expanduser(s("report_dir") or os.path.join(data, "report")))
        ns = s("robot_namespace", "/{robot}") or "/{robot}"
        if "{robot}" not in ns:
            raise CoordinatorConfigError("parameter ~robot_namespace must contain {robot}, got %r" % ns)
        ra = get("replan_attempts", 3)
        if isinstance(ra, bool) or not isinstance(ra, int) or ra < 0:
            raise CoordinatorConfigError("parameter ~replan_attempts must be an integer >= 0, got %r" % (ra,))
        return CoordinatorConfig(resume=flag("resume", True), fresh=flag("fresh", False),
                                 reset_world=flag("reset_world", False), plots=flag("plots", True), mission=os.path.abspath(os.path.expanduser(mission)),
                                 data_dir=data, report_dir=report, planner=s("planner"), timeout=num("timeout", 0.0),
                                 domain_path=s("domain_path") or s("domain") or default_domain_path(),
                                 robot_namespace=ns,
                                 wait_timeout=num("wait_timeout", 60.0, allow_zero=False),
                                 distance_time_budget=num("distance_time_budget", 0.25),
                                 replan_attempts=ra, exit_when_done=flag("exit_when_done", True),
                                 speed_factor=num("speed_factor", 1.0, allow_zero=False))
