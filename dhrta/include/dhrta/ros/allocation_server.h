#pragma once
/// \file allocation_server.h
/// \brief ROS wrapper of the DHRTA allocation core (Carreno et al., ICAPS 2020):
/// the `robots_distribution` and `goal_allocation` services.  The class holds
/// the configuration read once at start-up and converts messages <-> core types
/// around one core call per request; the algorithm lives in dhrta/allocation.h.
///
/// Names: services are advertised in the node's namespace, parameters are
/// private.  `<group ns="dhrta"><node name="allocation" .../></group>` gives
/// /dhrta/robots_distribution, /dhrta/goal_allocation and /dhrta/allocation/gamma.

#include <ros/ros.h>

#include <dhrta_msgs/GoalAllocation.h>
#include <dhrta_msgs/RobotsDistribution.h>

#include "dhrta/allocation.h"

namespace dhrta
{

/// Read gamma, k, seed, kmeans_max_iterations, improve, improve_time_budget_s
/// and improve_max_iterations from `private_nh` (absent = AllocationConfig defaults) and check them.
/// \return an error naming the parameter and its value (wrong type, gamma
///         outside [0, 1], k < 0, negative seed or budget, ...).
Status loadAllocationConfig(const ros::NodeHandle& private_nh, AllocationConfig* config);

/// Answer one RobotsDistribution request (no ROS I/O): validate, then RD.
/// Bad input gives success = false and the core's message.
void serveRobotsDistribution(const AllocationConfig& config, const dhrta_msgs::RobotsDistribution::Request& req,
                             dhrta_msgs::RobotsDistribution::Response* res);

/// Answer one GoalAllocation request (no ROS I/O): validate, then the whole
/// DHRTA, or GA only from req.initial_state when it is not empty.
void serveGoalAllocation(const AllocationConfig& config, const dhrta_msgs::GoalAllocation::Request& req,
                         dhrta_msgs::GoalAllocation::Response* res);

/// The two services over one configuration.
class AllocationServer
{
public:
  /// Advertise `robots_distribution` and `goal_allocation` in `nh`'s namespace.
  /// \pre checkAllocationConfig(config).ok
  AllocationServer(ros::NodeHandle nh, const AllocationConfig& config);

  bool onRobotsDistribution(dhrta_msgs::RobotsDistribution::Request& req, dhrta_msgs::RobotsDistribution::Response& res);
  bool onGoalAllocation(dhrta_msgs::GoalAllocation::Request& req, dhrta_msgs::GoalAllocation::Response& res);

private:
  ros::NodeHandle nh_;
  AllocationConfig config_;
  ros::ServiceServer robots_distribution_;
  ros::ServiceServer goal_allocation_;
};

}  // namespace dhrta
