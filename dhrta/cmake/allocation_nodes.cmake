# Thin ROS service nodes over dhrta_core (issue 2): the robots_distribution and
# goal_allocation services, their conversions, the rostest and a plain gtest.
# Included by dhrta/CMakeLists.txt after allocation_core.cmake.

# msg <-> core conversions and the server class (everything but main()).
add_library(dhrta_allocation_ros
  src/nodes/conversions.cpp
  src/nodes/allocation_server.cpp
)
target_link_libraries(dhrta_allocation_ros dhrta_core ${catkin_LIBRARIES})
add_dependencies(dhrta_allocation_ros ${catkin_EXPORTED_TARGETS})

add_executable(allocation_server src/nodes/allocation_server_node.cpp)
target_link_libraries(allocation_server dhrta_allocation_ros dhrta_core ${catkin_LIBRARIES})
add_dependencies(allocation_server ${catkin_EXPORTED_TARGETS})

install(TARGETS dhrta_allocation_ros
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS allocation_server
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# (launch/ and config/ are installed by dhrta/CMakeLists.txt.)

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  catkin_add_gtest(test_ros_conversions test/gtest/test_ros_conversions.cpp)
  if(TARGET test_ros_conversions)
    target_link_libraries(test_ros_conversions dhrta_allocation_ros dhrta_core ${catkin_LIBRARIES})
  endif()
  add_rostest(test/allocation_services.test DEPENDENCIES allocation_server)
endif()
