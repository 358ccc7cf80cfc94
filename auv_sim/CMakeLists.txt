cmake_minimum_required(VERSION 3.0.2)
project(auv_sim)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS actionlib dhrta_msgs geometry_msgs nav_msgs rosgraph_msgs roscpp
  sensor_msgs std_msgs std_srvs tf2_ros visualization_msgs dhrta_yaml)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(ompl REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES auv_sim_core auv_nav_core
  CATKIN_DEPENDS actionlib dhrta_msgs geometry_msgs nav_msgs rosgraph_msgs roscpp sensor_msgs std_msgs std_srvs
    tf2_ros visualization_msgs
  DEPENDS EIGEN3
)

include_directories(include ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR} ${OMPL_INCLUDE_DIRS})
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
endif()

# Kinematic simulator: ROS-free core (auv_sim_core), node, gtests, rostest.
include(cmake/simulator.cmake)
# OMPL navigation: ROS-free core (auv_nav_core), service node, bench, gtests.
include(cmake/navigation.cmake)

install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION} OPTIONAL)
