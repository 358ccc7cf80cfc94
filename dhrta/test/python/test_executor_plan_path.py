"""ROS side of the executors: the plan_path client (dhrta.execution.executor_ros): one kept
connection for all its navigations, a new one once after a broken one (the
navigation node restarted), and the error passed on when the new one fails too;
and the wait for the simulator's clock before a dispatch is run. rospy's service
and time functions are replaced by fakes: no master."""
import types

import pytest
import rospy

from dhrta.execution import executor_ros


class FakeProxy:
    made = []

    def __init__(self, name, srv, persistent=False):
        self.name, self.persistent, self.closed, self.calls = name, persistent, False, 0
        self.fail = FakeProxy.fail_next.pop(0) if FakeProxy.fail_next else False
        FakeProxy.made.append(self)

    def __call__(self, req):
        self.calls += 1
        if self.fail or (self.calls > 1 and FakeProxy.break_after_first):
            raise rospy.ServiceException("connection closed")
        return ("path for", req)

    def close(self):
        self.closed = True


@pytest.fixture
def node(monkeypatch):
    FakeProxy.made, FakeProxy.fail_next, FakeProxy.break_after_first = [], [], False
    waits = []
    monkeypatch.setattr(executor_ros.rospy, "wait_for_service", lambda name, timeout=None: waits.append(name))
    monkeypatch.setattr(executor_ros.rospy, "ServiceProxy", FakeProxy)
    n = executor_ros.ActionExecutorNode.__new__(executor_ros.ActionExecutorNode)
    n.cfg = types.SimpleNamespace(plan_path_service="/navigation/plan_path", server_timeout=5.0)
    n.plan_proxy = None
    n.waits = waits
    return n


def test_one_kept_connection_for_every_call(node):
    for k in range(3):
        assert node.plan_path(k) == ("path for", k)
    assert len(FakeProxy.made) == 1 and FakeProxy.made[0].persistent and FakeProxy.made[0].calls == 3
    assert node.waits == ["/navigation/plan_path"]      # the service looked up once


def test_broken_connection_is_replaced_once(node):
    FakeProxy.break_after_first = True
    assert node.plan_path(0) == ("path for", 0)
    assert node.plan_path(1) == ("path for", 1)         # the kept one broke: a new one answered
    assert len(FakeProxy.made) == 2 and FakeProxy.made[0].closed and not FakeProxy.made[1].closed


def test_a_new_connection_that_fails_is_an_error(node):
    FakeProxy.fail_next = [True]
    with pytest.raises(rospy.ServiceException):
        node.plan_path(0)
    assert len(FakeProxy.made) == 1 and node.plan_proxy is None
    # kept connection broken, and its replacement fails too: the error, after one retry
    FakeProxy.fail_next = [False, True]
    FakeProxy.break_after_first = True
    assert node.plan_path(1) == ("path for", 1)
    with pytest.raises(rospy.ServiceException):
        node.plan_path(2)
    assert len(FakeProxy.made) == 3 and node.plan_proxy is None


def test_wait_for_clock_until_the_latched_clock_came(monkeypatch):
    # a dispatch can come before the node's /clock subscription got the latched
    # clock: ROS time is 0 until then, and plan times must not count from 0
    from dhrta.util import lockstep_ros
    times = [0.0, 0.0, 0.0, 5123.25]
    monkeypatch.setattr(lockstep_ros, "sim_time", lambda: True)
    monkeypatch.setattr(lockstep_ros.rospy, "get_rostime",
                        lambda: rospy.Time.from_sec(times.pop(0) if len(times) > 1 else times[0]))
    assert lockstep_ros.wait_for_clock(5.0)
    assert times == [5123.25]
    times[:] = [0.0]
    assert not lockstep_ros.wait_for_clock(0.05)          # bounded: never came
    monkeypatch.setattr(lockstep_ros, "sim_time", lambda: False)
    assert lockstep_ros.wait_for_clock(0.0)               # wall time: nothing to wait for
