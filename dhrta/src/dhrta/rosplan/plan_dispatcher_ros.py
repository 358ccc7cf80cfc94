"""``plan_dispatcher`` node: dispatches the last parsed plan (core: :mod:`.dispatcher`).

Parameters: ``~domain_path`` (required), ``~knowledge_base`` (default
``knowledge_base``), ``~plan_topic`` (default ``parsing_interface/complete_plan``),
``~robot_type`` (default ``auv``: an action's robot is its first parameter of that
type), ``~speed_factor`` (plan seconds per ROS-clock second, default 1; the
simulator's speed-up), ``~action_timeout_factor`` (default 3; 0 = off) and
``~action_timeout_slack`` (s), ``~poll`` (s), ``~wait_for_plan`` (s).

Services: ``~dispatch_plan`` (DispatchService; blocks until the plan ends, as
ROSPlan's; success = every action achieved, goal_achieved = and the knowledge
base's goals hold; a plan is dispatched at most once) and ``~cancel_dispatch``
(std_srvs/Empty). Topics: ``~action_dispatch`` (ActionDispatch out; a dispatch
named ``cancel_action`` asks an executor to stop that action, as ROSPlan) and
``~action_feedback`` (ActionFeedback in). Effects of executed actions go to the
knowledge base through its ``update_array`` service, so it stays their one owner.

Time: on the simulator's clock (``/use_sim_time``) the node waits for feedback or
for /clock to reach the next action's time, never polls, and takes part in
auv_sim's lock-step handshake (:mod:`dhrta.util.lockstep`): it reports the next
action's time as its wake time and every feedback, dispatch and dispatch_plan
call as a work message, so the simulator stops when an action is due and goes on
only once the dispatcher has sent it.
"""
from __future__ import annotations

import sys
import threading
from typing import Dict, List, Optional

import rospy
from dhrta_msgs.msg import ActionDispatch, ActionFeedback, CompletePlan
from dhrta_msgs.srv import DispatchService, DispatchServiceResponse
from std_srvs.srv import Empty, EmptyResponse

from dhrta.pddl.parser import read_domain
from dhrta.pddl.sexpr import PddlError
from dhrta.rosplan.config import ConfigError, DispatcherConfig
from dhrta.rosplan.convert_ros import dispatch_to_msg, msg_to_dispatch
from dhrta.rosplan.dispatcher import Dispatcher
from dhrta.rosplan.kb import KnowledgeError, ground_effects
from dhrta.rosplan.kb_client_ros import KnowledgeBaseClient, KnowledgeBaseUnavailable, RemoteStateView
from dhrta.rosplan.plan_parser import Dispatch
from dhrta.util import lockstep_ros
from dhrta.util import cli
from dhrta.util.node_init_ros import init_node


def robot_selector(domain, robot_type: str):
    """``action -> robot``: the value of its first parameter of ``robot_type``."""
    def robot_of(a: Dispatch) -> Optional[str]:
        act = domain.action(a.name)
        if act is not None:
            for (_, ptype), (_, value) in zip(act.params, a.parameters):
                if domain.is_subtype(ptype, robot_type):
                    return value
        return None
    return robot_of


class PlanDispatcherNode:
    def __init__(self, cfg: DispatcherConfig, domain):
        self.cfg = cfg
        self.domain = domain
        self.kb = KnowledgeBaseClient(cfg.knowledge_base, cfg.service_timeout)
        self.robot_of = robot_selector(domain, cfg.robot_type)
        self.lock = threading.RLock()           # guards the core
        self.plan_cond = threading.Condition()  # guards plan/fresh
        self.wake = threading.Event()
        self.dispatching = threading.Lock()     # one dispatch_plan at a time
        self.plan: Optional[List[Dispatch]] = None
        self.fresh = False
        self.core: Optional[Dispatcher] = None
        # earlier plans whose actions still run (after a failure or a cancel): their
        # feedback still applies the effects to the KB
        self.old: Dict[int, Dispatcher] = {}
        self.pub = None
        self.subs = []
        self.services = []
        self.looping = False                    # a dispatch loop runs (it settles the handshake)
        self.ls = None
        self.ch = {}

    def advertise(self) -> None:
        self.pub = rospy.Publisher("~action_dispatch", ActionDispatch, queue_size=100)
        self.subs.append(rospy.Subscriber(self.cfg.plan_topic, CompletePlan, self.on_plan, queue_size=1))
        self.subs.append(rospy.Subscriber("~action_feedback", ActionFeedback, self.on_feedback, queue_size=100))
        self.services.append(rospy.Service("~dispatch_plan", DispatchService, self.on_dispatch))
        self.services.append(rospy.Service("~cancel_dispatch", Empty, self.on_cancel))
        srv = rospy.resolve_name("~dispatch_plan")
        self.ch = {"dispatch": self.pub.resolved_name, "feedback": self.subs[1].resolved_name,
                   "request": srv + "/request", "response": srv + "/response"}
        self.ls = lockstep_ros.make()
        self.ls.declare([self.ch["feedback"], self.ch["request"]])
        self.clock_watch = lockstep_ros.ClockWatch()
        self.clock_watch.add(self.on_clock)

    def on_clock(self, now: float) -> None:
        w = self.ls.wake
        if w > 0 and now >= w - 1e-6:
            self.wake.set()

    # -- inputs ------------------------------------------------------------------------
    def on_plan(self, msg: CompletePlan) -> None:
        with self.plan_cond:
            self.plan = [msg_to_dispatch(m) for m in msg.plan]
            self.fresh = True
            self.plan_cond.notify_all()

    def on_feedback(self, msg: ActionFeedback) -> None:
        info = "; ".join("%s=%s" % (kv.key, kv.value) for kv in msg.information)
        with self.lock:
            core = self.core
            if core is None or core.plan_id != msg.plan_id:
                core = self.old.get(msg.plan_id)
            if core is None or not core.feedback(msg.action_id, msg.status, plan_id=msg.plan_id, info=info):
                rospy.logwarn("feedback %d for action %d of plan %d ignored", msg.status, msg.action_id,
                              msg.plan_id)
            elif core is not self.core and not core.running():
                del self.old[core.plan_id]
            self.ls.receive(self.ch["feedback"])
            if not self.looping:
                self.ls.settle(stamp=rospy.get_time())
        self.wake.set()

    def apply_effects(self, a: Dispatch, when: str):
        try:
            updates = ground_effects(self.domain, a.name, list(a.args), when, a.duration,
                                     RemoteStateView(self.kb))
            return self.kb.update_array(updates)
        except (KnowledgeError, KnowledgeBaseUnavailable) as exc:
            return False, str(exc)

    def goal_check(self) -> bool:
        try:
            return self.kb.goals_achieved()
        except KnowledgeBaseUnavailable as exc:
            rospy.logerr("cannot check the goals: %s", exc)
            return False

    def clock(self) -> float:
        return rospy.get_time() * self.cfg.speed_factor

    def send(self, a: Dispatch) -> None:
        rospy.loginfo("dispatch %d %s (planned %.2f, now %.2f)", a.action_id, a.pddl(), a.dispatch_time,
                      self.core.now() if self.core else 0.0)
        self.ls.sending(self.ch["dispatch"])
        self.pub.publish(dispatch_to_msg(a))

    def send_cancel(self, a: Dispatch) -> None:
        m = dispatch_to_msg(a)
        m.name = "cancel_action"
        self.ls.sending(self.ch["dispatch"])
        self.pub.publish(m)

    def wait(self, dt: Optional[float]) -> bool:
        """Wait for feedback, a cancel, or (``dt`` plan seconds) the next action's time.
        On sim time the clock cannot pass that time before this node has settled, so
        the wall bound only re-checks shutdown; on wall time it is the timer."""
        if rospy.is_shutdown():
            return False
        if lockstep_ros.sim_time():
            self.wake.wait(1.0)
        else:
            real = self.cfg.poll if dt is None else max(0.001, min(dt / self.cfg.speed_factor, self.cfg.poll))
            self.wake.wait(real)
        self.wake.clear()
        return not rospy.is_shutdown()

    # -- services --------------------------------------------------------------------
    def on_dispatch(self, _req):
        self.ls.receive(self.ch["request"])
        if not self.dispatching.acquire(blocking=False):
            self.ls.settle(sending=self.ch["response"])
            return DispatchServiceResponse(success=False, goal_achieved=False, message="already dispatching")
        try:
            res = self._dispatch()
        finally:
            with self.lock:
                self.looping = False
            self.dispatching.release()
        return res

    def _dispatch(self):
        with self.plan_cond:
            if not self.fresh:
                self.plan_cond.wait_for(lambda: self.fresh, timeout=self.cfg.wait_for_plan)
            if not self.fresh:
                why = ("no plan received on %s" % self.subs[0].resolved_name if self.plan is None
                       else "the last plan was dispatched already; parse a new one")
                rospy.logerr("dispatch_plan: %s", why)
                self.ls.settle(sending=self.ch["response"])
                return DispatchServiceResponse(success=False, goal_achieved=False, message=why)
            plan, self.fresh = self.plan, False
        if not lockstep_ros.wait_for_clock():
            rospy.logwarn("no /clock within 10 s: dispatching on ROS time %.3f", rospy.get_time())
        self.wait_for_executor()
        with self.lock:
            if self.core is not None and self.core.running():
                self.old[self.core.plan_id] = self.core
            self.core = core = Dispatcher(
                plan, self.clock, self.send, apply_effects=self.apply_effects, on_cancel=self.send_cancel,
                robot_of=self.robot_of, goal_check=self.goal_check, timeout_factor=self.cfg.timeout_factor,
                timeout_slack=self.cfg.timeout_slack, log=rospy.logdebug)
            rospy.loginfo("dispatching plan %d: %d actions", core.plan_id, len(plan))
            self.looping = True
            snap = self.ls.snapshot()
            core.start()
        while True:
            with self.lock:
                if not core.finished:
                    core.step()
                if core.finished:
                    break
                due = core.next_due()
                # reacted to all in snap; the clock may run on to the next action's time
                self.ls.settle(snap, stamp=rospy.get_time(),
                               wake=0.0 if due is None else rospy.get_time() + due / self.cfg.speed_factor)
            if not self.wait(due):
                with self.lock:
                    core.cancel("node shutting down")
            with self.lock:
                snap = self.ls.snapshot()
        res = core.result
        with self.lock:
            self.looping = False
            self.ls.settle(snap, stamp=rospy.get_time(), wake=0.0, sending=self.ch["response"])
        (rospy.loginfo if res.success else rospy.logerr)("plan %d: %s", core.plan_id, res.message)
        return DispatchServiceResponse(success=res.success, goal_achieved=res.goal_achieved, message=res.message)

    def wait_for_executor(self, timeout: float = 5.0) -> None:
        """Just after start-up the executor may not have connected to
        ``~action_dispatch`` yet, and a dispatch published then is lost (the
        action would never run): wait (wall ``timeout`` s at most) for a
        subscriber named ``*action_executor``."""
        import time
        end = time.monotonic() + timeout
        while time.monotonic() < end and not rospy.is_shutdown():
            conns = getattr(self.pub.impl, "connections", [])
            if any(str(getattr(c, "endpoint_id", "")).endswith("action_executor") for c in conns):
                return
            time.sleep(0.05)
        rospy.logwarn("no action executor subscribed to %s yet; dispatching anyway", self.pub.resolved_name)

    def on_cancel(self, _req):
        with self.lock:
            if self.core is not None and not self.core.finished:
                self.core.cancel("cancelled by cancel_dispatch")
                rospy.logwarn("dispatch cancelled")
        self.wake.set()
        return EmptyResponse()


def main() -> None:
    cli.node_cli("plan_dispatcher", "One AUV's ROSPlan-style plan dispatcher: the actions in time order.")
    init_node("plan_dispatcher")
    try:
        cfg = DispatcherConfig.from_params(lambda n, d: rospy.get_param("~" + n, d), rospy.get_namespace())
        domain = read_domain(cfg.domain_path)
        if cfg.robot_type != "object" and cfg.robot_type not in domain.types:
            raise ConfigError("parameter ~robot_type: %r is not a type of domain %s" % (cfg.robot_type, domain.name))
    except (ConfigError, PddlError) as exc:
        rospy.logfatal("plan_dispatcher: %s", exc)
        sys.stderr.write("plan_dispatcher: %s\n" % exc)
        sys.exit(cli.EXIT_BAD_INPUT)
    node = PlanDispatcherNode(cfg, domain)
    node.advertise()
    rospy.loginfo("plan dispatcher: plans from %s, speed factor %g", node.subs[0].resolved_name, cfg.speed_factor)
    rospy.spin()
