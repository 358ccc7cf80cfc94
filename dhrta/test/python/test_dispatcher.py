"""Dispatcher core with a fake clock: timing, late predecessors, failure, cancel."""
import heapq
import itertools

import pytest

from dhrta.rosplan.dispatcher import (ACHIEVED, ACTION_ENABLED, ACTION_FAILED, ACTION_PRECONDITION_FALSE,
                                      ACTION_SUCCEEDED_TO_GOAL_STATE, PENDING, Dispatcher)
from dhrta.rosplan.plan_parser import Dispatch


def act(i, name, start, duration, robot="auv1", *args):
    return Dispatch(action_id=i, plan_id=7, name=name, parameters=[("auv", robot)] + list(args),
                    duration=duration, dispatch_time=start)


class World:
    """A fake clock and a fake executor: each dispatched action reports ENABLED at
    once and ACHIEVED after its duration (plus ``extra[id]``), or FAILED after
    ``fail_after`` if its id is in ``fail``."""

    def __init__(self, extra=None, fail=(), silent=()):
        self.t = 100.0  # the clock need not start at 0
        self.events = []
        self.seq = itertools.count()
        self.extra = extra or {}
        self.fail = set(fail)
        self.silent = set(silent)
        self.sent = []          # (plan time, action id)
        self.effects = []       # (action id, when)
        self.cancelled = []
        self.d = None

    def clock(self):
        return self.t

    def at(self, t, fn):
        heapq.heappush(self.events, (t, next(self.seq), fn))

    def send(self, a):
        self.sent.append((round(self.d.now(), 6), a.action_id))
        if a.action_id in self.silent:
            return
        self.d.feedback(a.action_id, ACTION_ENABLED, plan_id=a.plan_id)
        if a.action_id in self.fail:
            self.at(self.t + 1.0, lambda: self.d.feedback(a.action_id, ACTION_FAILED, info="thruster"))
        else:
            done = self.t + a.duration + self.extra.get(a.action_id, 0.0)
            self.at(done, lambda: self.d.feedback(a.action_id, ACTION_SUCCEEDED_TO_GOAL_STATE, plan_id=a.plan_id))

    def apply(self, a, when):
        self.effects.append((a.action_id, when))
        return True, ""

    def wait(self, dt):
        target = self.t + (dt if dt is not None else 1e9)
        if self.events and self.events[0][0] <= target:
            t, _, fn = heapq.heappop(self.events)
            self.t = max(self.t, t)
            fn()
        elif dt is None:
            return False  # nothing will ever happen
        else:
            self.t = target
        return True

    def make(self, plan, **kw):
        self.d = Dispatcher(plan, self.clock, self.send, apply_effects=self.apply,
                            on_cancel=lambda a: self.cancelled.append(a.action_id), **kw)
        return self.d


def by_robot(a):
    return a.parameters[0][1]


def test_actions_start_at_their_times_and_concurrent_ones_overlap():
    w = World()
    plan = [act(0, "navigation", 0.0, 10.0, "auv1"), act(1, "navigation", 0.0, 5.0, "auv2"),
            act(2, "take_image", 10.001, 10.0, "auv1"), act(3, "take_image", 7.0, 3.0, "auv2")]
    d = w.make(plan, robot_of=by_robot)
    res = d.run(w.wait, poll=None)
    assert res.success and res.goal_achieved
    assert dict((i, t) for t, i in w.sent) == {0: 0.0, 1: 0.0, 2: 10.001, 3: 7.0}
    # 3 starts at 7 while 0 (another robot's) still runs until 10: they overlap
    assert w.sent.index((7.0, 3)) < w.sent.index((10.001, 2))
    assert all(d.state[i] == ACHIEVED for i in range(4))


def test_concurrent_actions_of_one_robot_overlap_when_the_plan_says_so():
    w = World()
    plan = [act(0, "a", 0.0, 10.0), act(1, "b", 2.0, 3.0), act(2, "c", 10.5, 1.0)]
    res = w.make(plan).run(w.wait, poll=None)
    assert res.success
    assert w.sent == [(0.0, 0), (2.0, 1), (10.5, 2)]


def test_a_late_action_makes_its_successor_wait_but_not_others():
    w = World(extra={0: 15.0})  # action 0 takes 25 s instead of 10
    plan = [act(0, "navigation", 0.0, 10.0, "auv1"), act(1, "take_image", 10.001, 10.0, "auv1"),
            act(2, "navigation", 12.0, 5.0, "auv2")]
    res = w.make(plan, robot_of=by_robot).run(w.wait, poll=None)
    assert res.success
    sent = dict((i, t) for t, i in w.sent)
    assert sent[1] == pytest.approx(25.0)   # waited for its late predecessor
    assert sent[2] == pytest.approx(12.0)   # the other robot kept its time


def test_failed_action_stops_dispatch_and_is_reported():
    w = World(fail={1})
    plan = [act(0, "navigation", 0.0, 10.0), act(1, "valve_inspection", 10.001, 25.0),
            act(2, "turn_valve", 35.002, 30.0), act(3, "navigation", 65.003, 10.0)]
    d = w.make(plan)
    res = d.run(w.wait, poll=None)
    assert not res.success and not res.goal_achieved
    assert res.failed_action.action_id == 1
    assert "action 1 (valve_inspection auv1) failed: thruster" in res.message
    assert [i for _, i in w.sent] == [0, 1]
    assert d.state[2] == PENDING and d.state[3] == PENDING
    # the failed action (started: ENABLED came) is released, nothing else
    assert w.effects == [(0, "start"), (0, "end"), (1, "start"), (1, "failed")]
    # no more dispatch afterwards, whatever the time
    w.t += 1000.0
    assert d.step() == []


def test_precondition_false_is_a_failure_too():
    w = World(silent={0})
    d = w.make([act(0, "a", 0.0, 1.0), act(1, "b", 2.0, 1.0)])
    d.start()
    assert d.feedback(0, ACTION_PRECONDITION_FALSE)
    assert d.finished and not d.result.success and "precondition false" in d.result.message
    assert w.effects == []  # never started: nothing to release


def test_no_action_is_dispatched_twice_and_repeated_feedback_is_ignored():
    w = World(silent={0, 1})
    d = w.make([act(0, "a", 0.0, 1.0), act(1, "b", 0.0, 1.0)])
    d.start()
    for _ in range(5):
        d.step()
        w.t += 0.5
    assert sorted(i for _, i in w.sent) == [0, 1]
    assert d.feedback(0, ACTION_SUCCEEDED_TO_GOAL_STATE)
    assert not d.feedback(0, ACTION_SUCCEEDED_TO_GOAL_STATE)      # repeated
    assert not d.feedback(0, ACTION_ENABLED)       # after the end
    assert not d.feedback(9, ACTION_SUCCEEDED_TO_GOAL_STATE)      # unknown id
    assert not d.feedback(1, ACTION_SUCCEEDED_TO_GOAL_STATE, plan_id=99)  # other plan
    # ACHIEVED without ENABLED applies the start effects first, once
    assert w.effects == [(0, "start"), (0, "end")]
    assert d.feedback(1, ACTION_SUCCEEDED_TO_GOAL_STATE)
    assert d.finished and d.result.success
    assert sorted(i for _, i in w.sent) == [0, 1]


def test_feedback_for_an_action_not_yet_dispatched_is_ignored():
    w = World(silent={0})
    d = w.make([act(0, "a", 0.0, 1.0), act(1, "b", 5.0, 1.0)])
    d.start()
    assert not d.feedback(1, ACTION_SUCCEEDED_TO_GOAL_STATE)
    assert d.state[1] == PENDING


def test_cancel_stops_dispatch_and_cancels_running_actions():
    w = World(silent={0})
    d = w.make([act(0, "a", 0.0, 10.0), act(1, "b", 3.0, 1.0, "auv2")], robot_of=by_robot)
    d.start()
    w.t += 1.0
    d.step()
    d.cancel()
    assert d.finished and d.result.cancelled and not d.result.success
    assert w.cancelled == [0]
    w.t += 10.0
    assert d.step() == []
    assert [i for _, i in w.sent] == [0]
    # a late report of the running action still reaches the knowledge base
    d.feedback(0, ACTION_SUCCEEDED_TO_GOAL_STATE)
    assert (0, "end") in w.effects


def test_effects_reach_the_kb_at_start_and_end_in_order():
    w = World()
    res = w.make([act(0, "a", 0.0, 2.0), act(1, "b", 2.5, 1.0)]).run(w.wait, poll=None)
    assert res.success
    assert w.effects == [(0, "start"), (0, "end"), (1, "start"), (1, "end")]


def test_effects_that_cannot_be_applied_fail_the_dispatch():
    w = World()
    d = Dispatcher([act(0, "a", 0.0, 2.0), act(1, "b", 3.0, 1.0)], w.clock, w.send,
                   apply_effects=lambda a, when: (when != "end", "kb down"))
    w.d = d
    res = d.run(w.wait, poll=None)
    assert not res.success and "kb down" in res.message and res.failed_action.action_id == 0
    assert [i for _, i in w.sent] == [0]


def test_goal_check_decides_goal_achieved():
    w = World()
    res = w.make([act(0, "a", 0.0, 1.0)], goal_check=lambda: False).run(w.wait, poll=None)
    assert res.success and not res.goal_achieved


def test_timeout_of_a_silent_action():
    w = World(silent={0})
    d = w.make([act(0, "a", 0.0, 10.0), act(1, "b", 10.5, 1.0)], timeout_factor=2.0, timeout_slack=1.0)
    res = d.run(w.wait, poll=0.5)
    assert not res.success and "timed out" in res.message
    assert w.cancelled == [0]
    assert 21.0 <= d.now() <= 21.6


def test_empty_plan_is_an_immediate_success():
    w = World()
    res = w.make([]).run(w.wait, poll=None)
    assert res.success and res.goal_achieved


def test_duplicate_ids_are_a_bug():
    with pytest.raises(ValueError):
        Dispatcher([act(0, "a", 0, 1), act(0, "b", 1, 1)], lambda: 0.0, lambda a: None)
