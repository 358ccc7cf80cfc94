"""``mission_coordinator`` node: wires ROS to the coordinator core.

The mission's logic is plain Python: :mod:`dhrta.coordinator.decentralised`
(allocation, parallel planning, local replanning, reallocation of a lost
vehicle's goals, resume after a restart) and :mod:`dhrta.coordinator.centralised`
(the paper's baseline), over :class:`dhrta.coordinator.tracker.MissionTracker`.
This file holds only what needs ROS: :class:`RosStackClient`, the core's one
client of the graph (every AUV's knowledge base through one
:class:`dhrta.rosplan.kb_client_ros.KnowledgeBaseClient`, its planning
services, its dispatcher, ``/navigation/distance_matrix``,
``/dhrta/goal_allocation``, the simulator's ``/sim/fail_vehicle``,
``/sim/get_world_state`` and ``/<auv>/status``), the subscriptions that feed
the tracker (dispatches, feedback, poses, batteries) and the ``~inject_failure``
service (dhrta_msgs/InjectFailure; see pddl/missions/README.md "Failures").

The mission (``~mission``) is loaded and checked first: a bad field stops the
node at once (exit status 2) with ``FILE:LINE: FIELD: problem``.  Progress lines
go to stdout; goal status to ``~data_dir/goal_status.json``; the report
(report.json + plots) to ``~report_dir``.

Parameters (:class:`dhrta.coordinator.config.CoordinatorConfig`): ``~mission`` (required),
``~data_dir`` (default /tmp/dhrta/coordinator), ``~report_dir`` (default
``<data_dir>/report``), ``~planner`` and ``~timeout`` (default: the mission's
``planning``; the planner goes to each AUV's ``planning_server_params``; the
timeout is the AUV planner_interface's own ``~timeout``, which the launch sets;
``~timeout`` here is recorded in the report and bounds the centralised plan),
``~domain_path`` (default pddl/dhrta_auv.pddl; ``~domain`` is accepted too),
``~robot_namespace`` (default ``/{robot}``), ``~wait_timeout`` (wall s to wait
for every service, default 60), ``~distance_time_budget`` (s of sampling per
pair that needs it, default 0.25; 0 = the navigation node's default),
``~speed_factor`` (mission seconds per ROS-clock second: 1 on the simulator's
/clock, the simulator's speed factor on wall time; mission.launch passes its
clock_factor), ``~replan_attempts`` (3), ``~resume`` (true), ``~reset_world`` (false:
true starts the mission on a graph that ran another before: every AUV's dispatch is
cancelled and the simulator reset to the world's start first), ``~plots`` (true;
false writes report.json without the figures), ``~exit_when_done``
(true: the node exits after the report, status 0 when every goal was achieved,
3 otherwise; mission.launch marks it required, so the launch ends with the mission).
A master that stops answering (3 checks, 1 s apart) ends the mission as a stop
does: said on stdout, the report written, the open goals kept for a restart.
"""
from __future__ import annotations

import os
import socket
import sys
import threading
import time
from typing import Any, Dict, List, Optional, Sequence, Tuple
from urllib.parse import urlparse

import rosgraph
import rospy

from dhrta.coordinator.client import (AllocationOutcome, PlanOutcome, StackClient, StackUnavailable, VehicleLost,
                                      watch_master)
from dhrta.coordinator.config import EXIT_BAD_MISSION, EXIT_INCOMPLETE, CoordinatorConfig, CoordinatorConfigError
from dhrta.coordinator.core import Coordinator, coordinator_for, emit_stdout
from dhrta.coordinator.recovery import ResumeRefused
from dhrta.mission.model import Mission, MissionError, load_mission
from dhrta.mission.pddl import TravelMatrix
from dhrta.pddl.parser import read_domain
from dhrta.pddl.sexpr import PddlError
from dhrta.rosplan.kb_client_ros import KnowledgeBaseClient
from dhrta.util import cli
from dhrta.util.node_init_ros import init_node

#: how long (wall s) to wait for a vehicle's status when asking whether it is lost
STATUS_WAIT_S = 3.0
#: wall s between a subscriber's connection to a plan publisher and the first plan sent on it
HANDSHAKE_S = 0.2


class _ConnectionClock(rospy.SubscribeListener):
    """When a publisher's latest subscriber connected (monotonic s; its creation before any)."""

    def __init__(self):
        super().__init__()
        self.connected_at = time.monotonic()

    def peer_subscribe(self, topic_name, topic_publish, peer_publish):
        self.connected_at = time.monotonic()


class RosStackClient(StackClient):
    """:class:`dhrta.coordinator.client.StackClient` over the ROS graph."""

    def __init__(self, cfg: CoordinatorConfig):
        self.cfg = cfg
        self.kbs: Dict[str, KnowledgeBaseClient] = {}
        self.plan_pubs: Dict[str, Any] = {}
        self._domain = None

    @property
    def lockstep(self):
        if getattr(self, "_lockstep", None) is None:
            from dhrta.util import lockstep_ros
            self._lockstep = lockstep_ros.make()
        return self._lockstep

    def wait_until(self, t: float) -> bool:
        """Until mission time ``t`` (the simulator stops there for us), woken by /clock."""
        from dhrta.util.lockstep_ros import wait_until
        at = t / self.cfg.speed_factor      # ROS time
        self.lockstep.settle({}, wake=at)
        if not wait_until(at):
            self.lockstep.settle({}, wake=0.0)
            return False
        return True

    def clock_reacted(self) -> None:
        self.lockstep.settle({}, stamp=rospy.get_time(), wake=0.0)

    def dispatch_channel(self, robot: str) -> str:
        return self.cfg.ns(robot) + "/plan_dispatcher/dispatch_plan"

    def domain(self):
        """The mission's domain (read once), for the allocation's data model."""
        if self._domain is None:
            self._domain = read_domain(self.cfg.domain_path)
        return self._domain

    def _call(self, name: str, srv, **kw):
        try:
            rospy.wait_for_service(name, timeout=self.cfg.wait_timeout)
            return rospy.ServiceProxy(name, srv)(**kw)
        except (rospy.ROSException, rospy.ServiceException) as exc:
            raise StackUnavailable("%s: %s" % (name, exc)) from exc

    def now(self) -> float:
        return rospy.get_time() * self.cfg.speed_factor

    def shutting_down(self) -> bool:
        return rospy.is_shutdown()

    def knowledge_base(self, robot: str) -> KnowledgeBaseClient:
        if robot not in self.kbs:
            self.kbs[robot] = KnowledgeBaseClient(self.cfg.ns(robot) + "/knowledge_base",
                                                  timeout=self.cfg.wait_timeout)
        return self.kbs[robot]

    def plan(self, robot: str, planner: str) -> PlanOutcome:
        from dhrta_msgs.msg import CompletePlan
        from dhrta_msgs.srv import PlanningService
        from std_srvs.srv import Empty
        ns = self.cfg.ns(robot)
        self._call(ns + "/problem_interface/problem_generation_server", Empty)
        res = self._call(ns + "/planner_interface/planning_server_params", PlanningService, planner_command=planner)
        if not res.plan_found:
            return PlanOutcome(False, "no plan (%s): %s" % (planner, res.message))
        problem, plan_file = self.plan_files(robot, res.message)
        self._call(ns + "/parsing_interface/parse_plan", Empty)
        try:
            msg = rospy.wait_for_message(ns + "/parsing_interface/complete_plan", CompletePlan,
                                         timeout=self.cfg.wait_timeout)
        except rospy.ROSException as exc:
            raise StackUnavailable("%s/parsing_interface/complete_plan: %s" % (ns, exc)) from exc
        plan = [{"start": round(a.dispatch_time, 6), "name": a.name, "args": [kv.value for kv in a.parameters],
                 "duration": round(a.duration, 6)} for a in msg.plan]
        return PlanOutcome(True, "%d actions" % len(plan), plan, problem_path=problem, plan_path=plan_file)

    def plan_files(self, robot: str, answer: str) -> Tuple[str, str]:
        """The problem and plan files of the robot's planner interface: its ``~problem_path``
        inside its ``~data_path``; the plan is the file its service answered with, else
        ``plan.txt`` there."""
        from dhrta.rosplan.config import default_data_path
        base = self.cfg.ns(robot) + "/planner_interface/"
        data = str(rospy.get_param(base + "data_path", "") or default_data_path(self.cfg.ns(robot)))
        data = os.path.abspath(os.path.expanduser(data))
        problem = os.path.join(data, os.path.expanduser(str(rospy.get_param(base + "problem_path", "problem.pddl"))))
        plan_file = answer.strip()
        if not plan_file or not os.path.isfile(plan_file):
            plan_file = os.path.join(data, "plan.txt")
        return problem, plan_file

    def plan_publisher(self, robot: str):
        """The publisher of plans to ``robot``'s dispatcher (made once). Made before the
        plans are, its connection is up by the time one is sent."""
        if robot not in self.plan_pubs:
            from dhrta_msgs.msg import CompletePlan
            listener = _ConnectionClock()
            pub = rospy.Publisher(self.cfg.ns(robot) + "/parsing_interface/complete_plan", CompletePlan,
                                  queue_size=1, subscriber_listener=listener)
            self.plan_pubs[robot] = (pub, listener)
        return self.plan_pubs[robot]

    def send_plan(self, robot: str, dispatches) -> None:
        from dhrta_msgs.msg import CompletePlan
        from dhrta.rosplan.convert_ros import dispatch_to_msg
        pub, listener = self.plan_publisher(robot)
        end = time.monotonic() + self.cfg.wait_timeout
        while pub.get_num_connections() < 1 and time.monotonic() < end and not rospy.is_shutdown():
            time.sleep(0.05)
        # a connection's handshake: HANDSHAKE_S after the dispatcher connected, not after every send
        settle = listener.connected_at + HANDSHAKE_S - time.monotonic()
        if settle > 0:
            time.sleep(settle)
        try:
            pub.publish(CompletePlan(plan=[dispatch_to_msg(x) for x in dispatches]))
        except rospy.ROSException as exc:
            raise StackUnavailable("%s: %s" % (pub.resolved_name, exc)) from exc

    def dispatch(self, robot: str) -> Tuple[bool, str]:
        from dhrta_msgs.srv import DispatchService
        res = self._call(self.dispatch_channel(robot), DispatchService)
        return bool(res.success), res.message

    def cancel_dispatch(self, robot: str) -> None:
        from std_srvs.srv import Empty
        self._call(self.cfg.ns(robot) + "/plan_dispatcher/cancel_dispatch", Empty)

    def distance_matrix(self, vehicle: str, names, points, time_budget: float) -> TravelMatrix:
        from dhrta_msgs.srv import DistanceMatrix
        from geometry_msgs.msg import Point
        res = self._call("/navigation/distance_matrix", DistanceMatrix, vehicle=vehicle, names=list(names),
                         points=[Point(*p) for p in points], time_budget=time_budget)
        if not res.success:
            raise RuntimeError("distance matrix for %s: %s" % (vehicle, res.message))
        return TravelMatrix.from_row_major(list(res.names) or list(names), list(res.lengths))

    def allocate(self, mission, matrices, robots, goals, initial_state) -> AllocationOutcome:
        from dhrta_msgs.srv import GoalAllocation
        from dhrta.alloc.request_ros import goal_allocation_request
        from dhrta.alloc.resources import domain_data_model
        req = goal_allocation_request(mission, matrices, robots, goals, initial_state,
                                      domain_data_model(self.domain()))
        res = self._call("/dhrta/goal_allocation", GoalAllocation, **req)
        if not res.success:
            return AllocationOutcome(False, res.message)
        out = AllocationOutcome(True, allocations={a.robot: list(a.goals) for a in res.allocations},
                                unallocated={u.goal: u.reason for u in res.unallocated})
        out.info = {
            "gamma": mission.planning.gamma,
            "estimated_makespan": res.makespan,
            "estimated_makespan_before_improvement": res.makespan_before_improvement,
            "goal_region": {g.name: int(r) for g, r in zip(req["goals"], res.goal_region)},
            "robots": {a.robot: {"goals": list(a.goals), "region": a.region, "first_goal": a.first_goal,
                                 "makespan": a.makespan, "travel": a.travel} for a in res.allocations}}
        return out

    def fail_vehicle(self, robot: str, reason: str) -> None:
        from dhrta_msgs.srv import SimFailVehicle
        res = self._call("/sim/fail_vehicle", SimFailVehicle, vehicle=robot, reason=reason)
        if not res.success:
            raise StackUnavailable(res.message)

    def reset_world(self, robots: Sequence[str]) -> None:
        """Cancel what each stack still dispatches, then reset the simulator (it
        refuses while a task runs: asked again until the cancels have taken effect,
        within ``~wait_timeout``)."""
        from std_srvs.srv import Trigger
        for r in robots:
            try:
                self.cancel_dispatch(r)
            except StackUnavailable as exc:
                rospy.logwarn("reset: %s", exc)
        end = time.monotonic() + self.cfg.wait_timeout
        why = ""
        while time.monotonic() < end and not rospy.is_shutdown():
            res = self._call("/sim/reset", Trigger)
            if res.success:
                return
            why = res.message
            time.sleep(0.1)
        raise StackUnavailable("/sim/reset refused for %g s: %s" % (self.cfg.wait_timeout, why))

    def vehicle_lost(self, robot: str) -> Optional[VehicleLost]:
        from dhrta_msgs.msg import VehicleStatus
        try:   # a status published after the question: the vehicle's state now
            st = rospy.wait_for_message("/%s/status" % robot, VehicleStatus, timeout=STATUS_WAIT_S)
        except rospy.ROSException as exc:
            raise StackUnavailable("/%s/status: %s" % (robot, exc)) from exc
        return VehicleLost(robot, st.failure_reason) if st.mode == "failed" else None

    def world_state(self) -> Dict[str, Any]:
        from dhrta_msgs.srv import SimGetWorldState
        try:
            rospy.wait_for_service("/sim/get_world_state", timeout=5.0)
            st = rospy.ServiceProxy("/sim/get_world_state", SimGetWorldState)().state
        except (rospy.ROSException, rospy.ServiceException) as exc:
            raise StackUnavailable("/sim/get_world_state: %s" % exc) from exc
        return {"imaged": list(st.imaged), "rock_sampled": list(st.rock_sampled),
                "soil_sampled": list(st.soil_sampled), "identified": list(st.identified),
                "inspected": list(st.inspected), "manipulated": list(st.manipulated),
                "valves": {v.name: v.state for v in st.valves}}


def master_answers(timeout: float = 2.0) -> bool:
    """The master's XML-RPC port accepts a connection (a dead master's is refused at once)."""
    u = urlparse(rosgraph.get_master_uri())
    try:
        with socket.create_connection((u.hostname or "localhost", u.port or 11311), timeout=timeout):
            return True
    except OSError:
        return False


class MissionCoordinatorNode:
    """The coordinator core over ROS: subscriptions into its tracker, its
    ``~inject_failure`` service, and :class:`RosStackClient` as its client."""

    def __init__(self, cfg: CoordinatorConfig, mission: Mission, domain):
        self.cfg = cfg
        self.core: Coordinator = coordinator_for(cfg, mission, domain, RosStackClient(cfg))
        self.subs: List[Any] = []
        self.services: List[Any] = []

    def run(self) -> int:
        from dhrta.coordinator.status_ros import StatusPublisher
        self.status_publisher = StatusPublisher(self.core.tracker)   # /mission_status (latched) and /diagnostics
        if self.cfg.reset_world:
            try:
                self.core.client.reset_world([v.name for v in self.core.mission.vehicles])
            except StackUnavailable as exc:
                emit_stdout("[mission] ERROR: cannot reset the world: %s" % exc)
                return EXIT_INCOMPLETE
        self.subscribe()
        self.advertise()
        if self.core.mission.coordination == "centralised":
            for v in self.core.mission.vehicles:     # the plans go out on these
                self.core.client.plan_publisher(v.name)
        stop = threading.Event()
        threading.Thread(target=watch_master, args=(master_answers, self.master_lost, stop),
                         name="master-watch", daemon=True).start()
        try:
            return self.core.run()
        finally:
            stop.set()

    def master_lost(self) -> None:
        """The master no longer answers: end the mission (the core records what it
        has, open goals stay open for a restart)."""
        why = "lost the ROS master (%s): it does not answer" % rosgraph.get_master_uri()
        self.core.emit("[mission] ERROR: %s; stopping, the goals' state is kept in %s"
                       % (why, self.core.tracker.status_path))
        rospy.signal_shutdown(why)

    def subscribe(self) -> None:
        from dhrta_msgs.msg import ActionDispatch, ActionFeedback, VehicleStatus
        from nav_msgs.msg import Odometry
        tr = self.core.tracker
        sf = self.cfg.speed_factor

        def rel(stamp) -> float:
            t = stamp.to_sec() * sf
            return 0.0 if tr.t0 is None else max(0.0, t - tr.t0)

        for v in self.core.mission.vehicles:
            r, ns = v.name, self.cfg.ns(v.name)
            self.subs.append(rospy.Subscriber(
                ns + "/plan_dispatcher/action_dispatch", ActionDispatch,
                lambda m, r=r: tr.on_dispatch(r, m.action_id, m.plan_id, m.name,
                                              [(kv.key, kv.value) for kv in m.parameters],
                                              m.duration, m.dispatch_time), queue_size=200))
            self.subs.append(rospy.Subscriber(
                ns + "/plan_dispatcher/action_feedback", ActionFeedback,
                lambda m, r=r: tr.on_feedback(r, m.action_id, m.plan_id, m.status,
                                              "; ".join("%s=%s" % (kv.key, kv.value) for kv in m.information
                                                        if kv.key != "time"),
                                              at=feedback_time(m, sf)),
                queue_size=200))
            self.subs.append(rospy.Subscriber(
                "/%s/pose_gt" % r, Odometry,
                lambda m, r=r: tr.on_pose(r, rel(m.header.stamp), m.pose.pose.position.x,
                                          m.pose.pose.position.y, m.pose.pose.position.z), queue_size=50))
            self.subs.append(rospy.Subscriber(
                "/%s/status" % r, VehicleStatus,
                lambda m, r=r: tr.on_status(r, rel(m.header.stamp), m.battery, m.odometer), queue_size=50))

    def advertise(self) -> None:
        from dhrta_msgs.srv import InjectFailure, InjectFailureResponse

        def handle(req):
            ok, msg = self.core.inject(req.robot.strip(), req.kind.strip(), req.reason.strip() or "injected")
            return InjectFailureResponse(success=ok, message=msg)
        self.services.append(rospy.Service("~inject_failure", InjectFailure, handle))


def feedback_time(msg, clock_factor: float) -> Optional[float]:
    """The executor's ``time`` entry of an ActionFeedback (ROS-clock s) on the
    tracker's clock, or None."""
    for kv in msg.information:
        if kv.key == "time":
            try:
                return float(kv.value) * clock_factor
            except ValueError:
                return None
    return None


def launcher_pid() -> Optional[int]:
    """The pid of the ``roslaunch`` that started this node, or None (started by
    rostest, rosrun or anything else)."""
    ppid = os.getppid()
    try:
        with open("/proc/%d/cmdline" % ppid, "rb") as f:
            argv = f.read().split(b"\0")
    except OSError:
        return None
    return ppid if any(os.path.basename(a) == b"roslaunch" for a in argv[:2]) else None


def main(argv=None) -> None:
    import signal

    cli.node_cli("mission_coordinator", "Allocates the goals, starts the AUVs' planning, tracks them, reports.",
                 codes=cli.exit_codes((cli.EXIT_OK, "every goal was achieved (or shut down from outside)"),
                                      (cli.EXIT_FAILED, "the mission ended with some goal not achieved"),
                                      (cli.EXIT_BAD_INPUT, "bad parameters or mission file (the message names "
                                                           "the parameter, or FILE:LINE: field)")))
    init_node("mission_coordinator")
    try:
        cfg = CoordinatorConfig.from_params(lambda n, d: rospy.get_param("~" + n, d))
        mission = load_mission(cfg.mission)
        domain = read_domain(cfg.domain_path)
        node = MissionCoordinatorNode(cfg, mission, domain)
    except (CoordinatorConfigError, MissionError, PddlError, OSError, ResumeRefused) as exc:
        msg = "mission_coordinator: %s" % exc
        rospy.logfatal(msg)
        sys.stderr.write(msg + "\n")
        sys.stderr.flush()
        emit_stdout("[mission] ERROR: %s" % exc)
        sys.exit(EXIT_BAD_MISSION)
    emit_stdout("[mission] %s: %d vehicles, %d goals, %d waypoints (%s)"
                % (mission.name, len(mission.vehicles), len(mission.goals), len(mission.waypoints), cfg.mission))
    code = node.run()
    if cfg.exit_when_done:
        pid = launcher_pid()
        if pid is not None:
            # end the whole launch as Ctrl-C would (quietly), rather than die as its
            # required node; roslaunch then stops this node too
            emit_stdout("[mission] mission over: stopping the launch")
            os.kill(pid, signal.SIGINT)
            rospy.spin()
        rospy.signal_shutdown("mission done")
        sys.exit(code)
    rospy.spin()
