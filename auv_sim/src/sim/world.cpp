/// \file world.cpp
/// \brief World state and action effects (see world.h).

#include "auv_sim/world.h"

#include <cmath>
#include <limits>
#include <sstream>

namespace auv_sim
{

namespace
{
const std::vector<std::pair<ActionType, std::string>>& actionNames()
{
  static const std::vector<std::pair<ActionType, std::string>> names = {
      {ActionType::TakeImage, "take-image"},
      {ActionType::TakeRockSample, "take-rock-sample"},
      {ActionType::TakeSoilSample, "take-soil-sample"},
      {ActionType::IdentifyStructure, "identify-structure"},
      {ActionType::InspectValve, "inspect-valve"},
      {ActionType::ManipulateValve, "manipulate-valve"},
      {ActionType::Recharge, "recharge"},
      {ActionType::Broadcast, "broadcast"},
  };
  return names;
}

std::string fmt(double v)
{
  std::ostringstream os;
  os.precision(1);
  os << std::fixed << v;
  return os.str();
}
}  // namespace

std::optional<ActionType> parseActionType(const std::string& s)
{
  for (const auto& [t, n] : actionNames())
    if (n == s)
      return t;
  return std::nullopt;
}

std::string toString(ActionType t)
{
  for (const auto& [k, n] : actionNames())
    if (k == t)
      return n;
  return "unknown";
}

bool needsCapability(ActionType t)
{
  return t != ActionType::Recharge && t != ActionType::Broadcast;
}

World::World(const Mission& mission, double action_radius) : mission_(mission), action_radius_(action_radius)
{
  for (const auto& s : mission_.structures)
    for (const auto& v : s.valves)
    {
      valves_[v.name] = v.state;
      valve_structure_[v.name] = s.name;
    }
}

std::optional<std::string> World::valveState(const std::string& valve) const
{
  const auto it = valves_.find(valve);
  if (it == valves_.end())
    return std::nullopt;
  return it->second;
}

Outcome World::reachWaypoint(const std::string& name, const Eigen::Vector3d& p) const
{
  const Waypoint* w = mission_.findWaypoint(name);
  if (!w)
    return Outcome::failure("unknown waypoint '" + name + "'");
  const double d = (Eigen::Vector3d(w->x, w->y, w->z) - p).norm();
  if (d > action_radius_)
    return Outcome::failure("not at " + name + ": " + fmt(d) + " m away (action radius " + fmt(action_radius_) +
                            " m)");
  return Outcome::success();
}

Outcome World::reachStructure(const Structure& s, const Eigen::Vector3d& p) const
{
  const double gap = std::hypot(p.x() - s.x, p.y() - s.y) - s.radius;
  const double reach = mission_.safety_margin + action_radius_;
  const double top = mission_.seabed_z + s.height;
  if (gap > reach)
    return Outcome::failure("not at " + s.name + ": " + fmt(gap) + " m from its surface (reach " + fmt(reach) +
                            " m)");
  if (p.z() > top + action_radius_)
    return Outcome::failure("not at " + s.name + ": " + fmt(p.z() - top) + " m above its top");
  return Outcome::success();
}

const Structure* World::structureOf(const std::string& target) const
{
  if (const Structure* s = mission_.findStructure(target))
    return s;
  const auto v = valve_structure_.find(target);
  if (v != valve_structure_.end())
    return mission_.findStructure(v->second);
  if (const Waypoint* w = mission_.findWaypoint(target))
  {
    // The structure beside a waypoint (the paper's "BOP located at waypoint ?poi").
    const Structure* best = nullptr;
    double best_gap = mission_.safety_margin + action_radius_;
    for (const auto& s : mission_.structures)
    {
      const double gap = std::hypot(w->x - s.x, w->y - s.y) - s.radius;
      if (gap <= best_gap)
      {
        best_gap = gap;
        best = &s;
      }
    }
    return best;
  }
  return nullptr;
}

const Waypoint* World::nearestOf(const std::vector<std::string>& waypoints, const Eigen::Vector3d& p,
                                 std::string* which) const
{
  const Waypoint* best = nullptr;
  double best_d = std::numeric_limits<double>::infinity();
  for (const auto& name : waypoints)
  {
    const Waypoint* w = mission_.findWaypoint(name);
    const double d = (Eigen::Vector3d(w->x, w->y, w->z) - p).norm();
    if (d < best_d)
    {
      best_d = d;
      best = w;
      if (which)
        *which = name;
    }
  }
  return best;
}

const Dock* World::dockFor(const std::string& target, const Eigen::Vector3d& position) const
{
  const Dock* dock = nullptr;
  if (target.empty())
  {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& d : mission_.docks)
    {
      const Waypoint* w = mission_.findWaypoint(d.waypoint);
      const double dist = (Eigen::Vector3d(w->x, w->y, w->z) - position).norm();
      if (dist < best)
      {
        best = dist;
        dock = &d;
      }
    }
  }
  else
  {
    dock = mission_.findDock(target);
    if (!dock)
      for (const auto& d : mission_.docks)
        if (d.waypoint == target)
          dock = &d;
  }
  if (!dock || !reachWaypoint(dock->waypoint, position).ok)
    return nullptr;
  return dock;
}

Outcome World::checkReach(ActionType type, const std::string& target, const Eigen::Vector3d& p) const
{
  switch (type)
  {
    case ActionType::TakeImage:
    case ActionType::TakeRockSample:
    case ActionType::TakeSoilSample:
      return reachWaypoint(target, p);
    case ActionType::IdentifyStructure:
      if (const Structure* s = mission_.findStructure(target))
        return reachStructure(*s, p);
      if (mission_.findWaypoint(target))
        return reachWaypoint(target, p);
      return Outcome::failure("unknown structure or waypoint '" + target + "'");
    case ActionType::InspectValve:
    case ActionType::ManipulateValve:
    {
      const Structure* s = structureOf(target);
      if (!s)
        return Outcome::failure("no valve, structure or structure-side waypoint '" + target + "'");
      if (s->valves.empty())
        return Outcome::failure(s->name + " has no valves");
      if (mission_.findWaypoint(target))
        return reachWaypoint(target, p);
      return reachStructure(*s, p);
    }
    case ActionType::Recharge:
      if (mission_.docks.empty())
        return Outcome::failure("no dock in the mission");
      if (!dockFor(target, p))
        return Outcome::failure(target.empty() ? "not at a dock" : "not at dock '" + target + "'");
      return Outcome::success();
    case ActionType::Broadcast:
    {
      if (mission_.surface_points.empty())
        return Outcome::failure("no surface point in the mission");
      std::vector<std::string> wps;
      for (const auto& sp : mission_.surface_points)
        if (target.empty() || sp.name == target || sp.waypoint == target)
          wps.push_back(sp.waypoint);
      if (wps.empty())
        return Outcome::failure("unknown surface point '" + target + "'");
      std::string which;
      nearestOf(wps, p, &which);
      const Outcome r = reachWaypoint(which, p);
      return r.ok ? r : Outcome::failure("not at a surface point: " + r.message);
    }
  }
  return Outcome::failure("unknown action");
}

Outcome World::apply(ActionType type, const std::string& target, const std::string& argument,
                     const std::string& vehicle, const Eigen::Vector3d& position)
{
  const Outcome reach = checkReach(type, target, position);
  if (!reach.ok)
    return reach;
  Outcome out = Outcome::success(toString(type) + " " + target + " done");
  switch (type)
  {
    case ActionType::TakeImage:
      imaged_.insert(target);
      break;
    case ActionType::TakeRockSample:
      rock_.insert(target);
      break;
    case ActionType::TakeSoilSample:
      soil_.insert(target);
      break;
    case ActionType::IdentifyStructure:
      identified_.insert(target);
      break;
    case ActionType::InspectValve:
    case ActionType::ManipulateValve:
    {
      std::vector<std::string> valves;
      if (valves_.count(target))
        valves.push_back(target);
      else
        for (const auto& v : structureOf(target)->valves)
          valves.push_back(v.name);
      if (type == ActionType::ManipulateValve && !argument.empty() && argument != "open" && argument != "closed")
        return Outcome::failure("manipulate-valve argument must be 'open', 'closed' or '' (toggle), got '" +
                                argument + "'");
      std::string states;
      for (const auto& v : valves)
      {
        if (type == ActionType::InspectValve)
          inspected_.insert(v);
        else
        {
          auto& st = valves_[v];
          st = argument.empty() ? (st == "open" ? "closed" : "open") : argument;
          manipulated_.insert(v);
        }
        states += (states.empty() ? "" : ", ") + v + " " + valves_[v];
      }
      out.message += " (" + states + ")";
      break;
    }
    case ActionType::Recharge:
      break;
    case ActionType::Broadcast:
    {
      std::string which;
      for (const auto& sp : mission_.surface_points)
        if (reachWaypoint(sp.waypoint, position).ok && (target.empty() || sp.name == target || sp.waypoint == target))
        {
          which = sp.name;
          break;
        }
      broadcasts_.push_back(vehicle + "@" + which);
      break;
    }
  }
  ++revision_;
  return out;
}

}  // namespace auv_sim
