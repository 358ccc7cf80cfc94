"""Planning side of dhrta: plans, planners, validation (no ROS inside)."""
from dhrta.planning.plan import (PlanParseError, TimedAction, format_plan, merge_plans, parse_last_plan, parse_plan,
                   plan_makespan)
from dhrta.planning.planners import (PLANNER_NAMES, CommandPlanner, KairosPlanner, LpgPlanner, Planner, PlanJob, PlanResult,
                       PortfolioPlanner, make_planner, plan_many)
from dhrta.planning.validate import ValidationResult, validate_plan

__all__ = [
    "PlanParseError", "TimedAction", "format_plan", "merge_plans", "parse_last_plan", "parse_plan",
    "plan_makespan", "PLANNER_NAMES", "CommandPlanner", "KairosPlanner", "LpgPlanner", "Planner", "PlanJob",
    "PlanResult", "PortfolioPlanner", "make_planner", "plan_many", "ValidationResult", "validate_plan",
]
