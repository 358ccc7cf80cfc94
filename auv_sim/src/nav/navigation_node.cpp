/// \file navigation_node.cpp
/// \brief `rosrun auv_sim navigation_node _mission:=FILE.yaml`: see navigation_ros.h.
#include <ompl/util/Console.h>
#include <ros/ros.h>

#include "auv_sim/navigation_ros.h"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "navigation_node");
  // OMPL's warnings are routine here ("RRTConnect: Planner setup called multiple times" for every
  // query); a failed query is reported in the service's answer
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  try
  {
    auv_sim::nav::NavigationRos node(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("navigation_node: %s", e.what());
    return 1;
  }
  return 0;
}
