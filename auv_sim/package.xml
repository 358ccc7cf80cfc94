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
  <!-- used by the public headers (include/auv_sim/): build, export and run -->
  <depend>roscpp</depend>
  <depend>actionlib</depend>
  <depend>tf2_ros</depend>
  <depend>dhrta_msgs</depend>
  <depend>std_srvs</depend>
  <!-- Eigen is header-only: needed to build auv_sim and anything including its headers -->
  <build_depend>eigen</build_depend>
  <build_export_depend>eigen</build_export_depend>
  <!-- used by the node sources only -->
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>yaml-cpp</depend>
  <!-- header only (line-aware YAML field reader) -->
  <depend>dhrta_yaml</depend>
  <!-- OMPL: Debian's libompl-dev (tools/apt-packages.txt), which installs its own
       package.xml as package "ompl" (/usr/share/ompl); rosdep's key "ompl" maps to
       libompl-dev too. Declared by that name so catkin, rospack and catkin_lint
       resolve it. -->
  <depend>ompl</depend>

  <test_depend>rostest</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>gtest</test_depend>
</package>
