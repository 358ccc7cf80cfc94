"""Settings a mission sends with its GoalAllocation requests (no ROS): the
mission's gamma reaches the allocation node with each request, so the node's
configured gamma never silently replaces it."""
from __future__ import annotations

from typing import Optional


def request_settings(gamma: Optional[float]) -> dict:
    """``use_gamma``/``gamma`` fields of a GoalAllocation request: the mission's
    gamma when it gives one, else the node's (``use_gamma`` false)."""
    if gamma is None:
        return {"use_gamma": False, "gamma": 0.0}
    return {"use_gamma": True, "gamma": float(gamma)}
