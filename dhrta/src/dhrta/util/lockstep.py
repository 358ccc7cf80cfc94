"""A node's side of auv_sim's lock-step handshake (no ROS inside).

The simulator (auv_sim/include/auv_sim/lockstep.h) advances ``/clock`` only while
every node has reacted to every work message sent to it. A node therefore counts,
per channel (a topic or service name):

* ``sending(ch)`` -- a work message it is about to send (reported *before* it goes
  out, so the receiver's count can never be ahead of it);
* ``receive(ch)`` -- a work message it got (not yet reported);
* ``settle(...)`` -- it has reacted to everything received so far (or to a
  ``snapshot`` of it): the counts become ``handled``; also the clock time it has
  reacted to (``stamp``) and the clock time it next needs (``wake``, 0 = none).

``hold()`` keeps the clock still while the node works on something that takes no
mission time. ``beat()`` repeats the latest report (the ROS side does it every wall
second): the simulator waits for a node it hears from, and gives up on a silent one. Every change is reported through the injected ``publish(ack)``
(``ack`` a :class:`Ack`). Thread-safe.
"""
from __future__ import annotations

import os
import random
import threading
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Callable, Dict, Iterable, Optional

__all__ = ["Ack", "LockstepCounter"]


@dataclass
class Ack:
    node: str
    session: int
    stamp: float = 0.0
    wake: float = 0.0
    hold: bool = False
    sent: Dict[str, int] = field(default_factory=dict)
    handled: Dict[str, int] = field(default_factory=dict)


class LockstepCounter:
    def __init__(self, node: str, publish: Callable[[Ack], None], session: Optional[int] = None):
        self.node = node
        self.session = session if session is not None else random.Random(os.getpid() ^ id(self)).randrange(1, 2**32)
        self._publish = publish
        self._lock = threading.RLock()
        self._sent: Dict[str, int] = {}
        self._received: Dict[str, int] = {}
        self._handled: Dict[str, int] = {}
        self._stamp = 0.0
        self._wake = 0.0
        self._holds = 0

    # -- counting ------------------------------------------------------------------
    def declare(self, channels: Iterable[str]) -> None:
        """Register as the receiver of ``channels`` (the simulator then waits for them)."""
        with self._lock:
            for ch in channels:
                self._received.setdefault(ch, 0)
                self._handled.setdefault(ch, 0)
            self._report()

    def sending(self, channel: str) -> None:
        with self._lock:
            self._sent[channel] = self._sent.get(channel, 0) + 1
            self._report()

    def receive(self, channel: str) -> None:
        with self._lock:
            self._received[channel] = self._received.get(channel, 0) + 1

    def snapshot(self) -> Dict[str, int]:
        with self._lock:
            return dict(self._received)

    def pending(self) -> bool:
        """Something received is not yet settled."""
        with self._lock:
            return any(n != self._handled.get(ch, 0) for ch, n in self._received.items())

    def settle(self, snapshot: Optional[Dict[str, int]] = None, stamp: Optional[float] = None,
               wake: Optional[float] = None, sending: Optional[str] = None) -> None:
        """Everything in ``snapshot`` (default: everything received) has been reacted
        to; ``stamp``/``wake`` update the clock times (None: keep); ``sending`` counts
        one more message about to go out on that channel, in the same report."""
        with self._lock:
            for ch, n in (self._received if snapshot is None else snapshot).items():
                if n > self._handled.get(ch, 0):
                    self._handled[ch] = n
            if stamp is not None and stamp > self._stamp:
                self._stamp = stamp
            if wake is not None:
                self._wake = wake
            if sending:
                self._sent[sending] = self._sent.get(sending, 0) + 1
            self._report()

    def hold_on(self) -> None:
        with self._lock:
            self._holds += 1
            self._report()

    def hold_off(self) -> None:
        with self._lock:
            self._holds = max(0, self._holds - 1)
            self._report()

    @contextmanager
    def hold(self):
        self.hold_on()
        try:
            yield
        finally:
            self.hold_off()

    @property
    def wake(self) -> float:
        return self._wake

    def ack(self) -> Ack:
        with self._lock:
            return Ack(self.node, self.session, self._stamp, self._wake, self._holds > 0, dict(self._sent),
                       dict(self._handled))

    def beat(self) -> None:
        """Report again, unchanged: tells the simulator this node is alive."""
        with self._lock:
            self._report()

    def _report(self) -> None:
        self._publish(self.ack())
