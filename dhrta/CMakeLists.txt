cmake_minimum_required(VERSION 3.0.2)
project(dhrta)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS dhrta_msgs geometry_msgs roscpp dhrta_yaml)
find_package(yaml-cpp REQUIRED)
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
endif()

catkin_python_setup()

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES dhrta_core
  CATKIN_DEPENDS dhrta_msgs geometry_msgs roscpp
)

include_directories(include ${catkin_INCLUDE_DIRS})

# The ROS-free allocation core, its CLI, benchmark and gtests.
include(cmake/allocation_core.cmake)
# Thin ROS service nodes over the core, and their rostests.
include(cmake/allocation_nodes.cmake)
# The per-AUV ROSPlan-style stack (knowledge base, problem/planner/parsing interfaces, dispatcher).
include(cmake/rosplan_stack.cmake OPTIONAL)
# The running mission: action executors, the fleet's launch file, launch files.
include(cmake/mission_stack.cmake OPTIONAL)
include(cmake/coordinator.cmake OPTIONAL)
include(cmake/failures.cmake OPTIONAL)

# Python entry points: every file in scripts/ is a thin wrapper over a module in
# src/dhrta (kept non-executable in git so rosrun finds only the devel relay).
file(GLOB DHRTA_PY_SCRIPTS LIST_DIRECTORIES false CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scripts/*)
if(DHRTA_PY_SCRIPTS)
  catkin_install_python(PROGRAMS "${DHRTA_PY_SCRIPTS}"
    DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  # catkin writes "#!/usr/bin/env python3" into the installed copies, which runs
  # whatever python3 is first on PATH; the planners (pip packages) are only in the
  # interpreter of the build (make build: the .venv of make setup), so pin it.
  set(DHRTA_PY_SCRIPT_NAMES "")
  foreach(script ${DHRTA_PY_SCRIPTS})
    get_filename_component(script_name ${script} NAME)
    list(APPEND DHRTA_PY_SCRIPT_NAMES ${script_name})
  endforeach()
  configure_file(cmake/pin_shebang.cmake.in ${PROJECT_BINARY_DIR}/pin_shebang.cmake @ONLY)
  install(SCRIPT ${PROJECT_BINARY_DIR}/pin_shebang.cmake)
endif()

install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION} OPTIONAL)
install(DIRECTORY launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION} OPTIONAL)

# pytest under `catkin_make run_tests`, like the gtests and rostests.
include(cmake/pytest.cmake)
