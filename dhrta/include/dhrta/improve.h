#pragma once
/// \file improve.h
/// \brief The improvement phase after Goal Allocation (ours, beyond the paper):
/// local search against the estimated mission makespan.  Implemented in src/core/improve.cpp.

#include <vector>

#include "dhrta/allocation_types.h"

namespace dhrta
{

/// What the improvement phase did.
struct ImprovementStats
{
  double makespan_before = 0.0;  ///< estimated mission makespan before
  double makespan_after = 0.0;   ///< ... and after (never larger)
  int iterations = 0;            ///< accepted moves
  int relocations = 0;           ///< 1-3 consecutive goals moved to another robot, or one goal within a robot
  int swaps = 0;                 ///< goals, or the tails of two routes, exchanged between two robots
  int reversals = 0;             ///< 2-opt segment reversals within a robot
  int kicks = 0;                 ///< iterated-local-search perturbations tried
  int kicks_improved = 0;        ///< ... that led to a better allocation
  bool local_optimum = false;    ///< stopped because no move improves
  bool budget_exhausted = false; ///< stopped by the time budget (CPU time, or its wall-clock limit)
  double seconds = 0.0;          ///< wall-clock time spent
};

/// Improvement phase (ours, beyond the paper): deterministic local search over
/// relocate (a goal to another capable robot or another position), swap (two
/// goals between two robots), tail exchange (2-opt*: two robots trade the
/// rest of their routes from some position on) and 2-opt (reverse a segment
/// of one robot's order).  A move is accepted only if it lowers the estimated mission
/// makespan (max over robots of travel + execution), or keeps it and lowers
/// the sum over robots; with energy models the estimate is estimateRoute()'s
/// and a move that makes fewer robots infeasible always wins.  Stops at a local optimum, after
/// config.improve_max_iterations moves, or at config.improve_time_budget_s.
/// Never makes the estimate worse; every goal stays with a capable robot.
Status improveAllocation(const Mission& mission, const AllocationConfig& config, const TravelTimeFn& travel,
                         std::vector<RobotAllocation>* state, ImprovementStats* stats);

}  // namespace dhrta
