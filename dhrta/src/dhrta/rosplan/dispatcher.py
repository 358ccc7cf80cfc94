"""Plan dispatcher core (no ROS inside): starts each action when it is due.

Timing rule. Plan time ``t`` is ``clock() - t0`` (``t0``: when :meth:`Dispatcher.start`
ran; the clock is injected, e.g. ROS time times a speed factor). Action ``A`` is
dispatched as soon as all of these hold:

1. ``t >= A.dispatch_time`` (the plan's own start time: concurrent actions overlap);
2. every action of the same robot that the plan has *finish* before ``A`` starts
   (``B.dispatch_time + B.duration <= A.dispatch_time``) has been reported
   ACHIEVED — so an action whose predecessor is late waits for it, instead of
   starting on a state the plan did not expect; actions the plan overlaps with
   ``A`` do not hold it back;
3. every action of the same robot planned to start before ``A`` has been
   dispatched (a robot's actions go out in plan order).

"Same robot" is ``robot_of(action)`` (by default: every action of the plan belongs to
one robot, right for a per-AUV plan). A late action does not shift the later ones
that do not depend on it; they keep their plan times.

Feedback (ROSPlan's ActionFeedback codes): ENABLED applies the action's ``at start``
effects, ACHIEVED its ``at end`` effects (and the start ones if ENABLED never came)
through the injected ``apply_effects`` — so the knowledge base learns what was
executed; a failed action whose start effects were applied gets
``apply_effects(action, "failed")`` (release its locks, see
:func:`.kb.ground_effects`), so the robot can replan from the state it is in. FAILED or PRECONDITION_FALSE (or an action running longer than
``timeout_factor * duration + timeout_slack``, when set) ends the dispatch with a
failure naming the action; nothing more is dispatched, actions still running keep
being tracked (their effects still reach the knowledge base). No action is ever
dispatched twice. :meth:`cancel` stops the dispatch and asks the executors of the
running actions to stop (``on_cancel``).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Dict, List, Optional, Sequence, Tuple

from dhrta.rosplan.plan_parser import Dispatch

__all__ = ["ACTION_ENABLED", "ACTION_DISPATCHED_TO_GOAL_STATE", "ACTION_SUCCEEDED_TO_GOAL_STATE",
           "ACTION_DISPATCHED_TO_START_STATE", "ACTION_SUCCEEDED_TO_START_STATE",
           "ACTION_FAILED", "ACTION_PRECONDITION_FALSE", "DispatchResult", "Dispatcher",
           "PENDING", "DISPATCHED", "ENABLED", "ACHIEVED", "FAILED"]

# dhrta_msgs/ActionFeedback.status: ROSPlan's rosplan_dispatch_msgs/ActionFeedback codes.
# ENABLED: the action started; SUCCEEDED_TO_GOAL_STATE: it finished.
ACTION_PRECONDITION_FALSE = 0
ACTION_ENABLED = 1
ACTION_DISPATCHED_TO_GOAL_STATE = 1
ACTION_SUCCEEDED_TO_GOAL_STATE = 2
ACTION_DISPATCHED_TO_START_STATE = 3
ACTION_SUCCEEDED_TO_START_STATE = 4
ACTION_FAILED = 10

# per-action states
PENDING, DISPATCHED, ENABLED, ACHIEVED, FAILED = "pending", "dispatched", "enabled", "achieved", "failed"
_EPS = 1e-6
#: slack of the "finishes before it starts" test: ActionDispatch carries float32
#: times (about 2.4e-4 s resolution at 4000 s), planners separate dependent steps
#: by 1e-3 s (Kairos) or more
_DEP_EPS = 5e-4


@dataclass
class DispatchResult:
    """How a dispatch ended."""

    success: bool
    goal_achieved: bool
    message: str = ""
    failed_action: Optional[Dispatch] = None
    cancelled: bool = False


EffectsFn = Callable[[Dispatch, str], Tuple[bool, str]]


class Dispatcher:
    """Dispatch one plan; see the module doc for the timing rule.

    :param plan: the actions (any order; ``action_id`` unique).
    :param clock: plan-time seconds, monotone (injected: tests pass a fake).
    :param send: called once per action when it is dispatched.
    :param apply_effects: ``(action, "start"|"end"|"failed") -> (ok, message)``; a
        failure at "start"/"end" ends the dispatch as failed.
    :param on_cancel: called for each running action when the dispatch is cancelled
        or an action timed out.
    :param robot_of: the robot an action belongs to (None: all actions one robot).
    :param goal_check: after every action was achieved, whether the goals hold.
    """

    def __init__(self, plan: Sequence[Dispatch], clock: Callable[[], float],
                 send: Callable[[Dispatch], None], apply_effects: Optional[EffectsFn] = None,
                 on_cancel: Optional[Callable[[Dispatch], None]] = None,
                 robot_of: Optional[Callable[[Dispatch], Optional[str]]] = None,
                 goal_check: Optional[Callable[[], bool]] = None,
                 timeout_factor: Optional[float] = None, timeout_slack: float = 0.0,
                 log: Optional[Callable[[str], None]] = None):
        ids = [a.action_id for a in plan]
        if len(set(ids)) != len(ids):
            raise ValueError("Dispatcher: action ids must be unique")
        if timeout_factor is not None and timeout_factor <= 0:
            raise ValueError("Dispatcher: timeout_factor must be > 0 (or None)")
        self.plan: List[Dispatch] = sorted(plan, key=lambda a: (a.dispatch_time, a.action_id))
        self.by_id: Dict[int, Dispatch] = {a.action_id: a for a in self.plan}
        self.plan_id = self.plan[0].plan_id if self.plan else 0
        self._clock = clock
        self._send = send
        self._effects = apply_effects or (lambda a, when: (True, ""))
        self._on_cancel = on_cancel or (lambda a: None)
        self._goal_check = goal_check or (lambda: True)
        self._timeout_factor = timeout_factor
        self._timeout_slack = timeout_slack
        self._log = log or (lambda msg: None)
        robot = robot_of or (lambda a: "")
        self.state: Dict[int, str] = {a.action_id: PENDING for a in self.plan}
        self.start_applied: Dict[int, bool] = {a.action_id: False for a in self.plan}
        self.dispatched_at: Dict[int, float] = {}
        self.achieved_at: Dict[int, float] = {}
        self.dispatch_order: List[int] = []
        self._t0: Optional[float] = None
        self.result: Optional[DispatchResult] = None
        # dependencies (condition 2) and predecessors in dispatch order (condition 3)
        self._needs_done: Dict[int, List[int]] = {}
        self._needs_sent: Dict[int, List[int]] = {}
        for a in self.plan:
            ra = robot(a)
            same = [b for b in self.plan if b is not a and robot(b) == ra]
            self._needs_done[a.action_id] = [b.action_id for b in same
                                             if b.end_time <= a.dispatch_time + _DEP_EPS]
            self._needs_sent[a.action_id] = [b.action_id for b in same
                                             if (b.dispatch_time, b.action_id) < (a.dispatch_time, a.action_id)]

    # -- time ----------------------------------------------------------------------
    @property
    def started(self) -> bool:
        return self._t0 is not None

    @property
    def finished(self) -> bool:
        return self.result is not None

    def now(self) -> float:
        """Plan time (0 before :meth:`start`)."""
        return 0.0 if self._t0 is None else self._clock() - self._t0

    def start(self) -> List[Dispatch]:
        """Start the plan clock and dispatch what is due at time 0."""
        if self._t0 is not None:
            raise RuntimeError("Dispatcher.start called twice")
        self._t0 = self._clock()
        if not self.plan:
            self._finish(DispatchResult(True, bool(self._goal_check()), "empty plan"))
            return []
        return self.step()

    def next_due(self) -> Optional[float]:
        """Plan-time seconds until the next pending action's time, if one is still
        waiting for its time (None: only feedback can move things on)."""
        if self.finished or self._t0 is None:
            return None
        now = self.now()
        times = [a.dispatch_time - now for a in self.plan
                 if self.state[a.action_id] == PENDING and a.dispatch_time > now + _EPS]
        return max(0.0, min(times)) if times else None

    # -- dispatching ---------------------------------------------------------------
    def _ready(self, a: Dispatch, now: float) -> bool:
        if a.dispatch_time > now + _EPS:
            return False
        if any(self.state[b] != ACHIEVED for b in self._needs_done[a.action_id]):
            return False
        return all(self.state[b] != PENDING for b in self._needs_sent[a.action_id])

    def step(self) -> List[Dispatch]:
        """Dispatch every action that is due; check timeouts. Returns those sent now."""
        if self._t0 is None:
            raise RuntimeError("Dispatcher.step before start")
        sent: List[Dispatch] = []
        if self.finished:
            return sent
        now = self.now()
        self._check_timeouts(now)
        progress = True
        while progress and not self.finished:
            progress = False
            for a in self.plan:
                if self.finished:
                    break
                if self.state[a.action_id] == PENDING and self._ready(a, now):
                    self.state[a.action_id] = DISPATCHED  # before send: never twice
                    self.dispatched_at[a.action_id] = now
                    self.dispatch_order.append(a.action_id)
                    self._log("dispatch %d %s at %.3f (planned %.3f)" % (a.action_id, a.pddl(), now,
                                                                          a.dispatch_time))
                    sent.append(a)
                    self._send(a)
                    progress = True
        return sent

    def _check_timeouts(self, now: float) -> None:
        if self._timeout_factor is None:
            return
        for a in self.plan:
            if self.state[a.action_id] in (DISPATCHED, ENABLED):
                limit = a.duration * self._timeout_factor + self._timeout_slack
                if now - self.dispatched_at[a.action_id] > limit + _EPS:
                    self.state[a.action_id] = FAILED
                    self._on_cancel(a)
                    self._release(a)
                    self._finish(DispatchResult(False, False, "action %d %s timed out after %.1f s (planned %.1f s)"
                                                % (a.action_id, a.pddl(), now - self.dispatched_at[a.action_id],
                                                   a.duration), failed_action=a))
                    return

    # -- feedback ------------------------------------------------------------------
    def feedback(self, action_id: int, status: int, plan_id: Optional[int] = None, info: str = "") -> bool:
        """Handle one ActionFeedback; False when it was ignored (unknown id, other
        plan, not dispatched, repeated)."""
        a = self.by_id.get(action_id)
        if a is None or (plan_id is not None and plan_id != self.plan_id):
            return False
        st = self.state[action_id]
        if st in (PENDING, ACHIEVED, FAILED):
            self._log("ignored feedback %d for action %d (%s)" % (status, action_id, st))
            return False
        now = self.now()
        if status == ACTION_ENABLED:
            if st == ENABLED:
                return False
            self.state[action_id] = ENABLED
            return self._apply(a, "start")
        if status == ACTION_SUCCEEDED_TO_GOAL_STATE:
            if not self.start_applied[action_id] and not self._apply(a, "start"):
                return True
            self.state[action_id] = ACHIEVED
            self.achieved_at[action_id] = now
            if self._apply(a, "end") and not self.finished and all(
                    s == ACHIEVED for s in self.state.values()):
                goals = bool(self._goal_check())
                self._finish(DispatchResult(True, goals, "every action achieved" +
                                            ("" if goals else ", but the goals do not hold")))
            return True
        if status in (ACTION_FAILED, ACTION_PRECONDITION_FALSE):
            self.state[action_id] = FAILED
            self._release(a)
            why = "failed" if status == ACTION_FAILED else "found its precondition false"
            self._finish(DispatchResult(False, False, "action %d %s %s%s" % (
                action_id, a.pddl(), why, (": " + info) if info else ""), failed_action=a))
            return True
        # DISPATCHED_TO_START_STATE / SUCCEEDED_TO_START_STATE: informational
        return True

    def _apply(self, a: Dispatch, when: str) -> bool:
        if when == "start":
            if self.start_applied[a.action_id]:
                return True
            self.start_applied[a.action_id] = True
        ok, msg = self._effects(a, when)
        if not ok:
            self.state[a.action_id] = FAILED
            self._finish(DispatchResult(False, False, "the %s effects of action %d %s could not be applied: %s"
                                        % (when, a.action_id, a.pddl(), msg), failed_action=a))
        return ok

    def _release(self, a: Dispatch) -> None:
        """A failed action whose start effects were applied: undo its locks."""
        if self.start_applied[a.action_id]:
            ok, msg = self._effects(a, "failed")
            if not ok:
                self._log("could not release action %d %s: %s" % (a.action_id, a.pddl(), msg))

    # -- cancel / end --------------------------------------------------------------
    def running(self) -> List[Dispatch]:
        return [a for a in self.plan if self.state[a.action_id] in (DISPATCHED, ENABLED)]

    def cancel(self, reason: str = "cancelled") -> None:
        """Stop dispatching; ask the executors of running actions to stop."""
        if self.finished:
            return
        for a in self.running():
            self._on_cancel(a)
        self._finish(DispatchResult(False, False, reason, cancelled=True))

    def _finish(self, result: DispatchResult) -> None:
        if self.result is None:
            self.result = result
            self._log("dispatch ended: " + result.message)

    def run(self, wait: Callable[[Optional[float]], bool], poll: float = 0.05) -> DispatchResult:
        """Start (if needed) and step until the plan ends. ``wait(dt)`` waits up to
        ``dt`` plan seconds (None: until feedback may have come, at most ``poll``)
        and returns False to abort (e.g. shutdown), which cancels the dispatch."""
        if not self.started:
            self.start()
        while not self.finished:
            self.step()
            if self.finished:
                break
            due = self.next_due()
            if not wait(poll if due is None else min(due, poll) if poll else due):
                self.cancel("aborted")
        return self.result
