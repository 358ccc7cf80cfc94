#pragma once
/// \file simulator.h
/// \brief The multi-AUV kinematic simulator (no ROS): vehicles of a mission, each
/// with 6-DOF kinematics (kinematics.h), a LOS path follower (controller.h) and a
/// battery (energy.h), in one world (world.h), advanced at a fixed step dt.
///
/// Tasks: a vehicle runs at most one task at a time — follow a path, or a timed
/// action (take-image, ..., recharge, broadcast).  Starting a task returns at once
/// (accepted with an id, or refused with a reason); a running task is stepped by
/// step() and ends Succeeded or Failed with a message; a new task preempts the
/// running one (Preempted).  An empty battery stops the vehicle ("battery empty")
/// until it recharges at a dock; failVehicle() stops it for good.

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "auv_sim/controller.h"
#include "auv_sim/energy.h"
#include "auv_sim/kinematics.h"
#include "auv_sim/mission.h"
#include "auv_sim/world.h"

namespace auv_sim
{

/// Settings of a simulation (the node fills this from its parameters).
struct SimConfig
{
  double dt = 0.05;                 ///< integration step, sim s
  double action_radius = 5.0;       ///< m, see World
  FollowerConfig follower;          ///< LOS tuning and default acceptance radius

  /// "" when valid, else the reason.
  std::string validate() const;
};

enum class TaskStatus
{
  Running,
  Succeeded,
  Failed,
  Preempted
};
std::string toString(TaskStatus s);

/// A timed action request (see dhrta_msgs/PerformAction.action).
struct ActionRequest
{
  std::string type;      ///< "take-image", ..., "recharge", "broadcast"
  std::string target;
  std::string argument;  ///< manipulate-valve: "open" | "closed" | "" (toggle)
  double duration = 0.0; ///< sim s; recharge: <= 0 means until full
};

/// State of one task, by id.
struct TaskReport
{
  std::uint64_t id = 0;
  std::string vehicle;
  std::string kind;  ///< "follow_path" or the action type
  TaskStatus status = TaskStatus::Running;
  std::string message;
  double started = 0.0;   ///< sim time
  double elapsed = 0.0;   ///< sim s
  double progress = 0.0;  ///< 0..1
  double distance_travelled = 0.0;
  double distance_remaining = 0.0;
  double cross_track_error = 0.0;
  double energy_delta = 0.0;  ///< battery change during the task
};

/// Answer to a task request: accepted (id > 0) or refused with a reason.
struct StartResult
{
  bool accepted = false;
  std::string message;
  std::uint64_t id = 0;
};

/// Read-only state of one vehicle.
struct VehicleState
{
  VehicleSpec spec;
  KinematicLimits limits;
  Vector6 eta = Vector6::Zero();
  Vector6 nu = Vector6::Zero();
  double odometer = 0.0;
  bool failed = false;          ///< fail_vehicle: stopped for good
  bool battery_empty = false;   ///< stopped until recharged
  std::string failure_reason;
  std::uint64_t task = 0;       ///< running task id, 0 = idle
};

class Simulator
{
public:
  /// \throws std::invalid_argument when cfg.validate() reports a problem.
  Simulator(const Mission& mission, const SimConfig& cfg);

  double time() const { return time_; }
  double dt() const { return cfg_.dt; }
  const SimConfig& config() const { return cfg_; }
  const World& world() const { return world_; }
  const Mission& mission() const { return world_.mission(); }

  std::size_t vehicleCount() const { return vehicles_.size(); }
  /// Index of the vehicle called `name`, or -1.
  int index(const std::string& name) const;
  const VehicleState& vehicle(std::size_t i) const { return vehicles_.at(i).state; }
  double battery(std::size_t i) const { return vehicles_.at(i).battery.level(); }
  const Battery& batteryOf(std::size_t i) const { return vehicles_.at(i).battery; }
  /// The path the vehicle is following (empty when not following).
  const std::vector<Eigen::Vector3d>& currentPath(std::size_t i) const { return vehicles_.at(i).follower.path(); }
  /// idle | following | acting | failed | battery-empty
  std::string mode(std::size_t i) const;
  /// "" when idle, else e.g. "follow_path" or "take-image wp3".
  std::string activity(std::size_t i) const;

  /// Follow `points` (world frame).  acceptance_radius <= 0: the config default.
  StartResult followPath(const std::string& vehicle, const std::vector<Eigen::Vector3d>& points,
                         double acceptance_radius = 0.0);
  /// Start a timed action at the current pose.
  StartResult performAction(const std::string& vehicle, const ActionRequest& req);
  /// Stop the running task of `vehicle` (Preempted); false when none runs.
  bool cancel(const std::string& vehicle, const std::string& why = "cancelled");
  /// Stop `vehicle` for good; its running task fails "vehicle failed: <reason>".
  Outcome failVehicle(const std::string& vehicle, const std::string& reason);

  /// The report of task `id` (nullptr when unknown).
  const TaskReport* report(std::uint64_t id) const;

  /// Advance every vehicle by one step dt.
  void step();
  /// Advance by whole steps until `seconds` more sim time has passed.
  void advance(double seconds);

private:
  struct Vehicle
  {
    VehicleState state;
    Battery battery;
    PathFollower follower;
    ActionType action = ActionType::TakeImage;
    ActionRequest request;
    double dock_rate = 0.0;
    double energy_at_start = 0.0;
  };

  void stepVehicle(Vehicle& v);
  void finish(Vehicle& v, TaskStatus status, const std::string& message);
  StartResult refuse(const std::string& message) const { return {false, message, 0}; }
  StartResult begin(Vehicle& v, const std::string& kind);
  TaskReport& current(Vehicle& v) { return reports_.at(v.state.task); }
  Eigen::Vector3d position(const Vehicle& v) const { return v.state.eta.head<3>(); }

  SimConfig cfg_;
  World world_;
  WaterColumn water_;
  std::vector<Vehicle> vehicles_;
  std::map<std::uint64_t, TaskReport> reports_;
  std::uint64_t next_id_ = 1;
  double time_ = 0.0;
  std::uint64_t steps_ = 0;
};

}  // namespace auv_sim
