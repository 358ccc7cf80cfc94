<?xml version="1.0"?>
<package format="3">
  <name>dhrta</name>
  <version>0.1.0</version>
  <description>Decentralised Heterogeneous Robot Task Allocator (Carreno et al.,
    ICAPS 2020): a ROS-free C++ allocation core (capability analysis, Robot
    Distribution, Goal Allocation, improvement), thin ROS service nodes, and the
    Python side (PDDL tools, planner interface, per-AUV ROSPlan-style stack).</description>
  <maintainer email="dhrta@example.org">dhrta developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>rospy</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>dhrta_msgs</depend>
  <depend>dhrta_yaml</depend>
  <build_depend>yaml-cpp</build_depend>
  <exec_depend>yaml-cpp</exec_depend>
  <build_depend>eigen</build_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>python3-pytest</test_depend>
</package>
