#pragma once
/// \file energy.h
/// \brief The route estimate with the energy and data-buffer models (ours, beyond
/// the paper): recharge and broadcast detours.  Implemented in src/core/energy.cpp.

#include <cstddef>
#include <vector>

#include "dhrta/allocation_types.h"

namespace dhrta
{

/// Estimate of one robot doing `goals` in order, counting its energy model
/// (when enabled): before a goal whose travel + execution energy plus the
/// reserve to reach the nearest recharge point afterwards exceeds what is left,
/// the robot detours via the recharge point minimising the detour (reachable
/// with the energy left), recharges to full and continues.  With a data model
/// (and surface points), before a goal whose data would overflow the buffer
/// the robot detours via the surface point minimising the detour, broadcasts
/// (SurfacePoint::duration) and empties the buffer; a recharge, when also
/// needed, comes first.  Detour legs are Euclidean scaled by the tortuosity
/// of the leg they replace (travel-function length over straight-line
/// length, >= 1), so a detour is never shorter than the direct leg; energy
/// per metre uses travel time x speed.  A goal that cannot be reached even
/// from a full recharge makes the estimate infeasible (makespan +infinity).
/// Without energy and data models this equals routeMakespan().
struct RouteEstimate
{
  double makespan = 0.0;
  double travel = 0.0;        ///< travel time including detours
  double recharge_time = 0.0;
  int recharges = 0;
  bool feasible = true;
  int broadcasts = 0;
  double broadcast_time = 0.0;
};
RouteEstimate estimateRoute(const Mission& mission, const TravelTimeFn& travel, std::size_t robot,
                            const std::vector<std::size_t>& goals);

}  // namespace dhrta
