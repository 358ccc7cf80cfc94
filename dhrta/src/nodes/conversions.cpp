/// \file conversions.cpp
/// \brief dhrta_msgs <-> allocation core conversions (see dhrta/ros/conversions.h).

#include "dhrta/ros/conversions.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <unordered_map>

namespace dhrta
{

Point toCore(const geometry_msgs::Point& p)
{
  Point out;
  out.x = p.x;
  out.y = p.y;
  out.z = p.z;
  return out;
}

geometry_msgs::Point toMsg(const Point& p)
{
  geometry_msgs::Point out;
  out.x = p.x;
  out.y = p.y;
  out.z = p.z;
  return out;
}

Robot toCore(const dhrta_msgs::Robot& msg)
{
  Robot out;
  out.name = msg.name;
  out.capabilities = msg.capabilities;
  out.start = toCore(msg.start);
  out.start_waypoint = msg.start_waypoint;
  out.speed = msg.speed;
  out.energy.capacity = msg.energy_capacity;
  out.energy.initial = msg.energy_used > 0.0 ? msg.energy_capacity - msg.energy_used : -1.0;  // < 0 = full
  out.energy.per_metre = msg.energy_per_metre;
  out.energy.per_action_second = msg.energy_per_action_second;
  out.data.capacity = msg.data_capacity;
  out.data.initial = msg.data_initial;
  return out;
}

RechargePoint toCore(const dhrta_msgs::RechargePoint& msg)
{
  RechargePoint out;
  out.name = msg.name;
  out.position = toCore(msg.position);
  out.rate = msg.rate;
  return out;
}

Status checkRobotMessages(const std::vector<dhrta_msgs::Robot>& robots)
{
  for (const auto& r : robots)
  {
    if (r.energy_capacity > 0.0 && !(r.energy_used >= 0.0 && r.energy_used <= r.energy_capacity))
    {
      std::ostringstream msg;
      msg << "robot '" << r.name << "': energy_used = " << r.energy_used << " must be in [0, energy_capacity = "
          << r.energy_capacity << "]";
      return Status::error(msg.str());
    }
  }
  return Status::success();
}

Goal toCore(const dhrta_msgs::Goal& msg)
{
  Goal out;
  out.name = msg.name;
  out.type = msg.type;
  out.waypoint = msg.waypoint;
  out.position = toCore(msg.position);
  out.capability = msg.capability;
  out.duration = msg.duration;
  out.data = msg.data;
  return out;
}

SurfacePoint toCore(const dhrta_msgs::SurfacePoint& msg)
{
  SurfacePoint out;
  out.name = msg.name;
  out.position = toCore(msg.position);
  out.duration = msg.duration;
  return out;
}

DistanceMatrix toCore(const dhrta_msgs::WaypointDistances& msg, const std::vector<dhrta_msgs::RobotTravel>& robot_travel)
{
  DistanceMatrix out;
  out.names = msg.names;
  out.metres = msg.metres;
  for (const auto& t : robot_travel)
  {
    out.seconds[t.robot] = t.seconds;
  }
  return out;
}

Mission toMission(const std::vector<dhrta_msgs::Robot>& robots, const std::vector<dhrta_msgs::Goal>& goals,
                  const std::vector<dhrta_msgs::RechargePoint>& recharge_points,
                  const std::vector<dhrta_msgs::SurfacePoint>& surface_points)
{
  Mission mission;
  mission.robots.reserve(robots.size());
  for (const auto& r : robots)
  {
    mission.robots.push_back(toCore(r));
  }
  mission.goals.reserve(goals.size());
  for (const auto& g : goals)
  {
    mission.goals.push_back(toCore(g));
  }
  for (const auto& c : recharge_points)
  {
    mission.recharge_points.push_back(toCore(c));
  }
  for (const auto& p : surface_points)
  {
    mission.surface_points.push_back(toCore(p));
  }
  return mission;
}

Status toCoreState(const std::vector<dhrta_msgs::RobotAllocationState>& entries, Mission* mission,
                   std::vector<RobotAllocation>* state)
{
  std::unordered_map<std::string, std::size_t> robot_index;
  for (std::size_t r = 0; r < mission->robots.size(); ++r)
  {
    robot_index.emplace(mission->robots[r].name, r);
  }
  std::unordered_map<std::string, std::size_t> goal_index;
  for (std::size_t g = 0; g < mission->goals.size(); ++g)
  {
    goal_index.emplace(mission->goals[g].name, g);
  }

  state->assign(mission->robots.size(), RobotAllocation{});
  for (std::size_t r = 0; r < state->size(); ++r)
  {
    (*state)[r].position = Location{Location::Kind::kStart, r};
  }
  std::vector<bool> has_entry(mission->robots.size(), false);
  std::unordered_map<std::string, std::string> assigned_to;  // goal -> robot
  for (const auto& e : entries)
  {
    const auto it = robot_index.find(e.robot);
    if (it == robot_index.end())
    {
      return Status::error("initial state: robot '" + e.robot + "' is not one of the request's robots");
    }
    const std::size_t r = it->second;
    if (has_entry[r])
    {
      return Status::error("initial state: robot '" + e.robot + "' appears more than once");
    }
    has_entry[r] = true;
    if (!e.waypoint.empty() && !isPddlIdentifier(e.waypoint))
    {
      return Status::error("initial state: robot '" + e.robot + "': waypoint '" + e.waypoint +
                           "' is not a valid PDDL identifier (a letter, then letters, digits, '-' or '_')");
    }
    if (!std::isfinite(e.position.x) || !std::isfinite(e.position.y) || !std::isfinite(e.position.z))
    {
      return Status::error("initial state: robot '" + e.robot + "' has a NaN or infinite position");
    }
    if (!(e.makespan >= 0.0 && std::isfinite(e.makespan)))
    {
      std::ostringstream msg;
      msg << "initial state: robot '" << e.robot << "' has makespan " << e.makespan
          << " (must be finite and >= 0)";
      return Status::error(msg.str());
    }
    if (!(e.travel >= 0.0 && std::isfinite(e.travel)))
    {
      std::ostringstream msg;
      msg << "initial state: robot '" << e.robot << "' has travel " << e.travel << " (must be finite and >= 0)";
      return Status::error(msg.str());
    }
    RobotAllocation& s = (*state)[r];
    for (const auto& goal : e.goals)
    {
      const auto g = goal_index.find(goal);
      if (g == goal_index.end())
      {
        return Status::error("initial state: robot '" + e.robot + "': goal '" + goal +
                             "' is not one of the request's goals");
      }
      const auto done = assigned_to.emplace(goal, e.robot);
      if (!done.second)
      {
        return Status::error("initial state: goal '" + goal + "' is assigned to both '" + done.first->second +
                             "' and '" + e.robot + "'");
      }
      s.goals.push_back(g->second);
    }
    // The robot continues from where it is now: its start becomes that place.
    mission->robots[r].start = toCore(e.position);
    mission->robots[r].start_waypoint = e.waypoint;
    s.makespan = e.makespan;
    s.travel = e.travel;
  }
  return Status::success();
}

namespace
{

std::string goalName(const Mission& mission, int g)
{
  return g >= 0 && static_cast<std::size_t>(g) < mission.goals.size() ? mission.goals[g].name : std::string();
}

std::vector<dhrta_msgs::Region> regions(const Mission& mission, const Distribution& d)
{
  std::vector<dhrta_msgs::Region> out(d.centroids.size());
  for (std::size_t s = 0; s < out.size(); ++s)
  {
    out[s].id = static_cast<int32_t>(s);
    out[s].centroid = toMsg(d.centroids[s]);
    for (std::size_t r = 0; r < mission.robots.size(); ++r)
    {
      const bool has = r < d.weights.size() && s < d.weights[r].size();
      out[s].weights.push_back(has ? d.weights[r][s] : 0);
    }
  }
  for (std::size_t g = 0; g < d.goal_region.size() && g < mission.goals.size(); ++g)
  {
    const int s = d.goal_region[g];
    if (s >= 0 && static_cast<std::size_t>(s) < out.size())
    {
      out[s].goals.push_back(mission.goals[g].name);
    }
  }
  for (std::size_t r = 0; r < d.robot_region.size() && r < mission.robots.size(); ++r)
  {
    const int s = d.robot_region[r];
    if (s >= 0 && static_cast<std::size_t>(s) < out.size())
    {
      out[s].robot = mission.robots[r].name;
    }
  }
  return out;
}

dhrta_msgs::RobotAllocation robotAllocation(const Mission& mission, std::size_t r, const RobotAllocation& a)
{
  dhrta_msgs::RobotAllocation out;
  out.robot = mission.robots[r].name;
  out.region = -1;
  for (std::size_t g : a.goals)
  {
    out.goals.push_back(mission.goals[g].name);
  }
  out.makespan = a.makespan;
  out.travel = a.travel;
  out.recharges = a.recharges;
  out.recharge_time = a.recharge_time;
  out.energy_feasible = a.energy_feasible;
  out.broadcasts = a.broadcasts;
  out.broadcast_time = a.broadcast_time;
  return out;
}

std::vector<dhrta_msgs::UnallocatedGoal> unallocatedGoals(const Mission& mission,
                                                          const std::vector<Unallocated>& unallocated)
{
  std::vector<dhrta_msgs::UnallocatedGoal> out;
  for (const Unallocated& u : unallocated)
  {
    dhrta_msgs::UnallocatedGoal msg;
    msg.goal = mission.goals[u.goal].name;
    msg.reason = u.reason;
    out.push_back(msg);
  }
  return out;
}

}  // namespace

void toMsg(const Mission& mission, const Distribution& distribution, dhrta_msgs::RobotsDistribution::Response* res)
{
  res->goal_region.assign(distribution.goal_region.begin(), distribution.goal_region.end());
  res->robot_region.assign(distribution.robot_region.begin(), distribution.robot_region.end());
  res->first_goal.clear();
  for (int g : distribution.first_goal)
  {
    res->first_goal.push_back(goalName(mission, g));
  }
  res->regions = regions(mission, distribution);
}

void toMsg(const Mission& mission, const Allocation& allocation, dhrta_msgs::GoalAllocation::Response* res)
{
  const Distribution& d = allocation.distribution;
  res->allocations.clear();
  for (std::size_t r = 0; r < allocation.robots.size(); ++r)
  {
    dhrta_msgs::RobotAllocation a = robotAllocation(mission, r, allocation.robots[r]);
    if (r < d.robot_region.size())
    {
      a.region = d.robot_region[r];
    }
    if (r < d.first_goal.size())
    {
      a.first_goal = goalName(mission, d.first_goal[r]);
    }
    res->allocations.push_back(a);
  }
  res->goal_region.assign(d.goal_region.begin(), d.goal_region.end());
  res->regions = regions(mission, d);
  res->unallocated = unallocatedGoals(mission, allocation.unallocated);
  res->makespan_before_improvement = allocation.makespan_before_improvement;
  res->makespan = allocation.makespan;
}

void toMsg(const Mission& mission, const std::vector<RobotAllocation>& state,
           const std::vector<Unallocated>& unallocated, dhrta_msgs::GoalAllocation::Response* res)
{
  res->allocations.clear();
  double makespan = 0.0;
  for (std::size_t r = 0; r < state.size(); ++r)
  {
    res->allocations.push_back(robotAllocation(mission, r, state[r]));
    makespan = std::max(makespan, state[r].makespan);
  }
  res->goal_region.assign(mission.goals.size(), -1);
  res->regions.clear();
  res->unallocated = unallocatedGoals(mission, unallocated);
  res->makespan_before_improvement = makespan;
  res->makespan = makespan;
}

}  // namespace dhrta
