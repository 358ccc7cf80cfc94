#pragma once
/// \file distance_matrix.h
/// \brief A travel-time function over a waypoint distance matrix (e.g. from the
/// navigation service): travel time = distance / robot speed, the paper's
/// "distance travelled ... transformed to travel time" (Carreno et al., ICAPS
/// 2020, Eq. 5).  Plain C++, no ROS: the allocation services use it when a
/// request carries a matrix.

#include <map>
#include <string>
#include <vector>

#include "dhrta/allocation_types.h"

namespace dhrta
{

/// Distances between named waypoints, row-major; a negative entry = unreachable.
struct DistanceMatrix
{
  std::vector<std::string> names;  ///< n unique waypoint names
  std::vector<double> metres;      ///< n*n: metres[i*n + j] = distance names[i] -> names[j]; may be empty with seconds
  /// Per robot name, its own n*n travel times in seconds (negative = unreachable):
  /// they override metres / speed for that robot.
  std::map<std::string, std::vector<double>> seconds;
  /// No matrix at all: allocation uses Euclidean distance.
  bool empty() const { return names.empty() && metres.empty() && seconds.empty(); }
};

/// Check a matrix against a mission: n*n entries (metres, and every robot's
/// seconds, which must name a robot of the mission; metres may be empty when
/// every robot has seconds), unique non-empty names, no NaN, every goal
/// waypoint named, every non-empty robot start_waypoint named.
/// An empty matrix is valid.  The message names the offending waypoint/goal/robot.
Status checkDistanceMatrix(const Mission& mission, const DistanceMatrix& matrix);

/// Travel time from the matrix: distance / speed of the robot, +infinity for a
/// negative (unreachable) entry, 0 between a location and itself.  A leg with
/// an end the matrix does not name (a robot start without start_waypoint)
/// falls back to euclideanTravelTime().  An empty matrix gives
/// euclideanTravelTime(mission).
/// \pre checkDistanceMatrix(mission, matrix).ok
/// \note The returned function refers to `mission`, which must outlive it.
TravelTimeFn matrixTravelTime(const Mission& mission, const DistanceMatrix& matrix);

}  // namespace dhrta
