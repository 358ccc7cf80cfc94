/// \file navigation_ros.cpp
/// \brief Parameter loading and service callbacks over auv_sim::nav::Navigator.
#include "auv_sim/navigation_ros.h"

#include <cmath>
#include <stdexcept>
#include <utility>

#include <geometry_msgs/PoseStamped.h>

#include "auv_sim/mission.h"
#include "auv_sim/navigation_mission.h"

namespace auv_sim
{
namespace nav
{
namespace
{
double yawOf(const geometry_msgs::Quaternion& q)
{
  if (q.x == 0.0 && q.y == 0.0 && q.z == 0.0 && q.w == 0.0)
    return 0.0;  // unset orientation
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

NavPose toNav(const geometry_msgs::Pose& p)
{
  return NavPose{ p.position.x, p.position.y, p.position.z, yawOf(p.orientation) };
}

/// Quaternion of zyx Euler angles (roll 0, pitch, yaw).
geometry_msgs::Quaternion quat(double pitch, double yaw)
{
  const double cp = std::cos(pitch / 2), sp = std::sin(pitch / 2);
  const double cy = std::cos(yaw / 2), sy = std::sin(yaw / 2);
  geometry_msgs::Quaternion q;
  q.w = cp * cy;
  q.x = -sp * sy;
  q.y = sp * cy;
  q.z = cp * sy;
  return q;
}
}  // namespace

namespace
{
/// Read `name` into `value` when it is set: "" when unset or fine, else the error naming it.
template <typename T>
std::string readParam(const ros::NodeHandle& nh, const std::string& name, const char* type, T* value)
{
  if (!nh.hasParam(name) || nh.getParam(name, *value))
    return "";
  return "parameter " + nh.resolveName(name) + " must be " + type;
}
}  // namespace

std::string loadNavigationParams(const ros::NodeHandle& nh_priv, NavigationParams* params)
{
  NavigationParams p;
  int seed = static_cast<int>(p.nav.seed), cache_size = static_cast<int>(p.nav.cache_size);
  std::string err = readParam(nh_priv, "mission", "a string (the mission YAML path)", &p.mission);
  for (const auto& d : { std::make_pair("time_budget", &p.nav.time_budget),
                         std::make_pair("seabed_clearance", &p.seabed_clearance),
                         std::make_pair("surface_clearance", &p.surface_clearance),
                         std::make_pair("check_resolution", &p.nav.check_resolution),
                         std::make_pair("path_resolution", &p.path_resolution) })
    if (err.empty())
      err = readParam(nh_priv, d.first, "a number", d.second);
  if (err.empty())
    err = readParam(nh_priv, "seed", "an integer", &seed);
  if (err.empty())
    err = readParam(nh_priv, "cache_size", "an integer", &cache_size);
  const auto name = [&](const char* n) { return "parameter " + nh_priv.resolveName(n); };
  if (err.empty() && p.mission.empty())
    err = name("mission") + " (mission YAML path) is required";
  else if (err.empty() && !(p.nav.time_budget > 0.0))
    err = name("time_budget") + " must be > 0";
  else if (err.empty() && seed <= 0)
    err = name("seed") + " must be > 0";
  else if (err.empty() && cache_size < 0)
    err = name("cache_size") + " must be >= 0";
  else if (err.empty() && !(p.path_resolution > 0.0))
    err = name("path_resolution") + " must be > 0";
  else if (err.empty() && !(p.nav.check_resolution > 0.0))
    err = name("check_resolution") + " must be > 0";
  if (!err.empty())
    return err;
  p.nav.seed = static_cast<std::uint32_t>(seed);
  p.nav.cache_size = static_cast<std::size_t>(cache_size);
  *params = p;
  return "";
}

NavigationRos::NavigationRos(ros::NodeHandle nh, ros::NodeHandle nh_priv) : nh_(nh)
{
  NavigationParams p;
  const std::string err = loadNavigationParams(nh_priv, &p);
  if (!err.empty())
    throw std::runtime_error(err);
  const Mission mission = loadMission(p.mission);  // throws MissionError with FILE:LINE
  path_resolution_ = p.path_resolution;
  const NavConfig& cfg = p.nav;
  const double seabed_clearance = p.seabed_clearance, surface_clearance = p.surface_clearance;

  for (const VehicleSpec& v : mission.vehicles)
    vehicles_[v.name] = navVehicle(v);
  navigator_ = std::make_unique<Navigator>(navWorld(mission, seabed_clearance, surface_clearance), cfg);

  plan_srv_ = nh_.advertiseService("plan_path", &NavigationRos::onPlanPath, this);
  matrix_srv_ = nh_.advertiseService("distance_matrix", &NavigationRos::onDistanceMatrix, this);
  ROS_INFO("navigation_node: mission '%s', %zu vehicles, %zu structures; services %s, %s",
           mission.name.c_str(), vehicles_.size(), mission.structures.size(), plan_srv_.getService().c_str(),
           matrix_srv_.getService().c_str());
}

bool NavigationRos::onPlanPath(dhrta_msgs::PlanPath::Request& req, dhrta_msgs::PlanPath::Response& res)
{
  res.length = -1.0;
  res.duration = -1.0;
  res.path.header.frame_id = "world";
  res.path.header.stamp = ros::Time::now();
  const auto it = vehicles_.find(req.vehicle);
  if (it == vehicles_.end())
  {
    res.success = false;
    res.message = "unknown vehicle '" + req.vehicle + "'";
    return true;
  }
  const PlanResult r = navigator_->plan(it->second, toNav(req.start), toNav(req.goal), req.time_budget);
  res.success = r.ok();
  res.message = r.ok() ? toString(r.method) : r.message;
  if (!r.ok())
    return true;
  res.length = r.length;
  res.duration = r.duration;
  for (const PathPose& p : Navigator::interpolate(r.path, path_resolution_))
  {
    geometry_msgs::PoseStamped ps;
    ps.header = res.path.header;
    ps.pose.position.x = p.x;
    ps.pose.position.y = p.y;
    ps.pose.position.z = p.z;
    ps.pose.orientation = quat(-p.climb, p.yaw);  // ROS pitch > 0 is nose down
    res.path.poses.push_back(ps);
  }
  return true;
}

bool NavigationRos::onDistanceMatrix(dhrta_msgs::DistanceMatrix::Request& req,
                                     dhrta_msgs::DistanceMatrix::Response& res)
{
  res.names = req.names;
  res.unreachable = 0;
  const auto it = vehicles_.find(req.vehicle);
  if (it == vehicles_.end())
  {
    res.success = false;
    res.message = "unknown vehicle '" + req.vehicle + "'";
    return true;
  }
  if (!req.names.empty() && req.names.size() != req.points.size())
  {
    res.success = false;
    res.message = "names must be empty or one per point";
    return true;
  }
  std::vector<NavPoint> pts;
  for (const auto& p : req.points)
    pts.push_back(NavPoint{ p.x, p.y, p.z });
  const MatrixResult m = navigator_->distanceMatrix(it->second, pts, req.time_budget);
  res.success = true;
  res.durations = m.durations;
  res.lengths = m.lengths;
  res.unreachable = m.unreachable;
  res.message = std::to_string(m.direct) + " direct, " + std::to_string(m.helix) + " helix, " +
                std::to_string(m.sampled) + " sampled, " + std::to_string(m.cache_hits) + " cached, " +
                std::to_string(m.unreachable) + " unreachable";
  for (const std::string& bad : m.invalid_points)
    res.message += "; invalid point " + bad;
  return true;
}

}  // namespace nav
}  // namespace auv_sim
