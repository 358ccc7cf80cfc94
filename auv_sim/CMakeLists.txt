cmake_minimum_required(VERSION 3.0.2)
project(auv_sim)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS roscpp rospy std_msgs std_srvs geometry_msgs nav_msgs
  visualization_msgs tf2_ros rosgraph_msgs dhrta_msgs dhrta_yaml)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(ompl REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES auv_sim_core auv_nav_core
  CATKIN_DEPENDS roscpp std_msgs geometry_msgs nav_msgs visualization_msgs tf2_ros dhrta_msgs
)

include_directories(include ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR} ${OMPL_INCLUDE_DIRS})

# Kinematic simulator: ROS-free core (auv_sim_core), node, gtests, rostest.
include(cmake/simulator.cmake)
# OMPL navigation: ROS-free core (auv_nav_core), service node, bench, gtests.
include(cmake/navigation.cmake)

file(GLOB AUV_SIM_PY_SCRIPTS LIST_DIRECTORIES false CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scripts/*)
if(AUV_SIM_PY_SCRIPTS)
  catkin_install_python(PROGRAMS ${AUV_SIM_PY_SCRIPTS}
    DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()

install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION} OPTIONAL)
