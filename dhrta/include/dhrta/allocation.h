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

/// Optional energy model of a robot (ours, beyond the paper).  Consumption is
/// per metre travelled plus per second of action; capacity 0 = no limit (the
/// paper's model).  Only the makespan *estimate* (and so the improvement
/// phase) sees it; the paper's RD and GA are unchanged.
struct EnergyModel
{
  double capacity = 0.0;           ///< battery capacity (any unit, e.g. Wh); 0 = unlimited
  double initial = -1.0;           ///< energy at the start; < 0 = full
  double per_metre = 0.0;          ///< consumption per metre travelled (>= 0)
  double per_action_second = 0.0;  ///< consumption per second of goal execution (>= 0)
  bool enabled() const { return capacity > 0.0; }
};

/// A place where robots recharge (e.g. a docking station), at `rate` energy per second.
struct RechargePoint
{
  std::string name;
  Point position;
  double rate = 1.0;  ///< > 0
};

/// Optional data-buffer model of a robot (ours, beyond the paper): goals add
/// Goal::data units to a buffer of `capacity` units, which the robot empties
/// at a surface point (a broadcast).  capacity 0 = no limit.  Like the energy
/// model it only changes the makespan estimate (and so the improvement phase).
struct DataModel
{
  double capacity = 0.0;  ///< buffer capacity, units; 0 = unlimited
  double initial = 0.0;   ///< units in the buffer at the start (>= 0)
  bool enabled() const { return capacity > 0.0; }
};

/// A place where robots empty their data buffer, taking `duration` seconds.
struct SurfacePoint
{
  std::string name;
  Point position;
  double duration = 0.0;  ///< broadcast time, s (>= 0)
};

/// A robot of the fleet.
struct Robot
{
  std::string name;                       ///< unique, a valid PDDL identifier
  std::vector<std::string> capabilities;  ///< capability names (e.g. "take-image")
  Point start;                            ///< start position
  std::string start_waypoint;             ///< optional: start waypoint name (for distance matrices)
  double speed = 1.0;                     ///< cruise speed, m/s (> 0)
  EnergyModel energy;                     ///< optional energy limit (ours)
  DataModel data;                         ///< optional data-buffer limit (ours)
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
  double data = 0.0;       ///< data units it records (robots with a DataModel), >= 0
};

/// The allocation input.
struct Mission
{
  std::vector<Robot> robots;
  std::vector<Goal> goals;
  std::vector<RechargePoint> recharge_points;  ///< used by robots with an energy model
  std::vector<SurfacePoint> surface_points;    ///< used by robots with a data model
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
  /// k-means runs from successive k-means++ seedings of the same RNG stream;
  /// the one with the least within-region sum of squares wins (ties: the
  /// earliest).  0 = auto: 10 when G*k <= 2e4, 3 when <= 2e5, else 1.
  int kmeans_restarts = 0;
  bool improve = true;             ///< run the improvement phase after GA
  double improve_time_budget_s = 0.05;  ///< wall-clock budget of the improvement phase
  /// Cap on accepted improvement moves: the phase stops at a local optimum or
  /// after this many moves, so (budget permitting) the result does not depend
  /// on machine speed.  The time budget is only a safety net.
  int improve_max_iterations = 1000;
  /// Iterated local search after the descent: stop after this many kicks in
  /// a row that do not improve the best allocation (0 = descent only).  The
  /// kicks use a std::mt19937 seeded with `seed`: deterministic.
  int improve_kicks = 60;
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
  int recharges = 0;               ///< recharge detours of the estimate (energy model only)
  double recharge_time = 0.0;      ///< time spent recharging in the estimate, s
  bool energy_feasible = true;     ///< false: some goal cannot be reached even after recharging
  int broadcasts = 0;              ///< data-offload detours of the estimate (data model only)
  double broadcast_time = 0.0;     ///< time spent broadcasting in the estimate, s
};

/// What the improvement phase did.
struct ImprovementStats
{
  double makespan_before = 0.0;  ///< estimated mission makespan before
  double makespan_after = 0.0;   ///< ... and after (never larger)
  int iterations = 0;            ///< accepted moves
  int relocations = 0;           ///< 1-3 consecutive goals moved to another robot, or one goal within a robot
  int swaps = 0;                 ///< goals exchanged between two robots
  int reversals = 0;             ///< 2-opt segment reversals within a robot
  int kicks = 0;                 ///< iterated-local-search perturbations tried
  int kicks_improved = 0;        ///< ... that led to a better allocation
  bool local_optimum = false;    ///< stopped because no move improves
  bool budget_exhausted = false; ///< stopped by the wall-clock budget
  double seconds = 0.0;          ///< wall-clock time spent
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

/// Check a mission and config; the message names the offending robot, goal or field.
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

/// Result of k-means.
struct KMeansResult
{
  std::vector<Point> centroids;  ///< k entries (a region with no goal keeps its seed position)
  std::vector<int> labels;       ///< per point: index of its centroid
  int iterations = 0;            ///< Lloyd iterations run (of the chosen restart)
  double inertia = 0.0;          ///< within-region sum of squared distances
};

/// k-means (Lloyd, as used by RD, paper Eq. 1) with k-means++ seeding from a
/// std::mt19937 seeded with `seed`.  Deterministic for a given input and seed.
/// Ties go to the lowest centroid index.  An empty cluster is re-seeded with
/// the point farthest from its centroid (taken from a cluster with more than
/// one point); when there are fewer distinct points than k, the surplus
/// centroids duplicate the first centroid and stay empty (RD gives them
/// weight 0).  With restarts > 1 the seeding + Lloyd run is repeated on the
/// same RNG stream and the least-inertia result kept.  \pre k >= 1, points not empty.
KMeansResult kmeans(const std::vector<Point>& points, int k, unsigned seed, int max_iterations = 100,
                    int restarts = 1);

/// Optimal assignment (Hungarian / Kuhn-Munkres, O(n^2 m)) on a rectangular
/// weight matrix rows x cols, maximising the sum of the chosen weights
/// (paper Eq. 2).  Returns per row the chosen column, or -1 when there are
/// more rows than columns and the row got none.  Every column is used at most once.
std::vector<int> maxWeightAssignment(const std::vector<std::vector<double>>& weights);

/// Estimated makespan of one robot doing `goals` in order from its start:
/// sum of travel times plus execution times (no return).  Sets *travel_out
/// (when not null) to the travel part.
double routeMakespan(const Mission& mission, const TravelTimeFn& travel, std::size_t robot,
                     const std::vector<std::size_t>& goals, double* travel_out = nullptr);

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

/// Improvement phase (ours, beyond the paper): deterministic local search over
/// relocate (a goal to another capable robot or another position), swap (two
/// goals between two robots) and 2-opt (reverse a segment of one robot's
/// order).  A move is accepted only if it lowers the estimated mission
/// makespan (max over robots of travel + execution), or keeps it and lowers
/// the sum over robots; with energy models the estimate is estimateRoute()'s
/// and a move that makes fewer robots infeasible always wins.  Stops at a local optimum, after
/// config.improve_max_iterations moves, or at config.improve_time_budget_s.
/// Never makes the estimate worse; every goal stays with a capable robot.
Status improveAllocation(const Mission& mission, const AllocationConfig& config, const TravelTimeFn& travel,
                         std::vector<RobotAllocation>* state, ImprovementStats* stats);

/// RD, then GA, then (config.improve) the improvement phase.
Status allocate(const Mission& mission, const AllocationConfig& config, const TravelTimeFn& travel,
                Allocation* out);

}  // namespace dhrta
