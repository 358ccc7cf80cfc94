"""ROS side of :mod:`dhrta.util.lockstep`: acks on ``/sim/lockstep`` and a /clock waiter.

With ``/use_sim_time`` false there is no simulator clock to hold: :func:`make`
returns a counter whose reports go nowhere, and :class:`ClockWatch` is inert.
"""
from __future__ import annotations

import threading
import time
from typing import Callable, List, Optional

import rospy
from dhrta_msgs.msg import LockstepAck
from rosgraph_msgs.msg import Clock

from dhrta.util.lockstep import Ack, LockstepCounter

TOPIC = "/sim/lockstep"
BEAT = 1.0   # wall s between two repeats of a node's report (the simulator's sign of life)


def sim_time() -> bool:
    return bool(rospy.get_param("/use_sim_time", False))


def make() -> LockstepCounter:
    """The counter of this node (its name is the node's); it repeats its report every
    ``BEAT`` wall seconds while the node runs."""
    if not sim_time():
        return LockstepCounter(rospy.get_name(), lambda ack: None)
    # latched: the simulator gets the latest report when it connects
    pub = rospy.Publisher(TOPIC, LockstepAck, queue_size=1000, latch=True)
    lock = threading.Lock()

    def publish(a: Ack) -> None:
        msg = LockstepAck(node=a.node, session=a.session, stamp=a.stamp, wake=a.wake, hold=a.hold,
                          sent_channels=list(a.sent), sent=list(a.sent.values()),
                          handled_channels=list(a.handled), handled=list(a.handled.values()))
        with lock:
            pub.publish(msg)
    counter = LockstepCounter(rospy.get_name(), publish)

    def beat() -> None:
        # wall time: the clock may stand still waiting for this very node
        while not rospy.is_shutdown():
            time.sleep(BEAT)
            try:
                counter.beat()
            except rospy.ROSException:
                return
    threading.Thread(target=beat, name="lockstep-beat", daemon=True).start()
    return counter


class ClockWatch:
    """Calls every registered function on each /clock message (sim time only)."""

    def __init__(self):
        self.funcs: List[Callable[[float], None]] = []
        self.sub = rospy.Subscriber("/clock", Clock, self._on_clock, queue_size=10) if sim_time() else None

    def add(self, fn: Callable[[float], None]) -> None:
        self.funcs.append(fn)

    def _on_clock(self, msg: Clock) -> None:
        t = msg.clock.to_sec()
        for fn in list(self.funcs):
            fn(t)


def wait_until(t: float, stop: Optional[threading.Event] = None, watch: Optional[ClockWatch] = None) -> bool:
    """Block until ROS time reaches ``t`` (True) or shutdown / ``stop`` (False),
    woken by /clock rather than polling."""
    ev = threading.Event()
    w = watch or ClockWatch()

    def on(now: float) -> None:
        if now >= t - 1e-6:
            ev.set()
    w.add(on)
    try:
        while not rospy.is_shutdown() and not (stop is not None and stop.is_set()):
            if rospy.get_time() >= t - 1e-6:
                return True
            ev.wait(1.0)   # woken by /clock; the wall bound only re-checks shutdown
        return False
    finally:
        w.funcs.remove(on)


def wait_for_clock(timeout: float = 10.0) -> bool:
    """On sim time, wait (at most ``timeout`` wall s) until this node has the
    simulator's time: a request can come in before the node's /clock subscription
    has connected and got the latched clock, and until then ROS time is 0 (a plan
    started then counted its times from 0 while the simulator's clock was at tens of
    thousands of seconds). True when the time is known (or on wall time)."""
    if not sim_time():
        return True
    deadline = time.monotonic() + timeout
    while rospy.get_rostime().is_zero():
        if rospy.is_shutdown() or time.monotonic() >= deadline:
            return False
        time.sleep(0.005)
    return True
