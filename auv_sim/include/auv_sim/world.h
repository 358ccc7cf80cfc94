#pragma once
/// \file world.h
/// \brief Mission-relevant world state (no ROS): valves of the BOP structures and
/// the records of what has been imaged, sampled, identified, inspected, turned and
/// broadcast.  These are the effects of the six task types of the paper (Carreno et
/// al. 2020, "Experimental domain": take an image of a POI, take rock / soil samples,
/// identify a structure, inspect a valve, turn a valve) plus broadcasting data at a
/// surface point.

#include <Eigen/Dense>

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "auv_sim/mission.h"

namespace auv_sim
{

/// The action types a vehicle can perform at its pose.
enum class ActionType
{
  TakeImage,
  TakeRockSample,
  TakeSoilSample,
  IdentifyStructure,
  InspectValve,
  ManipulateValve,
  Recharge,
  Broadcast
};

/// Parse "take-image", ..., "recharge", "broadcast"; nullopt when unknown.
std::optional<ActionType> parseActionType(const std::string& s);
std::string toString(ActionType t);
/// True for the types that need the capability of the same name (all but recharge, broadcast).
bool needsCapability(ActionType t);

/// Outcome of a check or an effect: ok, or a reason.
struct Outcome
{
  bool ok = true;
  std::string message;
  static Outcome success(std::string m = "") { return {true, std::move(m)}; }
  static Outcome failure(std::string m) { return {false, std::move(m)}; }
};

class World
{
public:
  /// \param action_radius how close (m) a vehicle must be to act on a target: its
  /// distance to a waypoint, or to a structure's surface (beyond the safety margin).
  World(const Mission& mission, double action_radius);

  /// Whether a vehicle at `position` can perform `type` on `target` (names as in
  /// PerformAction.action; recharge/broadcast accept "" = the nearest dock/surface point).
  Outcome checkReach(ActionType type, const std::string& target, const Eigen::Vector3d& position) const;

  /// Record the effect of a completed action by `vehicle`.
  Outcome apply(ActionType type, const std::string& target, const std::string& argument,
                const std::string& vehicle, const Eigen::Vector3d& position);

  /// The dock a recharge at `position` with `target` uses (nullptr when none in reach).
  const Dock* dockFor(const std::string& target, const Eigen::Vector3d& position) const;

  std::optional<std::string> valveState(const std::string& valve) const;
  const std::map<std::string, std::string>& valveStates() const { return valves_; }
  const std::string& valveStructure(const std::string& valve) const { return valve_structure_.at(valve); }

  const std::set<std::string>& imaged() const { return imaged_; }
  const std::set<std::string>& rockSampled() const { return rock_; }
  const std::set<std::string>& soilSampled() const { return soil_; }
  const std::set<std::string>& identified() const { return identified_; }
  const std::set<std::string>& inspected() const { return inspected_; }
  const std::set<std::string>& manipulated() const { return manipulated_; }
  const std::vector<std::string>& broadcasts() const { return broadcasts_; }
  /// Incremented on every change (the node republishes the latched state then).
  unsigned long revision() const { return revision_; }

  const Mission& mission() const { return mission_; }
  double actionRadius() const { return action_radius_; }

private:
  const Structure* structureOf(const std::string& target) const;
  Outcome reachStructure(const Structure& s, const Eigen::Vector3d& p) const;
  Outcome reachWaypoint(const std::string& name, const Eigen::Vector3d& p) const;
  const Waypoint* nearestOf(const std::vector<std::string>& waypoints, const Eigen::Vector3d& p,
                            std::string* which) const;

  Mission mission_;
  double action_radius_;
  std::map<std::string, std::string> valves_;           ///< valve -> "open"/"closed"
  std::map<std::string, std::string> valve_structure_;  ///< valve -> structure
  std::set<std::string> imaged_, rock_, soil_, identified_, inspected_, manipulated_;
  std::vector<std::string> broadcasts_;
  unsigned long revision_ = 0;
};

}  // namespace auv_sim
