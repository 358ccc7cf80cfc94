#pragma once
/// \file mission.h
/// \brief The world and fleet of a mission file, as plain structs (no ROS).
///
/// One YAML file describes a mission (see auv_sim/config/test_mission.yaml):
/// the vehicles with their kinematic limits and energy model, the waypoints, the
/// BOP structures (vertical cylinders standing on the seabed, with valves), the
/// recharge docks and the surface points.  Frame `world`: ENU, z up, sea surface
/// z = 0, depth negative (as UUV Simulator).  Goals and planner settings live in
/// the same file but are read by the mission coordinator, not here.

#include <stdexcept>
#include <string>
#include <vector>

namespace auv_sim
{

/// Raised by loadMission(); what() is "FILE:LINE: FIELD: problem".
class MissionError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// Energy model of one vehicle (energy units are arbitrary but consistent, e.g. Wh).
struct EnergySpec
{
  double capacity = 1000.0;          ///< full battery
  double initial = 1000.0;           ///< level at start (0 <= initial <= capacity)
  double per_metre = 0.1;            ///< consumption per metre travelled
  double per_action_second = 0.05;   ///< consumption per second of a (non-navigation) action
};

/// One vehicle of the fleet.
struct VehicleSpec
{
  std::string name;                       ///< unique, valid PDDL identifier
  std::vector<std::string> capabilities;  ///< e.g. take-image, inspect-valve
  double x = 0.0, y = 0.0, z = -10.0;     ///< start position
  double yaw = 0.0;                       ///< start heading, rad (ENU: 0 = east)
  double speed = 1.5;                     ///< cruise surge speed, m/s
  double max_yaw_rate = 0.3;              ///< rad/s
  double turning_radius = 8.0;            ///< m, minimum
  double max_pitch = 0.35;                ///< rad, maximum climb/dive angle
  double max_depth_rate = 0.5;            ///< m/s
  EnergySpec energy;
};

/// A named point of interest.
struct Waypoint
{
  std::string name;
  double x = 0.0, y = 0.0, z = 0.0;
};

/// A valve on a structure.
struct Valve
{
  std::string name;
  std::string state = "closed";  ///< "open" or "closed"
};

/// A BOP structure: a vertical cylinder from the seabed up to seabed + height.
struct Structure
{
  std::string name;
  double x = 0.0, y = 0.0;
  double radius = 3.0;   ///< m
  double height = 10.0;  ///< m above the seabed
  std::vector<Valve> valves;
};

/// A recharge dock at a waypoint.
struct Dock
{
  std::string name;
  std::string waypoint;
  double rate = 5.0;  ///< energy per second while recharging
};

/// A surface point where recorded data can be broadcast.
struct SurfacePoint
{
  std::string name;
  std::string waypoint;
};

/// Everything auv_sim needs from a mission file.
struct Mission
{
  std::string name;
  double seabed_z = -100.0;     ///< z of the (flat) seabed, negative
  double safety_margin = 2.0;   ///< clearance kept from every structure, m
  std::vector<VehicleSpec> vehicles;
  std::vector<Waypoint> waypoints;
  std::vector<Structure> structures;
  std::vector<Dock> docks;
  std::vector<SurfacePoint> surface_points;

  const Waypoint* findWaypoint(const std::string& name) const;
  const VehicleSpec* findVehicle(const std::string& name) const;
  const Structure* findStructure(const std::string& name) const;
  const Dock* findDock(const std::string& name) const;
  const SurfacePoint* findSurfacePoint(const std::string& name) const;
};

/// True for a valid PDDL identifier: a letter, then letters, digits, '-' or '_'.
bool isPddlIdentifier(const std::string& name);

/// Load and check a mission YAML file.  Names (vehicles, waypoints, structures,
/// valves, docks, surface points) are valid PDDL identifiers and unique across all
/// of them (they become PDDL objects of one problem); dock and surface-point
/// waypoints must exist; depths lie between seabed_z and the surface.
/// \throws MissionError naming file, line and field on a missing or wrong field.
Mission loadMission(const std::string& path);

/// Parse mission YAML text (`source` is used in error messages).
Mission parseMission(const std::string& yaml_text, const std::string& source);

}  // namespace auv_sim
