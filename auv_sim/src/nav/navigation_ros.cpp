/// \file navigation_ros.cpp
/// \brief Parameter loading and service callbacks over auv_sim::nav::Navigator.
#include "auv_sim/navigation_ros.h"

#include <cmath>
#include <stdexcept>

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

NavigationRos::NavigationRos(ros::NodeHandle nh, ros::NodeHandle nh_priv) : nh_(nh)
{
  std::string mission_path;
  if (!nh_priv.getParam("mission", mission_path) || mission_path.empty())
    throw std::runtime_error("parameter ~mission (mission YAML path) is required");
  const Mission mission = loadMission(mission_path);  // throws MissionError with FILE:LINE

  NavConfig cfg;
  int seed = 1, cache_size = static_cast<int>(cfg.cache_size);
  double seabed_clearance = 1.0, surface_clearance = 0.0;
  nh_priv.param("time_budget", cfg.time_budget, cfg.time_budget);
  nh_priv.param("seed", seed, seed);
  nh_priv.param("cache_size", cache_size, cache_size);
  nh_priv.param("seabed_clearance", seabed_clearance, seabed_clearance);
  nh_priv.param("surface_clearance", surface_clearance, surface_clearance);
  nh_priv.param("check_resolution", cfg.check_resolution, cfg.check_resolution);
  nh_priv.param("path_resolution", path_resolution_, path_resolution_);
  if (!(cfg.time_budget > 0.0) || seed <= 0 || cache_size < 0 || !(path_resolution_ > 0.0))
    throw std::runtime_error("need ~time_budget > 0, ~seed > 0, ~cache_size >= 0, ~path_resolution > 0");
  cfg.seed = static_cast<std::uint32_t>(seed);
  cfg.cache_size = static_cast<std::size_t>(cache_size);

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
