# pytest through catkin: `catkin_make run_tests` runs the Python tests too, with the
# build's interpreter (PYTHON_EXECUTABLE: the .venv of make setup, which has the
# planners), their JUnit XML next to the gtest and rostest results.
#   python      dhrta/test/python: the package's unit and integration tests
#   workspace   tools/test/python: the checks of the whole workspace (declared
#               dependencies, the console tools, the ROSPlan interfaces), except
#               the install-space test, which runs `make install` on this build
#               tree: tools/run_tests.sh runs it after run_tests.
# A test still running after 900 s prints every thread's stack (where it hangs) to the log.
# Included by dhrta/CMakeLists.txt, last (the targets the tests run are defined).
if(CATKIN_ENABLE_TESTING)
  function(dhrta_add_pytest name dir)
    set(xml ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-${name}.xml)
    string(REPLACE ";" " " extra "${ARGN}")
    catkin_run_tests_target(pytest ${name} pytest-${name}.xml
      COMMAND "${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider -o faulthandler_timeout=900 --junitxml=${xml} ${extra} ${dir}"
      WORKING_DIRECTORY ${dir}
      DEPENDENCIES dhrta_allocate allocation_bench)
  endfunction()
  dhrta_add_pytest(python ${PROJECT_SOURCE_DIR}/test/python)
  get_filename_component(DHRTA_WORKSPACE_TESTS ${PROJECT_SOURCE_DIR}/../tools/test/python ABSOLUTE)
  dhrta_add_pytest(workspace ${DHRTA_WORKSPACE_TESTS} --ignore=${DHRTA_WORKSPACE_TESTS}/test_install_space.py)
endif()
