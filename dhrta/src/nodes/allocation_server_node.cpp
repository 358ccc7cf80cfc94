/// \file allocation_server_node.cpp
/// \brief Node offering the DHRTA `robots_distribution` and `goal_allocation`
/// services in its namespace; parameters (private, from config/allocation.yaml)
/// are read and checked once, and a bad value is fatal.

#include <ros/ros.h>

#include "dhrta/ros/allocation_server.h"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "allocation");
  // Both handles live until main returns: destroying roscpp's last NodeHandle
  // shuts the node down, console output included.
  ros::NodeHandle nh;
  ros::NodeHandle private_nh("~");
  dhrta::AllocationConfig config;
  const dhrta::Status st = dhrta::loadAllocationConfig(private_nh, &config);
  if (!st.ok)
  {
    ROS_FATAL("invalid allocation configuration: %s", st.message.c_str());
    return 1;
  }
  dhrta::AllocationServer server(nh, config);
  ros::spin();
  return 0;
}
