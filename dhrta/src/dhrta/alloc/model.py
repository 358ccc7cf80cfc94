"""The allocation model of a PDDL problem, read off the domain's actions (no ROS):
one call that the offline tool and the planning side use.

:func:`infer_model` gives an :class:`AllocationModel`:

* ``caps``: capabilities (:mod:`dhrta.alloc.capabilities`), with every goal's
  capable robots narrowed to those whose achievement chain exists and lies in
  their reach, and its per-robot duration the chain's work plus the travel the
  chain implies beyond the goal's waypoint;
* ``travel``: per-robot travel times between the locations, from the movement
  actions (:mod:`dhrta.alloc.travel`), or None when the robots do not move;
* ``chains``: per goal and robot its :class:`dhrta.alloc.chains.Chain`;
* ``cooperation``: the goals one robot cannot achieve alone (not decomposable:
  they get no capable robot, with the reason, and are planned centrally);
* ``energy``, ``data``: the resource models (:mod:`dhrta.alloc.resources`);
  ``stores``: the unit stores the chains restore; ``unmodelled``: limiting robot
  fluents no model covers (reported, with a warning, by the caller); ``shared``:
  facts of no robot that the chains' steps hold while they run (a lander's free
  channel): per-robot plans that overlap on them must be serialised when merged.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Dict, List, Mapping, Optional, Tuple

from dhrta.alloc.capabilities import Analyzer, Capabilities
from dhrta.alloc.chains import Chain, Cooperation, goal_chains
from dhrta.alloc.resources import DataInfo, EnergyInfo, infer_data, infer_energy, unmodelled_resources
from dhrta.alloc.travel import TravelModel, infer_travel
from dhrta.pddl.model import Domain, Problem


@dataclass
class AllocationModel:
    caps: Capabilities
    travel: Optional[TravelModel] = None
    chains: Dict[str, Dict[str, Chain]] = field(default_factory=dict)
    cooperation: List[Cooperation] = field(default_factory=list)
    energy: Optional[EnergyInfo] = None
    data: Optional[DataInfo] = None
    stores: List[dict] = field(default_factory=list)
    unmodelled: List[str] = field(default_factory=list)
    shared: List[dict] = field(default_factory=list)  # {"fact", "actions"}: locks all robots share

    def non_decomposable(self) -> List[str]:
        """Names of the goals that need more than one agent."""
        return [c.goal for c in self.cooperation]

    def final_goals(self) -> List[str]:
        """Goals that are a robot's final position (keep them last in its plan)."""
        return [g for g, per in self.chains.items() if any(c.final for c in per.values())]

    def summary(self) -> dict:
        """JSON-ready description (what the allocation saw)."""
        return {
            "travel": None if self.travel is None else {
                "movers": self.travel.movers, "locations": len(self.travel.locations),
                "unreachable_pairs": {r: sum(1 for row in m for v in row if v is None)
                                      for r, m in self.travel.time.items()}},
            "energy_model": None if self.energy is None else {
                "function": self.energy.function, "refill_action": self.energy.refill_action,
                "recharge_points": [p["waypoint"] for p in self.energy.recharge_points]},
            "data_model": None if self.data is None else {
                "function": self.data.function, "empty_action": self.data.empty_action,
                "points": self.data.points, "threshold": self.data.empty_threshold,
                "single_use": self.data.single_use},
            "stores": self.stores,
            "unmodelled_resources": list(self.unmodelled),
            "not_decomposable": [c.to_dict() for c in self.cooperation],
            "final_goals": self.final_goals(),
            "shared_resources": self.shared,
        }


def infer_model(domain: Domain, problem: Problem, caps: Capabilities,
                distances: Optional[Mapping[Tuple[str, str], float]] = None,
                energy: bool = True, data: bool = True) -> AllocationModel:
    """The allocation model of ``problem`` (see the module doc).  ``caps`` is
    updated in place (capable robots, durations, reasons).  ``distances`` are
    the problem's metric distances when it has them (the energy model is then
    per metre, as for coordinates); else the travel model's seconds."""
    an = Analyzer(domain, problem, caps.robot_type)
    travel = None
    if caps.location_type:
        travel = infer_travel(domain, problem, an, caps.robots, caps.location_type, caps.at_predicate)
    locks: Dict[Tuple[str, ...], set] = {}
    chains, coop = goal_chains(an, caps, travel, locks)
    coop_by = {c.goal: c for c in coop}
    stores: Dict[str, dict] = {}
    for g in caps.goals:
        per = chains.get(g.name, {})
        if g.name in coop_by:
            g.robots, g.durations = [], {}
            g.reason = "not decomposable: " + coop_by[g.name].reason
            continue
        if not per:
            continue  # the chain search found nothing: keep the capability analysis' answer
        keep = [r for r in g.robots if r in per]
        if not keep and g.robots:
            g.reason = "no capable robot can reach the places the goal needs"
        g.robots = keep
        for r in keep:
            ch = per[r]
            if ch.final:
                g.durations[r] = 0.0
            elif len(ch.steps) > 1 or ch.restores or ch.travel > 0:
                g.durations[r] = ch.total
            for name in ch.restores:
                s = stores.setdefault(name, {"restore_action": name, "goals": 0})
                s["goals"] += 1
        g.durations = {r: d for r, d in g.durations.items() if r in keep}
    e = infer_energy(domain, problem, caps, dict(distances or {}), None if distances else travel) \
        if energy else None
    if e is not None and not distances:
        _action_consumption(domain, an, e, chains)
    d = infer_data(domain, problem, caps) if data else None
    modelled = [x.function for x in (e, d) if x is not None]
    unmodelled = unmodelled_resources(domain, caps, modelled)
    if not energy:
        unmodelled = [u for u in unmodelled if u not in modelled]
    shared = [{"fact": "(" + " ".join(f) + ")", "actions": sorted(acts)} for f, acts in sorted(locks.items())]
    return AllocationModel(caps, travel, chains, coop, e, d,
                           sorted(stores.values(), key=lambda s: s["restore_action"]), unmodelled, shared)


def _action_consumption(domain: Domain, an: Analyzer, energy: EnergyInfo,
                        chains: Dict[str, Dict[str, Chain]]) -> None:
    """Per robot, the energy its goal chains' steps use per second of work (the
    largest over its chains), as the model's ``per_action_second``."""
    from dhrta.pddl.model import numeric_effects
    for r, model in energy.robots.items():
        rates = []
        for per in chains.values():
            ch = per.get(r)
            if ch is None or ch.work <= 0:
                continue
            used = 0.0
            for st in ch.steps:
                a = domain.action(st.action)
                if a is None:
                    continue
                b = {p: v for (p, _), v in zip(a.params, st.args) if not v.startswith("?")}
                for op, lhs, expr in numeric_effects(a.effect):
                    if op == "decrease" and isinstance(lhs, tuple) and lhs[0] == energy.function:
                        v = an.number(expr, b)
                        used += v if v is not None else 0.0
            rates.append(used / ch.work)
        if rates:
            model["per_action_second"] = max(rates)
