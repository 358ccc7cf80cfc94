/// \file sim_node.cpp
/// \brief auv_sim_node: the multi-AUV kinematic simulator (see sim_ros.h).

#include <ros/ros.h>

#include "auv_sim/sim_ros.h"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "auv_sim");
  ros::NodeHandle nh, pnh("~");
  auv_sim::SimRosConfig cfg;
  const std::string bad = auv_sim::SimRosConfig::load(pnh, cfg);
  ROS_FATAL_COND(!bad.empty(), "auv_sim: %s", bad.c_str());
  if (!bad.empty())
    return 1;
  auv_sim::Mission mission;
  try
  {
    mission = auv_sim::loadMission(cfg.mission_path);
  }
  catch (const auv_sim::MissionError& e)
  {
    ROS_FATAL("auv_sim: %s", e.what());
    return 1;
  }
  auv_sim::SimRos sim(nh, cfg, mission);
  sim.run();
  return 0;
}
