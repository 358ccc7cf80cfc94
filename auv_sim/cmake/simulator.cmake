# Kinematic multi-AUV simulator ("Simulator").  Included by
# auv_sim/CMakeLists.txt, which has already found catkin, Eigen3 and yaml-cpp.
#
#   auv_mission    mission YAML loader (mission.h), no ROS; also linked by navigation
#   auv_sim_core   6-DOF kinematics, LOS controller, energy, world state, simulator; no ROS
#   auv_sim_node   thin ROS wrapper (sim_ros.h): /clock, pose_gt, TF, actions, services

add_library(auv_mission src/mission.cpp)
target_link_libraries(auv_mission ${YAML_CPP_LIBRARIES} yaml-cpp)

add_library(auv_sim_core
  src/sim/kinematics.cpp
  src/sim/controller.cpp
  src/sim/energy.cpp
  src/sim/world.cpp
  src/sim/simulator.cpp
  src/sim/lockstep.cpp)
target_link_libraries(auv_sim_core auv_mission)

add_executable(auv_sim_node src/sim/sim_node.cpp src/sim/sim_ros.cpp)
add_dependencies(auv_sim_node ${catkin_EXPORTED_TARGETS})
target_link_libraries(auv_sim_node auv_sim_core ${catkin_LIBRARIES})

if(CATKIN_ENABLE_TESTING)
  foreach(t test_mission_loader test_sim_kinematics test_sim_energy test_sim_controller test_sim_world
           test_sim_lockstep)
    if(EXISTS ${PROJECT_SOURCE_DIR}/test/gtest/${t}.cpp)
      catkin_add_gtest(${t} test/gtest/${t}.cpp)
      if(TARGET ${t})
        target_link_libraries(${t} auv_sim_core gtest_main)
        target_compile_definitions(${t} PRIVATE AUV_SIM_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
      endif()
    endif()
  endforeach()

  # The controller on the navigation core's paths (both halves of the package).
  # auv_nav_core and navigation_node are defined later (navigation.cmake); CMake
  # resolves target names at generate time.
  catkin_add_gtest(test_sim_nav_tracking test/gtest/test_sim_nav_tracking.cpp)
  if(TARGET test_sim_nav_tracking)
    target_link_libraries(test_sim_nav_tracking auv_sim_core auv_nav_core gtest_main)
    target_compile_definitions(test_sim_nav_tracking PRIVATE AUV_SIM_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  endif()

  set(_sim_rostest_deps auv_sim_node navigation_node)
  add_rostest(test/sim_two_vehicles.test DEPENDENCIES ${_sim_rostest_deps})
  add_rostest(test/sim_fast.test DEPENDENCIES ${_sim_rostest_deps})
endif()

install(TARGETS auv_mission auv_sim_core
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS auv_sim_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
