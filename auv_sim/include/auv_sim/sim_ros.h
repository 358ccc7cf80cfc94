#pragma once
/// \file sim_ros.h
/// \brief ROS wrapper of the auv_sim Simulator (simulator.h): the only auv_sim
/// simulator file that includes ROS.
///
/// Interfaces (vehicle names from the mission; see auv_sim/README.md):
///   /clock                           rosgraph_msgs/Clock, sim time (with /use_sim_time true)
///   /<v>/pose_gt                     nav_msgs/Odometry, frame `world`, child `<v>/base_link`,
///                                    twist = body velocities nu in the child frame
///   /tf                              world -> <v>/base_link
///   /<v>/battery                     sensor_msgs/BatteryState, energy left (charge) of capacity
///   /<v>/status                      dhrta_msgs/VehicleStatus
///   /<v>/follow_path                 action dhrta_msgs/FollowPath
///   /<v>/perform_action              action dhrta_msgs/PerformAction (incl. recharge, broadcast)
///   /sim/fail_vehicle                service dhrta_msgs/SimFailVehicle
///   /sim/get_world_state             service dhrta_msgs/SimGetWorldState
///   /sim/world_state                 dhrta_msgs/WorldState, latched, on change
///   /sim/markers                     visualization_msgs/MarkerArray (vehicles, structures,
///                                    valves, waypoints, docks, surface points, paths)
/// Private parameters (read once, checked; ROS_FATAL and exit on a bad value):
///   ~mission (string, required)  ~speed_factor (1.0, sim s per wall s)  ~fast_as_possible (false)
///   ~dt (0.05 sim s)  ~publish_rate (10 wall Hz)  ~tick_rate (100 wall Hz)
///   ~fast_steps_per_tick (2000)  ~action_radius (5 m)  ~acceptance_radius (2 m)  ~lookahead (6 m)
///
/// The loop is paced by wall time (ros::WallTime): each tick advances the
/// simulation by speed_factor x the wall time elapsed (or by fast_steps_per_tick
/// steps when fast_as_possible), publishes /clock, polls the running tasks and
/// answers the action servers; no callback blocks.

#include <memory>
#include <string>
#include <vector>

#include <actionlib/server/simple_action_server.h>
#include <dhrta_msgs/FollowPathAction.h>
#include <dhrta_msgs/PerformActionAction.h>
#include <dhrta_msgs/SimFailVehicle.h>
#include <dhrta_msgs/SimGetWorldState.h>
#include <dhrta_msgs/WorldState.h>
#include <ros/ros.h>
#include <tf2_ros/transform_broadcaster.h>

#include "auv_sim/simulator.h"

namespace auv_sim
{

/// Parameters of the node.
struct SimRosConfig
{
  std::string mission_path;
  double speed_factor = 1.0;
  bool fast_as_possible = false;
  double publish_rate = 10.0;  ///< wall Hz: pose_gt, battery, status, TF, markers, feedback
  double tick_rate = 100.0;    ///< wall Hz of the loop
  int fast_steps_per_tick = 2000;
  SimConfig sim;

  /// Read the private parameters; "" when valid, else the reason.
  static std::string load(const ros::NodeHandle& pnh, SimRosConfig& out);
};

class SimRos
{
public:
  /// \pre the mission and cfg are valid (checked by the caller).
  SimRos(ros::NodeHandle nh, const SimRosConfig& cfg, const Mission& mission);
  ~SimRos();

  /// Runs until ros::ok() is false.
  void run();

private:
  using FollowServer = actionlib::SimpleActionServer<dhrta_msgs::FollowPathAction>;
  using ActServer = actionlib::SimpleActionServer<dhrta_msgs::PerformActionAction>;

  struct VehicleIO
  {
    std::string name;
    std::unique_ptr<FollowServer> follow;
    std::unique_ptr<ActServer> act;
    std::uint64_t follow_task = 0;
    std::uint64_t act_task = 0;
    ros::Publisher odom, battery, status;
  };

  void onFollowGoal(std::size_t i);
  void onFollowPreempt(std::size_t i);
  void onActGoal(std::size_t i);
  void onActPreempt(std::size_t i);
  bool onFail(dhrta_msgs::SimFailVehicle::Request& req, dhrta_msgs::SimFailVehicle::Response& res);
  bool onGetWorld(dhrta_msgs::SimGetWorldState::Request& req, dhrta_msgs::SimGetWorldState::Response& res);

  void pollTasks(bool feedback);
  void publishState();
  void publishMarkers();
  void publishWorldIfChanged();
  dhrta_msgs::WorldState worldMsg() const;
  ros::Time stamp() const;

  ros::NodeHandle nh_;
  SimRosConfig cfg_;
  Simulator sim_;
  bool use_sim_time_ = false;
  std::vector<VehicleIO> io_;
  ros::Publisher clock_pub_, markers_pub_, world_pub_;
  ros::ServiceServer fail_srv_, world_srv_;
  tf2_ros::TransformBroadcaster tf_;
  unsigned long world_revision_ = ~0ul;
};

}  // namespace auv_sim
