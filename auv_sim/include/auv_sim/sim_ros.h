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
///   /sim/reset                       std_srvs/Trigger: vehicles, batteries and world back to the
///                                    mission's start (refused while a task runs); the clock goes on
///   /sim/markers                     visualization_msgs/MarkerArray (vehicles, structures,
///                                    valves, waypoints, docks, surface points, paths)
///   /sim/lockstep                    dhrta_msgs/LockstepAck in: the nodes' side of the handshake
/// Private parameters (read once, checked; ROS_FATAL and exit on a bad value):
///   ~mission (string, required)  ~speed_factor (1.0, sim s per wall s)
///   ~fast (false; ~fast_as_possible is the old name): no wall-clock pacing
///   ~lockstep (true)  ~lockstep_timeout (5 wall s)  ~lockstep_busy_timeout (120 wall s)  ~dt (0.05 sim s)
///   ~state_rate (2 Hz of sim time: pose_gt, TF, battery, status)  ~publish_rate (10 wall Hz: markers,
///   action feedback)  ~tick_rate (100 wall Hz)  ~fast_steps_per_tick (2000: the most steps between
///   two /clock messages in fast mode)  ~action_radius (5 m)  ~acceptance_radius (2 m)  ~lookahead (6 m)
///
/// Each loop iteration advances the simulation, publishes /clock, polls the running
/// tasks and answers the action servers; no callback blocks. Without ~fast it is
/// paced by wall time (speed_factor x the wall time elapsed); with ~fast it runs as
/// far as it may at once. With ~lockstep (lockstep.h) it advances only while every
/// node that reported on /sim/lockstep has reacted to everything sent to it, stops
/// at each node's wake time and at each task's end (publishing the state and the
/// result there), and in fast mode stands still while no task runs and no node
/// waits for a time (after the first simulated second, once some node has reported):
/// so mission time never runs ahead of the nodes, at any speed.
/// A handshake that stays unbalanced for ~lockstep_timeout wall seconds is overridden
/// with a warning when the nodes it waits for have gone silent (a lost message, a
/// dead node); nodes still heard from (they repeat their report every wall second)
/// are waited for up to ~lockstep_busy_timeout. A hold is kept while its node is heard from.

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
#include <std_srvs/Trigger.h>
#include <tf2_ros/transform_broadcaster.h>

#include <dhrta_msgs/LockstepAck.h>

#include "auv_sim/lockstep.h"
#include "auv_sim/simulator.h"

namespace auv_sim
{

/// Parameters of the node.
struct SimRosConfig
{
  std::string mission_path;
  double speed_factor = 1.0;
  bool fast = false;
  bool lockstep = true;
  double lockstep_timeout = 5.0;         ///< wall s
  double lockstep_busy_timeout = 120.0;  ///< wall s
  double state_rate = 2.0;     ///< sim Hz: pose_gt, battery, status, TF
  double publish_rate = 10.0;  ///< wall Hz: markers, action feedback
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
  bool onReset(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  /// Sim time of the clock: the runs before the last reset plus this run's.
  double now() const { return offset_ + sim_.time(); }

  void pollTasks(bool feedback);
  bool taskEnded() const;
  bool taskRunning() const;
  void onAck(const dhrta_msgs::LockstepAck::ConstPtr& msg);
  void publishClock();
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
  ros::ServiceServer fail_srv_, world_srv_, reset_srv_;
  double offset_ = 0.0;
  ros::Subscriber ack_sub_;
  Lockstep lockstep_;
  tf2_ros::TransformBroadcaster tf_;
  unsigned long world_revision_ = ~0ul;
};

}  // namespace auv_sim
