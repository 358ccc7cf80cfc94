#pragma once
/// \file allocation.h
/// \brief The DHRTA allocation core: capability analysis, Robot Distribution (RD)
/// and Goal Allocation (GA) of Carreno, Pairet, Petillot, Petrick, "A Decentralised
/// Strategy for Heterogeneous AUV Missions via Goal Distribution and Temporal
/// Planning", ICAPS 2020 (Eqs. 1-5), plus an improvement phase of our own.
///
/// Plain C++17, no ROS: the service nodes in src/nodes wrap it.

#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace dhrta
{

/// A point in the mission frame (ENU metres, z up, depth negative).
struct Point
{
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

/// A robot of the fleet.
struct Robot
{
  std::string name;                       ///< unique, a valid PDDL identifier
  std::vector<std::string> capabilities;  ///< capability names (e.g. "take-image")
  Point start;                            ///< start position
  std::string start_waypoint;             ///< optional: start waypoint name (for distance matrices)
  double speed = 1.0;                     ///< cruise speed, m/s (> 0)
};

/// A mission goal: one task at one waypoint needing one capability.
struct Goal
{
  std::string name;        ///< unique goal id
  std::string type;        ///< task type / goal predicate (informational)
  std::string waypoint;    ///< waypoint where the goal is achieved
  Point position;          ///< position of that waypoint
  std::string capability;  ///< required capability; empty = every robot can do it
  double duration = 0.0;   ///< execution time of the task, s (>= 0)
};

/// The allocation input.
struct Mission
{
  std::vector<Robot> robots;
  std::vector<Goal> goals;
};

/// A place a robot can be: its start, or the waypoint of a goal.
struct Location
{
  enum class Kind
  {
    kStart,  ///< the start of robot `index`
    kGoal    ///< the waypoint of goal `index`
  };
  Kind kind = Kind::kStart;
  std::size_t index = 0;
};

/// Travel time (s) of robot `robot` from `from` to `to`;
/// +infinity when the move is impossible (unreachable).
using TravelTimeFn = std::function<double(std::size_t robot, const Location& from, const Location& to)>;

/// Euclidean distance / robot speed: the default travel time.
TravelTimeFn euclideanTravelTime(const Mission& mission);

/// Tunables of RD, GA and the improvement phase.
struct AllocationConfig
{
  double gamma = 0.45;             ///< Eq. 5 weight of makespan vs distance, in [0, 1]
  int k = 0;                       ///< number of RD regions; 0 = number of robots
  unsigned seed = 1;               ///< k-means++ seed (fixed: results are reproducible)
  int kmeans_max_iterations = 100;
  bool improve = true;             ///< run the improvement phase after GA
  double improve_time_budget_s = 0.05;  ///< wall-clock budget of the improvement phase
};

/// Outcome of a call: ok, or an error message naming the offending item.
struct Status
{
  bool ok = true;
  std::string message;
  static Status success() { return {}; }
  static Status error(std::string msg) { return {false, std::move(msg)}; }
};

/// A goal that could not be allocated, and why.
struct Unallocated
{
  std::size_t goal = 0;  ///< index into Mission::goals
  std::string reason;    ///< e.g. "no robot has capability 'take-image'"
};

/// Result of Robot Distribution (paper Eqs. 1-3).
struct Distribution
{
  std::vector<Point> centroids;           ///< k-means region means
  std::vector<int> goal_region;           ///< per goal: its region
  std::vector<std::vector<int>> weights;  ///< w(r, S): goals robot r can do in region S
  std::vector<int> robot_region;          ///< per robot: assigned region, -1 if none
  std::vector<int> first_goal;            ///< per robot: closest goal of its region, -1 if none
};

/// Per-robot allocation state: where it is and what it does, in order.
struct RobotAllocation
{
  std::vector<std::size_t> goals;  ///< ordered goal indices
  Location position;               ///< location after its last goal
  double makespan = 0.0;           ///< accumulated travel + execution time, s
  double travel = 0.0;             ///< accumulated travel time, s
};

/// The whole allocation.
struct Allocation
{
  Distribution distribution;
  std::vector<RobotAllocation> robots;  ///< same order as Mission::robots
  std::vector<Unallocated> unallocated;
  double makespan_before_improvement = 0.0;  ///< max robot makespan after GA
  double makespan = 0.0;                     ///< max robot makespan of the result
};

/// Check a mission and config; the message names the offending robot, goal or field.
Status validate(const Mission& mission, const AllocationConfig& config);

/// Capability analysis: can robot r achieve goal g (goal_a_r)?
bool capable(const Robot& robot, const Goal& goal);

/// Robot Distribution: k-means regions, weights w(r,S), optimal robot<->region
/// assignment maximising sum w (Eq. 2), closest first goal per robot.
Status robotsDistribution(const Mission& mission, const AllocationConfig& config, const TravelTimeFn& travel,
                          Distribution* out);

/// Goal Allocation (Eqs. 4-5) of every goal not yet in `state`, starting from
/// each robot's `state` (position, makespan, goals).  Incremental: O(G^2 + G*R).
Status goalAllocation(const Mission& mission, const AllocationConfig& config, const TravelTimeFn& travel,
                      std::vector<RobotAllocation>* state, std::vector<Unallocated>* unallocated);

/// RD, then GA, then (config.improve) the improvement phase.
Status allocate(const Mission& mission, const AllocationConfig& config, const TravelTimeFn& travel,
                Allocation* out);

}  // namespace dhrta
