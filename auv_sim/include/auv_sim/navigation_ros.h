#pragma once
/// \file navigation_ros.h
/// \brief ROS wrapper of the navigation core: services `plan_path`
///        (dhrta_msgs/PlanPath) and `distance_matrix` (dhrta_msgs/DistanceMatrix).
///
/// Parameters (private, read once at construction by loadNavigationParams; a
/// parameter set with the wrong type or out of range is an error naming it):
///   ~mission (string, required)   mission YAML, loaded with auv_sim::loadMission
///   ~time_budget (1.0 s)          default sampling budget per query / matrix pair
///   ~seed (1)                     base seed of the sampling planner
///   ~cache_size (200000)          cached queries (LRU), 0 disables
///   ~seabed_clearance (1.0 m), ~surface_clearance (0.0 m)
///   ~check_resolution (0.25 m)    collision-check step
///   ~path_resolution (1.0 m)      spacing of the returned path poses
/// Services are advertised in the node's namespace.

#include <map>
#include <memory>
#include <string>

#include <ros/ros.h>

#include <dhrta_msgs/DistanceMatrix.h>
#include <dhrta_msgs/PlanPath.h>

#include "auv_sim/navigation.h"

namespace auv_sim
{
namespace nav
{

/// The navigation node's parameters, checked.
struct NavigationParams
{
  std::string mission;          ///< mission YAML path (required)
  NavConfig nav;                ///< time_budget, seed, cache_size, check_resolution
  double seabed_clearance = 1.0;
  double surface_clearance = 0.0;
  double path_resolution = 1.0;
};

/// Read the parameters of `nh_priv` into `params` (defaults where unset).
/// \return "" on success, else what is wrong, naming the parameter; `params` is then unchanged.
std::string loadNavigationParams(const ros::NodeHandle& nh_priv, NavigationParams* params);

class NavigationRos
{
public:
  /// \throws std::runtime_error on a missing/invalid mission or parameter.
  NavigationRos(ros::NodeHandle nh, ros::NodeHandle nh_priv);

private:
  bool onPlanPath(dhrta_msgs::PlanPath::Request& req, dhrta_msgs::PlanPath::Response& res);
  bool onDistanceMatrix(dhrta_msgs::DistanceMatrix::Request& req, dhrta_msgs::DistanceMatrix::Response& res);

  ros::NodeHandle nh_;
  std::map<std::string, NavVehicle> vehicles_;
  std::unique_ptr<Navigator> navigator_;
  double path_resolution_ = 1.0;
  ros::ServiceServer plan_srv_, matrix_srv_;
};

}  // namespace nav
}  // namespace auv_sim
