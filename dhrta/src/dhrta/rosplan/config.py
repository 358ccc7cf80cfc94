"""Checked configurations of the per-AUV stack's nodes (no ROS inside).

Each node reads its private parameters once at start-up through a getter
``get(name, default)`` (the ROS wrapper passes ``rospy.get_param('~' + name, default)``;
tests pass a dict's ``get``) into one of these plain configs; a bad value raises
ConfigError naming the parameter.

Files: every AUV writes into its own ``data_path`` (default
``/tmp/dhrta/<namespace>/``); relative ``problem_path`` / plan paths are inside it.
"""
from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass
from typing import Any, Callable, Optional

from dhrta.pddl.model import is_valid_name

Getter = Callable[[str, Any], Any]

__all__ = ["ConfigError", "KnowledgeBaseConfig", "ProblemInterfaceConfig", "PlannerInterfaceConfig",
           "ParsingInterfaceConfig", "DispatcherConfig", "default_data_path", "namespace_tag"]


class ConfigError(ValueError):
    """A missing or bad node parameter; the message names it."""


def namespace_tag(namespace: str) -> str:
    """``/auv1/`` -> ``auv1``; ``/fleet/auv1`` -> ``fleet_auv1``; ``/`` -> ``default``."""
    parts = [p for p in (namespace or "").split("/") if p]
    tag = "_".join(parts) or "default"
    return re.sub(r"[^A-Za-z0-9_\-]", "_", tag)


def default_data_path(namespace: str) -> str:
    return os.path.join("/tmp", "dhrta", namespace_tag(namespace))


def _string(get: Getter, name: str, default: Optional[str] = None, required: bool = False) -> str:
    v = get(name, default)
    if v is None or (required and str(v).strip() == ""):
        raise ConfigError(f"parameter ~{name} is required")
    if not isinstance(v, str):
        raise ConfigError(f"parameter ~{name} must be a string, got {v!r}")
    return v.strip()


def _number(get: Getter, name: str, default: float, positive: bool = True, allow_zero: bool = False) -> float:
    v = get(name, default)
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ConfigError(f"parameter ~{name} must be a number, got {v!r}")
    v = float(v)
    if not math.isfinite(v) or (positive and (v < 0 or (v == 0 and not allow_zero))):
        raise ConfigError(f"parameter ~{name} must be {'>= 0' if allow_zero else '> 0'}, got {v}")
    return v


def _bool(get: Getter, name: str, default: bool) -> bool:
    v = get(name, default)
    if not isinstance(v, bool):
        raise ConfigError(f"parameter ~{name} must be true or false, got {v!r}")
    return v


def _readable(path: str, name: str) -> str:
    path = os.path.expanduser(path)
    if not os.path.isfile(path):
        raise ConfigError(f"parameter ~{name}: no such file {path!r}")
    if not os.access(path, os.R_OK):
        raise ConfigError(f"parameter ~{name}: cannot read {path!r}")
    return os.path.abspath(path)


def _data_dir(get: Getter, namespace: str) -> str:
    d = _string(get, "data_path", "") or default_data_path(namespace)
    d = os.path.abspath(os.path.expanduser(d))
    try:
        os.makedirs(d, exist_ok=True)
    except OSError as exc:
        raise ConfigError(f"parameter ~data_path: cannot create {d!r}: {exc.strerror}")
    if not os.access(d, os.W_OK):
        raise ConfigError(f"parameter ~data_path: {d!r} is not writable")
    return d


def _inside(data_path: str, path: str) -> str:
    path = os.path.expanduser(path)
    return os.path.abspath(path if os.path.isabs(path) else os.path.join(data_path, path))


@dataclass
class KnowledgeBaseConfig:
    domain_path: str
    problem_path: str = ""    # optional initial state
    time_origin: float = 0.0  # ROS time (s) of mission time 0; 0: when the node starts
    speed_factor: float = 1.0  # mission seconds per ROS-clock second
    til_rate: float = 10.0    # Hz at which due timed initial literals are applied
    #: where the state is kept after every change (``~data_path``/knowledge_base.json), so a
    #: respawned node restores it; "" (no ``~data_path``): not kept
    state_path: str = ""

    @staticmethod
    def from_params(get: Getter, namespace: str = "") -> "KnowledgeBaseConfig":
        dom = _readable(_string(get, "domain_path", required=True), "domain_path")
        prob = _string(get, "problem_path", "")
        state = os.path.join(_data_dir(get, namespace), "knowledge_base.json") if _string(get, "data_path", "") else ""
        return KnowledgeBaseConfig(dom, _readable(prob, "problem_path") if prob else "",
                                   time_origin=_number(get, "time_origin", 0.0, allow_zero=True),
                                   speed_factor=_number(get, "speed_factor", 1.0),
                                   til_rate=_number(get, "til_rate", 10.0), state_path=state)


@dataclass
class ProblemInterfaceConfig:
    knowledge_base: str
    data_path: str
    problem_path: str
    problem_name: str
    service_timeout: float

    @staticmethod
    def from_params(get: Getter, namespace: str) -> "ProblemInterfaceConfig":
        data = _data_dir(get, namespace)
        name = _string(get, "problem_name", "") or (namespace_tag(namespace).lower().replace("-", "_") + "_problem")
        if not is_valid_name(name):
            raise ConfigError(f"parameter ~problem_name: {name!r} is not a valid PDDL identifier")
        return ProblemInterfaceConfig(
            knowledge_base=_string(get, "knowledge_base", "knowledge_base", required=True),
            data_path=data, problem_path=_inside(data, _string(get, "problem_path", "problem.pddl", required=True)),
            problem_name=name, service_timeout=_number(get, "service_timeout", 5.0))


@dataclass
class PlannerInterfaceConfig:
    domain_path: str
    data_path: str
    problem_path: str
    planner: str
    timeout: float
    seed: Optional[int]

    @staticmethod
    def from_params(get: Getter, namespace: str) -> "PlannerInterfaceConfig":
        data = _data_dir(get, namespace)
        seed = get("seed", 0)
        if seed is not None and (isinstance(seed, bool) or not isinstance(seed, int)):
            raise ConfigError(f"parameter ~seed must be an integer or null, got {seed!r}")
        return PlannerInterfaceConfig(
            domain_path=_readable(_string(get, "domain_path", required=True), "domain_path"),
            data_path=data, problem_path=_inside(data, _string(get, "problem_path", "problem.pddl", required=True)),
            planner=_string(get, "planner", "portfolio", required=True),
            timeout=_number(get, "timeout", 30.0), seed=seed)


@dataclass
class ParsingInterfaceConfig:
    domain_path: str
    data_path: str
    planner_topic: str
    wait_for_plan: float

    @staticmethod
    def from_params(get: Getter, namespace: str) -> "ParsingInterfaceConfig":
        return ParsingInterfaceConfig(
            domain_path=_readable(_string(get, "domain_path", required=True), "domain_path"),
            data_path=_data_dir(get, namespace),
            planner_topic=_string(get, "planner_topic", "planner_interface/planner_output", required=True),
            wait_for_plan=_number(get, "wait_for_plan", 5.0, allow_zero=True))


#: an action's deadline: its planned duration times this, plus the slack (plan s)
DEFAULT_ACTION_TIMEOUT_FACTOR, DEFAULT_ACTION_TIMEOUT_SLACK = 3.0, 60.0


@dataclass
class DispatcherConfig:
    domain_path: str
    knowledge_base: str
    plan_topic: str
    robot_type: str
    speed_factor: float
    timeout_factor: Optional[float]
    timeout_slack: float
    poll: float
    wait_for_plan: float
    service_timeout: float

    @staticmethod
    def from_params(get: Getter, namespace: str) -> "DispatcherConfig":
        # every action has a deadline unless it is switched off (0): an executor that
        # died mid-action must not leave its dispatch waiting for ever
        tf = _number(get, "action_timeout_factor", DEFAULT_ACTION_TIMEOUT_FACTOR, allow_zero=True)
        return DispatcherConfig(
            domain_path=_readable(_string(get, "domain_path", required=True), "domain_path"),
            knowledge_base=_string(get, "knowledge_base", "knowledge_base", required=True),
            plan_topic=_string(get, "plan_topic", "parsing_interface/complete_plan", required=True),
            robot_type=_string(get, "robot_type", "auv", required=True),
            speed_factor=_number(get, "speed_factor", 1.0),
            timeout_factor=tf if tf > 0 else None,
            timeout_slack=_number(get, "action_timeout_slack", DEFAULT_ACTION_TIMEOUT_SLACK, allow_zero=True),
            poll=_number(get, "poll", 0.05),
            wait_for_plan=_number(get, "wait_for_plan", 5.0, allow_zero=True),
            service_timeout=_number(get, "service_timeout", 5.0))
