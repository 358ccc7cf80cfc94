#pragma once
/// \file allocation.h
/// \brief The DHRTA allocation core: capability analysis, Robot Distribution (RD)
/// and Goal Allocation (GA) of Carreno, Pairet, Petillot, Petrick, "A Decentralised
/// Strategy for Heterogeneous AUV Missions via Goal Distribution and Temporal
/// Planning", ICAPS 2020 (Eqs. 1-5), plus an improvement phase of our own.
///
/// Plain C++17, no ROS: the service nodes in src/nodes wrap it.  The parts live in
/// allocation_types.h, kmeans.h, assignment.h, route.h, energy.h and improve.h;
/// this header includes them all and declares RD, GA and the whole pipeline.

#include <cstddef>
#include <string>
#include <vector>

#include "dhrta/allocation_types.h"
#include "dhrta/assignment.h"
#include "dhrta/energy.h"
#include "dhrta/improve.h"
#include "dhrta/kmeans.h"
#include "dhrta/route.h"

namespace dhrta
{

/// Result of Robot Distribution (paper Eqs. 1-3).
struct Distribution
{
  std::vector<Point> centroids;           ///< k-means region means
  std::vector<int> goal_region;           ///< per goal: its region
  std::vector<std::vector<int>> weights;  ///< w(r, S): goals robot r can do in region S
  std::vector<int> robot_region;          ///< per robot: assigned region, -1 if none
  std::vector<int> first_goal;            ///< per robot: closest goal of its region, -1 if none
};

/// The whole allocation.
struct Allocation
{
  Distribution distribution;
  std::vector<RobotAllocation> robots;  ///< same order as Mission::robots
  std::vector<Unallocated> unallocated;
  double makespan_before_improvement = 0.0;  ///< max robot makespan after GA
  double makespan = 0.0;                     ///< max robot makespan of the result
  bool improvement_ran = false;              ///< config.improve was on
  ImprovementStats improvement;              ///< filled when improvement_ran
};

/// A letter, then letters, digits, '-' or '_': a name the PDDL problems accept
/// (the rule of the mission loader and of auv_sim's isPddlIdentifier).
bool isPddlIdentifier(const std::string& s);

/// Check a mission and config; the message names the offending robot, goal or field:
/// names are PDDL identifiers, robots, goals, capabilities of a robot, recharge and
/// surface points are unique, and no robot is named as a waypoint (one PDDL object each).
Status validate(const Mission& mission, const AllocationConfig& config);

/// Capability analysis: can robot r achieve goal g (goal_a_r)?
bool capable(const Robot& robot, const Goal& goal);

/// Robot Distribution: k-means regions, weights w(r,S), optimal robot<->region
/// assignment maximising sum w (Eq. 2), closest first goal per robot.
/// k = config.k, or the number of robots when 0.  A region without goals
/// (fewer distinct goal positions than k) has weight 0 for every robot; a
/// robot assigned to a region holding none of its goals (or none reachable)
/// gets first_goal -1 and starts GA from its start.  With more robots than
/// regions the surplus robots get robot_region -1 (rectangular assignment).
/// First goal: least travel time from the start, ties to the lowest goal index.
Status robotsDistribution(const Mission& mission, const AllocationConfig& config, const TravelTimeFn& travel,
                          Distribution* out);

/// The GA starting state RD leaves: every robot at its start, makespan 0,
/// then (when it has one) at its first goal with makespan = travel + duration.
std::vector<RobotAllocation> initialState(const Mission& mission, const TravelTimeFn& travel,
                                          const Distribution& distribution);

/// Goal Allocation (Eqs. 4-5) of every goal not yet in `state`, starting from
/// each robot's `state` (position, makespan, goals).  Each round gives the
/// cheapest (goal, robot) pair by goalCost() (ties: lowest goal index, then
/// lowest robot index) to that robot, which moves there and adds travel +
/// duration to its makespan.  `*unallocated` is replaced by the goals no robot
/// is capable of and the goals unreachable for every capable robot.
/// Incremental: only the assigned robot's costs are recomputed, so the travel
/// function is called O(G^2 + G*R) times; a goal whose best robot was the one
/// just assigned and got dearer rescans its R cached costs (contiguous, no
/// travel calls; O(G R) comparisons per round in the worst case).  Result
/// identical to goalAllocationNaive().
Status goalAllocation(const Mission& mission, const AllocationConfig& config, const TravelTimeFn& travel,
                      std::vector<RobotAllocation>* state, std::vector<Unallocated>* unallocated);

/// Same contract and result as goalAllocation(), computed the straightforward
/// way: every round recomputes every (goal, robot) cost, O(G^2 R).  Kept as
/// the reference the incremental version is tested and benchmarked against.
Status goalAllocationNaive(const Mission& mission, const AllocationConfig& config, const TravelTimeFn& travel,
                           std::vector<RobotAllocation>* state, std::vector<Unallocated>* unallocated);

/// Eq. 5 as fixed by the paper's Fig. 3 example:
/// cost_r(g) = gamma (M_r + duration(g)) + (1 - gamma) travel_r(pos_r, g);
/// +infinity when the travel time is infinite or NaN.  Capability is checked
/// by the caller (an incapable robot's cost is +infinity).
double goalCost(double gamma, double robot_makespan, double goal_duration, double travel_time);

/// RD, then GA, then (config.improve) the improvement phase.
Status allocate(const Mission& mission, const AllocationConfig& config, const TravelTimeFn& travel,
                Allocation* out);

}  // namespace dhrta
