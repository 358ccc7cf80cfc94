<?xml version="1.0"?>
<package format="3">
  <name>dhrta_msgs</name>
  <version>0.1.0</version>
  <description>Messages and services of dhrta: robots, goals, allocations (DHRTA
    Robot Distribution and Goal Allocation), the per-AUV ROSPlan-style stack and
    the auv_sim simulator and navigation interfaces.</description>
  <maintainer email="dhrta@example.org">dhrta developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>actionlib_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
