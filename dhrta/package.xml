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
  <!-- C++: the service nodes (allocation_server); the core library needs only yaml-cpp -->
  <depend>roscpp</depend>
  <depend>geometry_msgs</depend>
  <depend>dhrta_msgs</depend>
  <depend>yaml-cpp</depend>
  <!-- header only (line-aware YAML field reader), used by the sources -->
  <depend>dhrta_yaml</depend>

  <!-- Python (src/dhrta, scripts/): the per-AUV stack, executors, coordinator -->
  <exec_depend>rospy</exec_depend>
  <exec_depend>python3-rospkg</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>actionlib</exec_depend>
  <exec_depend>actionlib_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>rosgraph</exec_depend>
  <!-- roslaunch and roscore: run_mission runs them; fleet_launch writes a roslaunch file -->
  <exec_depend>roslaunch</exec_depend>
  <!-- rosrun: mission_graph starts a coordinator per mission with it -->
  <exec_depend>rosbash</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <!-- The temporal planners are pip packages with no rosdep key (kairos-planner,
       up-lpg, pinned in requirements.txt at the repository root): `make setup`
       installs them into .venv, and `make build` / `make install` make every
       Python script run that interpreter (PYTHON_EXECUTABLE). With another
       interpreter: `pip install -r requirements.txt` into it. -->

  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>roslib</test_depend>
  <test_depend>rosnode</test_depend>
  <!-- the rostests run whole missions: the simulator, the domain and dhrta_bringup's
       launch files (dhrta_bringup is not declared: it runs dhrta, and a test_depend
       on it would be a cycle in catkin's build order) -->
  <test_depend>auv_sim</test_depend>
  <test_depend>dhrta_pddl</test_depend>
</package>
