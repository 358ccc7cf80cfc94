<?xml version="1.0"?>
<package format="3">
  <name>auv_sim</name>
  <version>0.1.0</version>
  <description>A 6-DOF kinematic multi-AUV simulator (Fossen's kinematics,
    line-of-sight path following, energy, world state of BOP structures) and an
    OMPL navigation service (turning-radius and climb-angle feasible,
    collision-free paths, distance matrices); stands in for UUV Simulator and the
    motion planner of Pairet et al. 2018.</description>
  <maintainer email="dhrta@example.org">dhrta developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>rospy</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>rosgraph_msgs</depend>
  <depend>dhrta_msgs</depend>
  <depend>dhrta_yaml</depend>
  <depend>actionlib</depend>
  <depend>actionlib_msgs</depend>
  <depend>ompl</depend>
  <depend>yaml-cpp</depend>
  <build_depend>eigen</build_depend>
  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>
</package>
