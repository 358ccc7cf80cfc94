# Kinematic multi-AUV simulator (issue 4, "Simulator").  Included by
# auv_sim/CMakeLists.txt, which has already found catkin, Eigen3 and yaml-cpp.
#
#   auv_mission    mission YAML loader (mission.h), no ROS; also linked by navigation
#   auv_sim_core   6-DOF kinematics, LOS controller, energy, world state, simulator; no ROS
#   auv_sim_node   thin ROS wrapper (sim_ros.h): /clock, pose_gt, TF, actions, services

add_library(auv_mission src/mission.cpp)
target_link_libraries(auv_mission ${YAML_CPP_LIBRARIES} yaml-cpp)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_mission_loader test/gtest/test_mission_loader.cpp)
  if(TARGET test_mission_loader)
    target_link_libraries(test_mission_loader auv_mission gtest_main)
    target_compile_definitions(test_mission_loader PRIVATE AUV_SIM_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  endif()
endif()
