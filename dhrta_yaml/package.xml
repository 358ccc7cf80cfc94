<?xml version="1.0"?>
<package format="3">
  <name>dhrta_yaml</name>
  <version>0.1.0</version>
  <description>Line-aware reading of YAML fields over yaml-cpp (header only, no ROS):
    typed scalars whose errors read FILE:LINE: FIELD: problem. Shared by the
    mission readers of dhrta and auv_sim.</description>
  <maintainer email="dhrta@example.org">dhrta developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>yaml-cpp</depend>
</package>
