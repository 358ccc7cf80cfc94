# OMPL navigation ("Navigation service").  Included by auv_sim/CMakeLists.txt
# after simulator.cmake (which defines auv_mission, the mission loader).
#
#   auv_nav_core       direct Dubins+depth manoeuvres, helices, RRT-Connect over
#                      Dubins(R) x R(z), distance matrix, cache; no ROS
#   navigation_node    thin ROS wrapper (navigation_ros.h): plan_path, distance_matrix
#   navigation_bench   seeded random world, full NxN matrix with the core, JSON last line

add_library(auv_nav_core src/nav/navigation.cpp)
target_link_libraries(auv_nav_core ${OMPL_LIBRARIES})

add_executable(navigation_node src/nav/navigation_node.cpp src/nav/navigation_ros.cpp)
add_dependencies(navigation_node ${catkin_EXPORTED_TARGETS})
target_link_libraries(navigation_node auv_nav_core auv_mission ${catkin_LIBRARIES})

add_executable(navigation_bench src/nav/navigation_bench.cpp)
target_link_libraries(navigation_bench auv_nav_core)
# --version prints the package.xml version (catkin_package() read it)
target_compile_definitions(navigation_bench PRIVATE AUV_SIM_VERSION="${auv_sim_VERSION}")

install(TARGETS auv_nav_core
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS navigation_node navigation_bench
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_nav_core test/gtest/test_nav_core.cpp)
  if(TARGET test_nav_core)
    target_link_libraries(test_nav_core auv_nav_core auv_mission gtest_main)
    target_compile_definitions(test_nav_core PRIVATE AUV_SIM_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  endif()
  add_rostest_gtest(nav_service_test test/nav_service.test test/rostest/nav_service_test.cpp)
  if(TARGET nav_service_test)
    add_dependencies(nav_service_test navigation_node ${catkin_EXPORTED_TARGETS})
    target_link_libraries(nav_service_test auv_mission ${catkin_LIBRARIES})
  endif()
endif()
