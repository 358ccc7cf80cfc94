"""The one interface through which the coordinator core talks to the fleet (no
ROS inside): every robot's stack (knowledge base, planning, dispatch), the
navigation and allocation services, and the simulator.

:class:`StackClient` is implemented over ROS by :class:`dhrta.coordinator.node_ros.RosStackClient`
and, in the tests, by a fake over plain :class:`dhrta.rosplan.kb.KnowledgeBase` objects.
A service that does not answer is a :class:`StackUnavailable`; the answers are
plain data (below).  A vehicle the simulator has stopped for good is a
:class:`VehicleLost`, asked of the simulator, never read off a message text.
"""
from __future__ import annotations

import abc
import time
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Sequence, Tuple

from dhrta.coordinator.recovery import RobotSnapshot
from dhrta.mission.model import Mission
from dhrta.mission.pddl import TravelMatrix
from dhrta.rosplan.kb import Knowledge, Update
from dhrta.rosplan.plan_parser import Dispatch
from dhrta.util.lockstep import LockstepCounter

__all__ = ["StackClient", "StackUnavailable", "KnowledgeBaseAPI", "PlanOutcome", "AllocationOutcome",
           "VehicleLost", "watch_master"]


class StackUnavailable(RuntimeError):
    """A service of the fleet did not answer (or refused the call); the message names it."""


@dataclass(frozen=True)
class VehicleLost:
    """The simulator stopped ``robot`` for good (``/sim/fail_vehicle`` or a fault of its own)."""
    robot: str
    reason: str


@dataclass
class PlanOutcome:
    """One problem generation -> planning -> parsing cycle on a robot's stack."""
    ok: bool
    message: str
    actions: List[dict] = field(default_factory=list)    # [{start, name, args, duration}]
    #: the problem the robot's planner solved and the plan file it wrote (checked before dispatch)
    problem_path: Optional[str] = None
    plan_path: Optional[str] = None


@dataclass
class AllocationOutcome:
    """A GoalAllocation answer as plain data."""
    success: bool
    message: str = ""
    allocations: Dict[str, List[str]] = field(default_factory=dict)   # robot -> goals, in order
    unallocated: Dict[str, str] = field(default_factory=dict)         # goal -> reason
    info: Dict[str, Any] = field(default_factory=dict)                # for the report (makespans, regions, ...)
    notes: List[str] = field(default_factory=list)                    # lines worth printing


class KnowledgeBaseAPI(abc.ABC):
    """What the coordinator asks of a robot's knowledge base: ROSPlan's queries and
    ``update_array`` (:class:`dhrta.rosplan.kb.KnowledgeBase` and
    :class:`dhrta.rosplan.kb_client_ros.KnowledgeBaseClient` both have this shape)."""

    @abc.abstractmethod
    def clear(self) -> None: ...

    @abc.abstractmethod
    def update_array(self, updates: Sequence[Update]) -> Tuple[bool, str]: ...

    @abc.abstractmethod
    def propositions(self, name: str = "") -> List[Knowledge]: ...

    @abc.abstractmethod
    def functions(self, name: str = "") -> List[Knowledge]: ...

    @abc.abstractmethod
    def goals(self, name: str = "") -> List[Knowledge]: ...

    @abc.abstractmethod
    def instances(self, type_name: str = "") -> List[Tuple[str, str]]: ...


class StackClient(abc.ABC):
    """The fleet as the coordinator sees it.  Methods may block (a service call);
    every one raises :class:`StackUnavailable` when its service does not answer."""

    # -- time --------------------------------------------------------------------
    @abc.abstractmethod
    def now(self) -> float:
        """Mission-clock seconds (simulated time)."""

    def shutting_down(self) -> bool:
        """True once the process is asked to stop (long waits end early)."""
        return False

    @property
    def lockstep(self) -> LockstepCounter:
        """This node's side of the simulator's lock-step handshake (:mod:`dhrta.util.lockstep`);
        without a lock-step simulator, a counter whose reports go nowhere."""
        if getattr(self, "_lockstep", None) is None:
            self._lockstep = LockstepCounter("mission_coordinator", lambda ack: None)
        return self._lockstep

    def wait_until(self, t: float) -> bool:
        """Block until :meth:`now` reaches ``t`` (True), or the process stops (False)."""
        while not self.shutting_down():
            if self.now() >= t:
                return True
            time.sleep(0.02)
        return False

    def clock_reacted(self) -> None:
        """What was due at the time :meth:`wait_until` waited for has been done."""

    def dispatch_channel(self, robot: str) -> str:
        """The name of ``robot``'s dispatch call (its lock-step channel)."""
        return "/%s/plan_dispatcher/dispatch_plan" % robot

    # -- a robot's stack -----------------------------------------------------------
    @abc.abstractmethod
    def knowledge_base(self, robot: str) -> KnowledgeBaseAPI:
        """``robot``'s knowledge base (its calls raise a RuntimeError when it does not answer)."""

    @abc.abstractmethod
    def plan(self, robot: str, planner: str) -> PlanOutcome:
        """Generate ``robot``'s problem from its knowledge base, plan it with ``planner``, parse the plan."""

    @abc.abstractmethod
    def send_plan(self, robot: str, dispatches: Sequence[Dispatch]) -> None:
        """Hand ``robot``'s dispatcher a plan made elsewhere (the centralised baseline)."""

    @abc.abstractmethod
    def dispatch(self, robot: str) -> Tuple[bool, str]:
        """Execute ``robot``'s current plan; blocks until it ends: (succeeded, message)."""

    @abc.abstractmethod
    def cancel_dispatch(self, robot: str) -> None:
        """Stop ``robot``'s running dispatch (its ``dispatch`` call then returns)."""

    # -- navigation and allocation ---------------------------------------------------
    @abc.abstractmethod
    def distance_matrix(self, vehicle: str, names: Sequence[str],
                        points: Sequence[Tuple[float, float, float]], time_budget: float) -> TravelMatrix:
        """Path lengths of ``vehicle`` between ``names`` (None where unreachable); RuntimeError on a refusal."""

    @abc.abstractmethod
    def allocate(self, mission: Mission, matrices: Dict[str, TravelMatrix], robots: Sequence[str],
                 goals: Sequence[str], initial_state: Sequence[RobotSnapshot]) -> AllocationOutcome:
        """Goal Allocation of ``goals`` over ``robots`` (Robot Distribution too when
        ``initial_state`` is empty), each continuing from its ``initial_state``."""

    # -- simulator ---------------------------------------------------------------------
    @abc.abstractmethod
    def fail_vehicle(self, robot: str, reason: str) -> None:
        """Stop ``robot``'s vehicle for good (StackUnavailable when the simulator refuses)."""

    @abc.abstractmethod
    def vehicle_lost(self, robot: str) -> Optional[VehicleLost]:
        """The simulator's word on ``robot``: a VehicleLost when it is stopped for good, else None."""

    @abc.abstractmethod
    def world_state(self) -> Dict[str, Any]:
        """The simulator's record of what was done: ``imaged``, ``rock_sampled``, ``soil_sampled``,
        ``identified``, ``inspected``, ``manipulated`` (target lists) and ``valves`` (name -> state)."""


def watch_master(alive, on_lost, stop, every: float = 1.0, misses: int = 3) -> bool:
    """Ask ``alive()`` (does the ROS master answer?) every ``every`` wall s until
    ``stop`` (a threading.Event) is set; after ``misses`` noes in a row call
    ``on_lost()`` and return True (False when stopped first).  Without its master
    no node can find another: the mission must end, with what it has recorded."""
    missed = 0
    while not stop.wait(every):
        missed = 0 if alive() else missed + 1
        if missed >= misses:
            on_lost()
            return True
    return False
