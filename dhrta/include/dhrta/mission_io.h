#pragma once
/// \file mission_io.h
/// \brief Mission files in (YAML; JSON is YAML too) and allocation results out
/// (one-line JSON, readable table) for the DHRTA allocation core
/// (Carreno et al., ICAPS 2020).  No ROS; used by `dhrta_allocate` and any
/// node that wants to read the same files.
///
/// Mission file:
/// \code
/// robots:
///   - {name: auv1, capabilities: [take-image], start: [x, y, z], speed: 1.5}
///   - {name: auv2, capabilities: [inspect-valve], start_waypoint: dock}  # position from waypoints
/// goals:
///   - {name: img_poi1, type: take-image, waypoint: poi1, capability: take-image, duration: 10}
/// waypoints: {poi1: [x, y, z], dock: [x, y, z]}
/// travel:                        # optional; metres over waypoint names
///   waypoints: [dock, poi1]
///   distance: [[0, 12.5], [12.5, 0]]   # negative or null = unreachable
///   durations: {auv1: [[0, 9], [9, 0]]}  # optional per-robot seconds, override distance/speed
/// settings: {gamma: 0.45, k: 0, seed: 1, improve: true, improve_time_budget_s: 0.5,
///            improve_max_iterations: 1000}
/// # optional energy model (ours): per robot, plus recharge points
/// #   robots[i].energy: {capacity: 5000, initial: 4000, per_metre: 1.0, per_action_second: 2.0}
/// recharge_points: [{name: dock, waypoint: dock, rate: 20}]   # or position: [x, y, z]
/// \endcode
/// Unknown keys are ignored (a mission file may carry more than allocation needs).
/// With a travel matrix: goal waypoints must be in it; a robot with a
/// start_waypoint in it uses the matrix from its start; a robot with only a
/// `start` position travels Euclidean (distance / speed) from the start to its
/// first goal and by the matrix afterwards.  Travel between two goals at the
/// same waypoint is 0.  Without a matrix travel is Euclidean / speed.

#include "dhrta/allocation.h"

#include <map>
#include <string>
#include <vector>

namespace dhrta
{

/// Distances between named waypoints, optionally per-robot durations.
struct TravelMatrix
{
  std::vector<std::string> waypoints;
  std::vector<std::vector<double>> distance;                          ///< metres; +inf = unreachable
  std::map<std::string, std::vector<std::vector<double>>> durations;  ///< per robot name, s; +inf = unreachable
};

/// Everything a mission file says.
struct MissionFile
{
  Mission mission;
  AllocationConfig config;
  std::map<std::string, Point> waypoints;
  bool has_travel = false;
  TravelMatrix travel;
};

/// Parse mission text; `source` names it in error messages
/// ("<source>:<line>: <field>: <problem>").  Also runs validate().
Status parseMissionYaml(const std::string& text, const std::string& source, MissionFile* out);

/// Read and parse a mission file.
Status loadMissionFile(const std::string& path, MissionFile* out);

/// The travel-time function the file describes: its matrix, else Euclidean / speed.
TravelTimeFn makeTravelTime(const MissionFile& file);

/// The allocation as one line of JSON (the `dhrta_allocate --json` contract);
/// with `config`, also the settings used ("settings": {gamma, k, seed, ...}).
std::string allocationToJson(const Mission& mission, const Allocation& allocation, double allocation_s,
                             const AllocationConfig* config = nullptr);

/// The allocation as an aligned, human-readable table.
std::string allocationTable(const Mission& mission, const Allocation& allocation);

/// A double as JSON: shortest round-trip text, `null` for NaN / infinity.
std::string jsonNumber(double v);

/// A string as a JSON string literal (quoted, escaped).
std::string jsonString(const std::string& s);

}  // namespace dhrta
