<?xml version="1.0"?>
<package format="3">
  <name>dhrta_bringup</name>
  <version>0.1.0</version>
  <description>Launch files of a dhrta mission: mission.launch (the world, the
    navigation and allocation services, one auv.launch stack per AUV, the mission
    coordinator: one launch tree), auv.launch (one AUV's ROSPlan-style stack) and the rviz view
    mission.rviz. `roslaunch dhrta_bringup mission.launch mission:=FILE`.</description>
  <maintainer email="dhrta@example.org">dhrta developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <!-- the nodes the launch files start, and the domain they pass them -->
  <exec_depend>dhrta</exec_depend>
  <exec_depend>auv_sim</exec_depend>
  <exec_depend>dhrta_pddl</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <!-- rosrun: mission.launch runs `rosrun dhrta fleet_launch` while roslaunch reads it -->
  <exec_depend>rosbash</exec_depend>
  <!-- rviz (headless:=false) is optional: mission.launch starts it only when asked -->
</package>
