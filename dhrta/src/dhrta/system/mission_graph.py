"""One ROS graph kept up for many missions in the same world (no rospy).

``run_mission`` starts a ROS master and the whole graph (simulator, navigation,
allocation, one stack per AUV, the coordinator) for one mission: on this machine
that start is most of a short mission's wall time. :class:`MissionGraph` starts
the graph once, without a coordinator, and runs each mission with a coordinator
of its own (``~reset_world``: every stack's dispatch cancelled, the simulator
back to the world's start), so a mission costs its allocation, planning and
execution only. Every mission it runs must have the world and fleet the graph
was started with (its goals, coordination and failures may differ).

The graph's processes run in their own process groups and are stopped on
:meth:`MissionGraph.stop` (and when the graph is found dead).
"""
from __future__ import annotations

import os
import subprocess
import sys
import time
import xmlrpc.client
from typing import Optional, Tuple

from dhrta.coordinator.config import EXIT_BAD_MISSION, EXIT_INCOMPLETE, EXIT_OK
from dhrta.system.run_mission import (EXIT_BAD_INPUT, EXIT_TIMEOUT, Children, free_port, launch_argv,
                                      master_argv, ros_env, wait_for_master)
from dhrta.util import paths
from dhrta.util.process import STOP_STEPS, run_logged, stop_groups

__all__ = ["MissionGraph", "GraphError"]

#: the coordinator's exit status -> run_mission's (0 all goals, 1 some not, 2 bad input)
_EXIT = {EXIT_OK: 0, EXIT_INCOMPLETE: 1, EXIT_BAD_MISSION: EXIT_BAD_INPUT}


class GraphError(RuntimeError):
    """The graph did not come up, or is gone."""


class MissionGraph:
    """The graph of ``world`` (a mission file), started by :meth:`start`."""

    def __init__(self, world: str, out: str, speed_factor: float = 0.0, planner: str = ""):
        self.world = os.path.abspath(world)
        self.out = os.path.abspath(out)
        self.fast = speed_factor <= 0
        self.speed = 400.0 if self.fast else speed_factor
        self.planner = planner
        self.children = Children()
        self.env: Optional[dict] = None
        self.missions = 0
        self.coordinator: Optional[subprocess.Popen] = None
        self.stopped = False    # stop() was called: a start in progress gives up

    # -- the graph -----------------------------------------------------------------------
    def start(self, timeout: float) -> None:
        """A ROS master on a free loopback port, then mission.launch without a coordinator."""
        os.makedirs(self.out, exist_ok=True)
        deadline = time.monotonic() + timeout
        port = free_port()
        self.env = ros_env(port)
        core_log = open(os.path.join(self.out, "master.log"), "wb")
        core = self.children.start(master_argv(port), self.env, core_log)
        if not wait_for_master(self.env["ROS_MASTER_URI"], deadline, core):
            self.stop()
            raise GraphError("the ROS master did not come up (see %s)" % core_log.name)
        argv = launch_argv(paths.launch_file("mission.launch"), self.world, self.out, self.speed, self.fast,
                           self.planner) + ["coordinator:=false"]
        if self.stopped:
            self.children.stop_all()
            raise GraphError("stopped while starting")
        launch = self.children.start(argv, self.env, open(os.path.join(self.out, "launch.log"), "wb"))
        # a coordinator must not start before the launch has set /use_sim_time (it would keep
        # wall time) nor before the simulator serves /sim/reset; the stacks are waited for
        # by each coordinator (its ~wait_timeout)
        master = xmlrpc.client.ServerProxy(self.env["ROS_MASTER_URI"])
        while True:
            try:
                if master.lookupService("/mission_graph", "/sim/reset")[0] == 1:
                    break
            except (OSError, xmlrpc.client.Error):
                pass
            if self.stopped or launch.poll() is not None or time.monotonic() > deadline:
                self.stop()
                raise GraphError("the simulator did not come up (see %s)" % os.path.join(self.out, "launch.log"))
            time.sleep(0.2)

    def alive(self) -> bool:
        return bool(self.children.procs) and all(p.poll() is None for p in self.children.procs)

    def stop(self) -> None:
        """Stop the running coordinator, then the graph (newest first)."""
        self.stopped = True
        p = self.coordinator
        if p is not None and p.poll() is None:
            stop_groups([p], STOP_STEPS)
        self.children.stop_all()
        self.env = None

    # -- one mission ---------------------------------------------------------------------
    def run(self, mission: str, out: str, timeout: float, wait_timeout: float = 300.0,
            plots: bool = True) -> Tuple[int, float, str]:
        """Run ``mission`` with a new coordinator writing to ``out`` (``out/data``,
        ``out/report``); (exit status as run_mission's, wall s, last line of its
        stderr). 124: the wall-clock ``timeout`` passed (the coordinator is killed;
        the graph is kept, the next coordinator resets it). ``wait_timeout``: the
        coordinator's wait for the stacks (wall s; a fresh graph on a loaded machine
        takes minutes to come up whole). ``plots`` False: report.json without figures.

        The coordinator runs on this interpreter, not through ``rosrun`` (a shell
        and a catkin_find process per mission, for a path this process knows)."""
        if not self.alive():
            raise GraphError("the graph is not running")
        os.makedirs(out, exist_ok=True)
        data = os.path.join(out, "data")
        argv = [sys.executable, "-c", "from dhrta.coordinator.node_ros import main; main()",
                "__name:=mission_coordinator",
                "_mission:=%s" % os.path.abspath(mission), "_data_dir:=%s" % data,
                "_report_dir:=%s" % os.path.join(out, "report"), "_fresh:=true", "_reset_world:=true",
                "_speed_factor:=1.0", "_wait_timeout:=%g" % wait_timeout, "_plots:=%s" % str(bool(plots)).lower()]
        if self.planner:
            argv.append("_planner:=%s" % self.planner)
        code, wall, last = run_logged(argv, os.path.join(out, "coordinator.log"),
                                      os.path.join(out, "coordinator.stderr"), timeout, STOP_STEPS, self.env,
                                      started=lambda p: setattr(self, "coordinator", p),
                                      ended=lambda p: setattr(self, "coordinator", None))
        if code is None:
            return EXIT_TIMEOUT, wall, "wall-clock timeout (%g s)" % timeout
        self.missions += 1
        # killed by a signal (negative): passed on as is, so the caller sees an interruption
        return code if code < 0 else _EXIT.get(code, 1), wall, last
