"""``action_executor`` node: runs one AUV's dispatched PDDL actions in auv_sim.

Core (no ROS): :mod:`dhrta.execution.executor` (action -> simulator request table, config).

Runs in the AUV's namespace (``/auv1/action_executor``). Parameters (private, read
once): ``~mission`` (or ``/mission_file``; the mission YAML with the waypoints),
``~robot`` (default: the last namespace component), ``~action_map`` (rules merged
over the defaults for pddl/dhrta_auv.pddl, see :mod:`dhrta.execution.executor`),
``~dispatch_topic`` / ``~feedback_topic`` (default
``plan_dispatcher/action_dispatch`` / ``plan_dispatcher/action_feedback``, relative
to the namespace), ``~plan_path_service`` (``/navigation/plan_path``),
``~speed_factor`` (sim s per wall s, to bound waits), ``~timeout_factor``,
``~timeout_slack``, ``~server_timeout`` (wall s), ``~plan_time_budget``,
``~acceptance_radius``, ``~close_acceptance`` (acceptance radius of the second,
closer approach when a valve is just out of reach at its waypoint; default 0.5 m),
``~running_file`` (where the running action is kept: an executor respawned after
a crash reports that action ACTION_FAILED, so its robot replans; "" = not kept).

Feedback: ACTION_ENABLED once the simulator runs the task, ACTION_SUCCEEDED_TO_GOAL_STATE when it
succeeded, ACTION_FAILED with ``information`` ``reason=...`` (simulator refusal or
abort, unreachable waypoint, unknown action, timeout, cancel). Actions of another
robot are ignored; a (plan_id, action_id) runs at most once. Actions run one after
another on a worker thread (a vehicle does one thing at a time; a newer action
preempts the running one), so the ROS callbacks never block.

Time: on the simulator's clock (``/use_sim_time``) a simulator task times out
after ``timeout_factor`` x its expected duration + ``timeout_slack`` mission
seconds, checked on /clock; waits are woken by the events they wait for, never by
polling. The node takes part in auv_sim's lock-step handshake
(:mod:`dhrta.util.lockstep`): a dispatch counts as handled once its simulator goal
runs (or its feedback went out), a simulator result once its feedback went out.
On wall time (no ``/use_sim_time``) the bounds are wall seconds scaled by
``~speed_factor``, as before.
"""
from __future__ import annotations

import math
import queue
import sys
import threading
import time
from typing import Optional, Tuple

import rospy
from actionlib.action_client import ActionClient, CommState
from actionlib_msgs.msg import GoalStatus
from diagnostic_msgs.msg import KeyValue
from dhrta_msgs.msg import (ActionDispatch, ActionFeedback, FollowPathAction, FollowPathGoal, PerformActionAction,
                            PerformActionGoal)
from dhrta_msgs.srv import PlanPath, PlanPathRequest
from geometry_msgs.msg import Pose
from nav_msgs.msg import Odometry

from dhrta.execution.executor import (ActionTable, DispatchLedger, ExecutorConfig, MappingError, NavigateRequest, PerformRequest,
                       RunningRecord, feedback_info, goal_yaw, load_mission, out_of_reach, wall_bound,
                       yaw_of_quaternion)
from dhrta.util import lockstep_ros
from dhrta.util import cli
from dhrta.util.node_init_ros import init_node

POLL = 0.02  # wall s (only waiting for a server at start-up)
ORIGIN_SNAP = 5.0  # m: plan from the plan's waypoint when the vehicle is this close to it
FRESH_WAIT = 2.0  # wall s to wait for a pose newer than the action
STATE_NAMES = {getattr(GoalStatus, n): n.lower() for n in ("PENDING", "ACTIVE", "PREEMPTED", "SUCCEEDED", "ABORTED",
                                                           "REJECTED", "PREEMPTING", "RECALLING", "RECALLED", "LOST")}


class Job:
    def __init__(self, msg: ActionDispatch):
        self.msg = msg
        self.key = (msg.plan_id, msg.action_id)
        self.stop = threading.Event()
        self.kick = threading.Event()      # wakes the job's wait: stop, result, deadline
        self.stop_reason = ""
        self.enabled = False
        self.running = False               # its simulator goal runs: the executor waits on the sim
        self.deadline = None               # ROS time (sim time) the running goal times out at
        self.finished_at = None            # the simulator's stamp of its last goal's result

    def cancel(self, reason: str) -> None:
        if not self.stop.is_set():
            self.stop_reason = reason
            self.stop.set()
            self.kick.set()

    def describe(self) -> str:
        return "%d/%d %s(%s)" % (self.msg.plan_id, self.msg.action_id, self.msg.name,
                                 " ".join(kv.value for kv in self.msg.parameters))


class ActionExecutorNode:
    def __init__(self, cfg: ExecutorConfig, table: ActionTable):
        self.cfg = cfg
        self.table = table
        self.ledger = DispatchLedger()
        self.record = RunningRecord(cfg.running_file, str(rospy.get_param("/run_id", "")))
        self.lock = threading.Lock()
        self.jobs: "queue.Queue[Optional[Job]]" = queue.Queue()
        self.current: Optional[Job] = None
        self.queued = {}
        self.plan_proxy = None   # persistent /navigation/plan_path connection, made on first use
        self.pose: Optional[Odometry] = None
        self.pose_event = threading.Event()
        self.ls = None
        self.ch = {}
        self.sim_time = False
        self.pub = None
        self.sub = None
        self.pose_sub = None
        self.follow = None
        self.perform = None
        self.worker = None

    # -- set-up --------------------------------------------------------------------
    def start(self) -> None:
        self.pub = rospy.Publisher(self.cfg.feedback_topic, ActionFeedback, queue_size=100)
        self.sim_time = lockstep_ros.sim_time()
        self.ch = {"dispatch": rospy.resolve_name(self.cfg.dispatch_topic), "feedback": self.pub.resolved_name,
                   "follow": rospy.resolve_name(self.cfg.follow_path_action) + "/result",
                   "perform": rospy.resolve_name(self.cfg.perform_action_action) + "/result"}
        self.ls = lockstep_ros.make()
        self.ls.declare([self.ch["dispatch"], self.ch["follow"], self.ch["perform"]])
        self.clock_watch = lockstep_ros.ClockWatch()
        self.clock_watch.add(self.on_clock)
        # actionlib's ActionClient, not SimpleActionClient: the simple client drops a
        # result that arrives before send_goal returns ("a goal handle that we're not
        # tracking"), which a fast-as-possible simulator does
        self.follow = ActionClient(self.cfg.follow_path_action, FollowPathAction)
        self.perform = ActionClient(self.cfg.perform_action_action, PerformActionAction)
        self.pose_sub = rospy.Subscriber(self.cfg.pose_topic, Odometry, self.on_pose, queue_size=1)
        self.worker = threading.Thread(target=self.work, name="action_executor", daemon=True)
        self.worker.start()
        self.sub = rospy.Subscriber(self.cfg.dispatch_topic, ActionDispatch, self.on_dispatch, queue_size=100)
        rospy.on_shutdown(self.shutdown)
        left = self.record.interrupted()
        if left is not None:
            threading.Thread(target=self.report_interrupted, args=(left,), name="interrupted", daemon=True).start()

    def report_interrupted(self, rec: dict) -> None:
        """The previous process died running ``rec``'s action: report it failed (once
        the dispatcher listens, wall-bounded), so its robot replans instead of waiting."""
        msg = ActionDispatch(plan_id=rec["plan_id"], action_id=rec["action_id"], name=rec["name"],
                             parameters=[KeyValue(key=str(kv[0]), value=str(kv[1]))
                                         for kv in rec.get("parameters") or [] if len(kv) == 2])
        job = Job(msg)
        deadline = time.monotonic() + self.cfg.server_timeout
        while self.pub.get_num_connections() == 0 and time.monotonic() < deadline and not rospy.is_shutdown():
            time.sleep(POLL)
        self.fail(job, "the action executor restarted while running it (its previous process died)")
        self.record.clear()
        self.settle()

    def shutdown(self) -> None:
        with self.lock:
            if self.current is not None:
                self.current.cancel("executor shutting down")
        self.jobs.put(None)

    # -- inputs (never block) ----------------------------------------------------------
    def on_pose(self, msg: Odometry) -> None:
        self.pose = msg
        self.pose_event.set()

    def on_clock(self, now: float) -> None:
        job = self.current
        if job is not None and job.deadline is not None and now >= job.deadline:
            job.kick.set()

    def settle(self) -> None:
        """Tell the simulator this executor has reacted to all it got, when it has:
        nothing queued and the current job (if any) waits on a running simulator goal.
        ``queued`` (not the queue): the worker takes a job off the queue before it makes
        it current, and in between the queue is empty and nothing is current; settling
        then let the clock run on (tens of mission seconds in fast mode) before the
        job's goal reached the simulator. ``queued`` loses the job under the lock that
        makes it current."""
        with self.lock:
            job = self.current
            if not self.queued and (job is None or (job.running and not job.stop.is_set())):
                self.ls.settle(stamp=rospy.get_time())

    def on_dispatch(self, msg: ActionDispatch) -> None:
        try:
            self._on_dispatch(msg)
        finally:
            with self.lock:
                self.ls.receive(self.ch["dispatch"])
            self.settle()

    def _on_dispatch(self, msg: ActionDispatch) -> None:
        params = [(kv.key, kv.value) for kv in msg.parameters]
        if msg.name == "cancel_action":
            self.on_cancel(msg)
            return
        robot = self.table.robot_of(msg.name, params)
        if robot is None:
            # unknown action (or no robot parameter): ours if it names us anywhere
            if self.cfg.robot not in [v for _, v in params]:
                rospy.logdebug("ignoring %s: not for %s", msg.name, self.cfg.robot)
                return
        elif robot != self.cfg.robot:
            rospy.logdebug("ignoring %s for %s", msg.name, robot)
            return
        with self.lock:
            if not self.ledger.accept(msg.plan_id, msg.action_id):
                rospy.logwarn("action %d of plan %d (%s) was dispatched before: not executed again",
                              msg.action_id, msg.plan_id, msg.name)
                return
            job = Job(msg)
            if self.current is not None:
                self.current.cancel("preempted by action %d of plan %d (%s)" % (msg.action_id, msg.plan_id,
                                                                                 msg.name))
            self.queued[job.key] = job
            self.jobs.put(job)

    def on_cancel(self, msg: ActionDispatch) -> None:
        key = (msg.plan_id, msg.action_id)
        with self.lock:
            job = self.current if self.current is not None and self.current.key == key else self.queued.get(key)
            if job is not None:
                job.cancel("cancelled by the dispatcher")
                rospy.loginfo("cancel %s", job.describe())

    # -- feedback ----------------------------------------------------------------------
    def feedback(self, job: Job, status: int, info=(), at: Optional[float] = None) -> None:
        """Publish feedback; its ``time`` entry is when it happened (ROS s): ``at`` (the
        simulator's stamp of the result) or now."""
        t = rospy.get_time() if at is None else at
        self.ls.sending(self.ch["feedback"])
        self.pub.publish(ActionFeedback(action_id=job.msg.action_id, plan_id=job.msg.plan_id, status=status,
                                        information=[KeyValue(key=k, value=v) for k, v in info]
                                        + [KeyValue(key="time", value="%.3f" % t)]))

    def enable(self, job: Job) -> None:
        if not job.enabled:
            job.enabled = True
            self.feedback(job, ActionFeedback.ACTION_ENABLED)

    def fail(self, job: Job, reason: str, request=None) -> None:
        rospy.logwarn("action %s failed: %s", job.describe(), reason)
        self.feedback(job, ActionFeedback.ACTION_FAILED, feedback_info(reason, request), job.finished_at)

    def achieve(self, job: Job, message: str, request=None) -> None:
        self.enable(job)
        rospy.loginfo("action %s achieved: %s", job.describe(), message)
        self.feedback(job, ActionFeedback.ACTION_SUCCEEDED_TO_GOAL_STATE, feedback_info("", request, [("result", message)]),
                      job.finished_at)

    # -- worker ------------------------------------------------------------------------
    def work(self) -> None:
        while True:
            self.settle()
            job = self.jobs.get()
            if job is None:
                return
            with self.lock:
                self.queued.pop(job.key, None)
                self.current = job
            try:
                self.record.start(job.msg.plan_id, job.msg.action_id, job.msg.name,
                                  [(kv.key, kv.value) for kv in job.msg.parameters])
            except OSError as exc:
                rospy.logwarn("cannot record the running action in %s: %s", self.record.path, exc)
            try:
                self.run(job)
            except Exception as exc:  # a bug must not kill the worker: report the action failed
                rospy.logerr("action %s: executor error: %r", job.describe(), exc)
                self.fail(job, "executor error: %r" % (exc,))
            finally:
                self.record.clear()      # its feedback went out
                with self.lock:
                    self.current = None

    def run(self, job: Job) -> None:
        if job.stop.is_set():
            self.fail(job, job.stop_reason)
            return
        lockstep_ros.wait_for_clock()   # its times (feedback, deadlines) are the simulator's
        m = job.msg
        try:
            req = self.table.request(m.name, [(kv.key, kv.value) for kv in m.parameters], m.duration)
        except MappingError as exc:
            self.fail(job, str(exc))
            return
        rospy.loginfo("execute %s -> %s", job.describe(), req)
        if isinstance(req, NavigateRequest):
            ok, msg = self.go_to(job, req.destination, req.position, req.planned_duration,
                                 self.cfg.acceptance_radius, req.origin)
        else:
            ok, msg = self.act(job, req)
            if not ok and req.approach is not None and out_of_reach(msg) and not job.stop.is_set():
                # arrived within the acceptance radius but just out of the structure's reach
                wp, pos = req.approach
                rospy.loginfo("%s: %s; closing in on %s and trying again", job.describe(), msg, wp)
                ok2, msg2 = self.go_to(job, wp, pos, 0.0, self.cfg.close_acceptance)
                if ok2:
                    ok, msg = self.act(job, req)
                else:
                    msg = "%s (closing in on %s failed: %s)" % (msg, wp, msg2)
        if ok:
            self.achieve(job, msg, req)
        else:
            self.fail(job, msg, req)

    def act(self, job: Job, req: PerformRequest) -> Tuple[bool, str]:
        goal = PerformActionGoal(action_type=req.action_type, target=req.target, argument=req.argument,
                                 duration=req.duration)
        # recharge until full (duration 0): no planned time to bound it by; the domain's 60 s
        expected = req.duration if req.duration > 0 else max(float(job.msg.duration), 60.0)
        return self.drive(job, self.perform, self.cfg.perform_action_action, goal, expected)

    def wait_pose(self, job: Job) -> Optional[Odometry]:
        """A pose published after now: pose_gt comes at ~10 wall Hz, which at a high
        speed factor is tens of simulated metres, so the last one may be stale
        (the vehicle stopped since). Falls back to the last pose after FRESH_WAIT."""
        since = rospy.get_rostime()
        start = time.monotonic()
        deadline = start + self.cfg.server_timeout
        while time.monotonic() < deadline and not job.stop.is_set() and not rospy.is_shutdown():
            self.pose_event.clear()
            p = self.pose
            if p is not None and (p.header.stamp >= since or time.monotonic() - start > FRESH_WAIT):
                return p
            self.pose_event.wait(FRESH_WAIT if p is None else max(0.0, FRESH_WAIT - (time.monotonic() - start)))
        return self.pose

    def go_to(self, job: Job, name: str, position, planned: float, acceptance: float,
              origin=None) -> Tuple[bool, str]:
        """Plan a path from the current pose to ``position`` and follow it; from
        ``origin`` (the plan's waypoint) instead when the vehicle is within
        ORIGIN_SNAP of it, so the path is the one the plan's costs were computed for
        (from a pose a metre off it may have to go round a structure)."""
        odom = self.wait_pose(job)
        if job.stop.is_set():
            return False, job.stop_reason
        if odom is None:
            return False, "no pose of %s on %s within %.0f s" % (self.cfg.robot, self.cfg.pose_topic,
                                                                  self.cfg.server_timeout)
        start = odom.pose.pose
        q = start.orientation
        yaw = goal_yaw((start.position.x, start.position.y, start.position.z), position,
                       yaw_of_quaternion(q.x, q.y, q.z, q.w))
        goal = Pose()
        goal.position.x, goal.position.y, goal.position.z = position
        goal.orientation.z, goal.orientation.w = math.sin(yaw / 2.0), math.cos(yaw / 2.0)
        # leave heading for the goal, as the plan's distance matrix assumes (Navigator::
        # distanceMatrix): the hover-capable vehicle turns towards it first instead of
        # flying a Dubins loop that the plan never counted (on short hops between a
        # structure's waypoints that loop was several times the planned duration)
        start = Pose(position=start.position, orientation=goal.orientation)
        if origin is not None and math.dist(origin, (start.position.x, start.position.y, start.position.z)) \
                <= ORIGIN_SNAP:
            start.position.x, start.position.y, start.position.z = origin
            yaw = goal_yaw(origin, position, yaw)
            goal.orientation.z, goal.orientation.w = math.sin(yaw / 2.0), math.cos(yaw / 2.0)
            start.orientation = goal.orientation
        try:
            res = self.plan_path(PlanPathRequest(vehicle=self.cfg.robot, start=start, goal=goal,
                                                 time_budget=self.cfg.plan_time_budget))
        except rospy.ROSException as exc:
            return False, "navigation service %s unavailable: %s" % (self.cfg.plan_path_service, exc)
        except rospy.ServiceException as exc:
            return False, "navigation service %s failed: %s" % (self.cfg.plan_path_service, exc)
        if not res.success:
            return False, "no path to %s: %s" % (name, res.message)
        if job.stop.is_set():
            return False, job.stop_reason
        expected = max(planned, res.duration if res.duration > 0 else 0.0)
        return self.drive(job, self.follow, self.cfg.follow_path_action,
                          FollowPathGoal(path=res.path, acceptance_radius=acceptance), expected)

    def plan_path(self, req):
        """One plan_path call on a kept connection (a call on a new one costs two
        master look-ups and a connection, while the lock-step clock waits). A
        failure on a kept connection (the navigation node restarted) is retried
        once on a new one: planning a path changes nothing, so a retry is safe."""
        for attempt in (0, 1):
            fresh = self.plan_proxy is None
            if fresh:
                rospy.wait_for_service(self.cfg.plan_path_service, timeout=self.cfg.server_timeout)  # wall time
                self.plan_proxy = rospy.ServiceProxy(self.cfg.plan_path_service, PlanPath, persistent=True)
            try:
                return self.plan_proxy(req)
            except (rospy.ServiceException, rospy.ROSException):
                self.plan_proxy.close()
                self.plan_proxy = None
                if fresh or attempt:
                    raise
        raise AssertionError("unreachable")

    @staticmethod
    def server_connected(client) -> bool:
        """The server's goal, cancel, status and result topics are connected.
        Not actionlib's wait_for_server: it waits for a periodic status message,
        which the C++ server sends on a ROS-time timer -- never while the
        lock-step clock stands still."""
        return (client.pub_goal.get_num_connections() > 0 and client.pub_cancel.get_num_connections() > 0
                and client.status_sub.get_num_connections() > 0 and client.result_sub.get_num_connections() > 0)

    def wait_server(self, client) -> bool:
        """Start-up only: wait (wall-bounded) until the simulator's server is connected."""
        deadline = time.monotonic() + self.cfg.server_timeout
        while not rospy.is_shutdown():
            if self.server_connected(client):
                return True
            if time.monotonic() >= deadline:
                return False
            time.sleep(POLL)
        return False

    def drive(self, job: Job, client, name: str, goal, expected: float) -> Tuple[bool, str]:
        """Send one goal to a simulator action server and wait (bounded by wall time)
        for its result; ACTION_ENABLED goes out when the simulator runs it."""
        if not self.wait_server(client):
            return False, "simulator action server %s not available within %.0f s" % (name, self.cfg.server_timeout)
        done = threading.Event()
        out = {}

        result_ch = self.ch["follow"] if client is self.follow else self.ch["perform"]
        seen_done = []

        def on_transition(handle):  # runs on actionlib's threads, maybe before send_goal returns
            st = handle.get_comm_state()
            if st in (CommState.ACTIVE, CommState.PREEMPTING):
                self.enable(job)
                if not done.is_set():
                    job.running = True
                    self.settle()
            elif st == CommState.DONE and not seen_done:
                seen_done.append(True)
                with self.lock:
                    job.running = False
                    self.ls.receive(result_ch)   # settled once its feedback went out
                out["state"], out["result"] = handle.get_goal_status(), handle.get_result()
                res_msg = getattr(handle.comm_state_machine, "latest_result", None)
                if res_msg is not None and res_msg.header.stamp.to_sec() > 0:
                    job.finished_at = res_msg.header.stamp.to_sec()
                done.set()
                job.kick.set()

        if self.sim_time:
            bound = self.cfg.timeout_slack + self.cfg.timeout_factor * max(0.0, expected)
            job.deadline = rospy.get_time() + bound
            unit = "s of mission time"
        else:
            bound = wall_bound(expected, self.cfg.speed_factor, self.cfg.timeout_factor, self.cfg.timeout_slack)
            wall_deadline = time.monotonic() + bound
            unit = "s (wall)"
        gh = client.send_goal(goal, transition_cb=on_transition)  # held: actionlib keeps a weak reference
        why = ""
        while not done.is_set():
            # woken by the result, a stop, or /clock passing the deadline; the wall bound
            # only re-checks shutdown (on wall time it is the timer)
            job.kick.wait(1.0 if self.sim_time else POLL)
            job.kick.clear()
            if done.is_set():
                break
            if job.stop.is_set():
                why = job.stop_reason
            elif rospy.is_shutdown():
                why = "executor shutting down"
            elif (rospy.get_time() >= job.deadline) if self.sim_time else (time.monotonic() >= wall_deadline):
                why = "no result from %s within %.1f %s" % (name, bound, unit)
            if why:
                job.running = False
                job.deadline = None
                gh.cancel()
                done.wait(min(5.0, self.cfg.server_timeout))
                return False, why
        job.deadline = None
        state, result = out["state"], out.get("result")
        if state == GoalStatus.SUCCEEDED and result is not None and result.success:
            return True, result.message
        msg = (result.message if result is not None and result.message else
               "goal %s by the simulator" % STATE_NAMES.get(state, str(state)))
        return False, "%s: %s" % (name.rsplit("/", 1)[-1], msg)


def main() -> None:
    cli.node_cli("action_executor", "One AUV's action executor: runs the dispatched actions on the simulator.")
    init_node("action_executor")
    try:
        cfg = ExecutorConfig.from_params(lambda n, d: rospy.get_param("~" + n, d), rospy.get_namespace(),
                                         rospy.get_param)
        table = ActionTable.from_config(cfg.action_map, *load_mission(cfg.mission))
    except MappingError as exc:
        rospy.logfatal("action_executor: %s", exc)
        sys.stderr.write("action_executor: %s\n" % exc)
        sys.exit(cli.EXIT_BAD_INPUT)
    node = ActionExecutorNode(cfg, table)
    node.start()
    rospy.loginfo("action executor of %s: dispatches on %s, %d waypoints, actions %s", cfg.robot,
                  node.sub.resolved_name, len(table.waypoints), ", ".join(sorted(table.rules)))
    rospy.spin()
