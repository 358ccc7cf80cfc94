#pragma once
/// \file allocation_types.h
/// \brief The data of the DHRTA allocation core (Carreno, Pairet, Petillot, Petrick,
/// ICAPS 2020): robots, goals, the mission, locations and travel-time functions,
/// resource models (ours), the configuration, Status, per-robot allocation state.
/// Plain C++17, no ROS.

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
  /// Energy per second this robot takes on when recharging (a refuel rate of its
  /// own); 0 = the recharge point's rate.
  double recharge_rate = 0.0;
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
  /// A final state of the robot (where it must end, e.g. parked or pointing): the
  /// estimates count it after the robot's other goals, and results list it last.
  bool final = false;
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
  /// CPU-time safety net of the improvement phase (the one default); the wall clock
  /// stops it at 4x that plus 5 s
  double improve_time_budget_s = 0.5;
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

}  // namespace dhrta
