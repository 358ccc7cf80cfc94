/// \file distance_matrix.cpp
/// \brief Travel time over a waypoint distance matrix (see dhrta/distance_matrix.h).

#include "dhrta/distance_matrix.h"

#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <unordered_map>

namespace dhrta
{

namespace
{

using IndexMap = std::unordered_map<std::string, std::size_t>;

IndexMap indexOf(const DistanceMatrix& matrix)
{
  IndexMap index;
  for (std::size_t i = 0; i < matrix.names.size(); ++i)
  {
    index.emplace(matrix.names[i], i);
  }
  return index;
}

}  // namespace

Status checkDistanceMatrix(const Mission& mission, const DistanceMatrix& matrix)
{
  if (matrix.empty())
  {
    return Status::success();
  }
  const std::size_t n = matrix.names.size();
  for (const auto& kv : matrix.seconds)
  {
    bool known = false;
    for (const Robot& r : mission.robots)
      known = known || r.name == kv.first;
    if (!known)
      return Status::error("robot travel: '" + kv.first + "' is not one of the request's robots");
    if (kv.second.size() != n * n)
    {
      std::ostringstream msg;
      msg << "robot travel '" << kv.first << "': " << n << " waypoint names need " << n * n
          << " travel times (row-major n*n), got " << kv.second.size();
      return Status::error(msg.str());
    }
    for (double v : kv.second)
      if (std::isnan(v))
        return Status::error("robot travel '" + kv.first + "': a travel time is NaN");
  }
  bool all_seconds = !mission.robots.empty();
  for (const Robot& r : mission.robots)
    all_seconds = all_seconds && matrix.seconds.count(r.name) > 0;
  if (!(matrix.metres.empty() && all_seconds) && matrix.metres.size() != n * n)
  {
    std::ostringstream msg;
    msg << "distance matrix: " << n << " waypoint names need " << n * n << " distances (row-major n*n), got "
        << matrix.metres.size();
    return Status::error(msg.str());
  }
  IndexMap seen;
  for (std::size_t i = 0; i < n; ++i)
  {
    if (matrix.names[i].empty())
    {
      return Status::error("distance matrix: waypoint name " + std::to_string(i) + " is empty");
    }
    if (!seen.emplace(matrix.names[i], i).second)
    {
      return Status::error("distance matrix: duplicate waypoint name '" + matrix.names[i] + "'");
    }
  }
  for (std::size_t i = 0; i < n && !matrix.metres.empty(); ++i)
  {
    for (std::size_t j = 0; j < n; ++j)
    {
      if (std::isnan(matrix.metres[i * n + j]))
      {
        return Status::error("distance matrix: distance '" + matrix.names[i] + "' -> '" + matrix.names[j] +
                             "' is NaN");
      }
    }
  }
  for (const Goal& goal : mission.goals)
  {
    if (seen.count(goal.waypoint) == 0)
    {
      return Status::error("goal '" + goal.name + "': waypoint '" + goal.waypoint +
                           "' is not in the distance matrix");
    }
  }
  for (const Robot& robot : mission.robots)
  {
    if (!robot.start_waypoint.empty() && seen.count(robot.start_waypoint) == 0)
    {
      return Status::error("robot '" + robot.name + "': start waypoint '" + robot.start_waypoint +
                           "' is not in the distance matrix");
    }
  }
  return Status::success();
}

TravelTimeFn matrixTravelTime(const Mission& mission, const DistanceMatrix& matrix)
{
  TravelTimeFn euclidean = euclideanTravelTime(mission);
  if (matrix.empty())
  {
    return euclidean;
  }
  // Matrix index of every location (npos = not in the matrix), computed once.
  constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  const IndexMap index = indexOf(matrix);
  auto lookup = [&index](const std::string& name) {
    const auto it = name.empty() ? index.end() : index.find(name);
    return it == index.end() ? kNone : it->second;
  };
  auto start_index = std::make_shared<std::vector<std::size_t>>();
  for (const Robot& robot : mission.robots)
  {
    start_index->push_back(lookup(robot.start_waypoint));
  }
  auto goal_index = std::make_shared<std::vector<std::size_t>>();
  for (const Goal& goal : mission.goals)
  {
    goal_index->push_back(lookup(goal.waypoint));
  }
  auto metres = std::make_shared<std::vector<double>>(matrix.metres);
  // per robot index: its own seconds, or null
  auto seconds = std::make_shared<std::vector<std::shared_ptr<const std::vector<double>>>>();
  for (const Robot& robot : mission.robots)
  {
    const auto it = matrix.seconds.find(robot.name);
    seconds->push_back(it == matrix.seconds.end() ? nullptr
                                                  : std::make_shared<const std::vector<double>>(it->second));
  }
  const std::size_t n = matrix.names.size();
  const Mission* m = &mission;

  return [=](std::size_t robot, const Location& from, const Location& to) -> double {
    if (from.kind == to.kind && from.index == to.index)
    {
      return 0.0;
    }
    auto where = [&](const Location& l) {
      return l.kind == Location::Kind::kStart ? (*start_index)[l.index] : (*goal_index)[l.index];
    };
    const std::size_t i = where(from);
    const std::size_t j = where(to);
    if (i == kNone || j == kNone)
    {
      return euclidean(robot, from, to);
    }
    if (const auto& own = (*seconds)[robot])
    {
      const double t = (*own)[i * n + j];
      return t < 0.0 ? std::numeric_limits<double>::infinity() : t;
    }
    const double d = (*metres)[i * n + j];
    if (d < 0.0)
    {
      return std::numeric_limits<double>::infinity();
    }
    return d / m->robots[robot].speed;
  };
}

}  // namespace dhrta
