# The ROS-free allocation core (Carreno et al., ICAPS 2020: RD + GA, plus our
# improvement phase), its YAML/JSON mission I/O, the CLI, the benchmark and gtests.
# Included by dhrta/CMakeLists.txt after catkin_package(); include dirs are set.

add_library(dhrta_core
  src/core/allocation.cpp
  src/core/kmeans.cpp
  src/core/hungarian.cpp
  src/core/improve.cpp
  src/core/random_mission.cpp
  src/core/energy.cpp
  src/core/allocation_config.cpp
  src/core/distance_matrix.cpp
)
target_include_directories(dhrta_core PUBLIC include)

# Mission files (YAML, JSON) in and allocation results (JSON, table) out.
add_library(dhrta_mission_io src/core/mission_io.cpp)
target_link_libraries(dhrta_mission_io dhrta_core ${YAML_CPP_LIBRARIES} yaml-cpp)

add_executable(dhrta_allocate src/tools/dhrta_allocate.cpp)
target_link_libraries(dhrta_allocate dhrta_mission_io dhrta_core)

add_executable(allocation_bench src/tools/allocation_bench.cpp)
target_link_libraries(allocation_bench dhrta_core)

# --version prints the package.xml version (catkin_package() read it)
target_compile_definitions(dhrta_allocate PRIVATE DHRTA_VERSION="${dhrta_VERSION}")
target_compile_definitions(allocation_bench PRIVATE DHRTA_VERSION="${dhrta_VERSION}")

set_target_properties(dhrta_allocate allocation_bench PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})

install(TARGETS dhrta_core dhrta_mission_io
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS dhrta_allocate allocation_bench
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_allocation_core test/gtest/test_allocation_core.cpp)
  if(TARGET test_allocation_core)
    target_link_libraries(test_allocation_core dhrta_core)
  endif()
  catkin_add_gtest(test_mission_io test/gtest/test_mission_io.cpp)
  if(TARGET test_mission_io)
    target_link_libraries(test_mission_io dhrta_mission_io dhrta_core)
    target_compile_definitions(test_mission_io PRIVATE DHRTA_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
      DHRTA_ALLOCATE_BIN="$<TARGET_FILE:dhrta_allocate>")
    add_dependencies(test_mission_io dhrta_allocate)
  endif()
endif()
