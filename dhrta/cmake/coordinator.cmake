# Mission coordinator, report and demo runner: scripts/mission_coordinator
# and scripts/run_mission over src/dhrta/{mission,mission_pddl,coordinator,
# coordinator_ros,report,run_mission}.py (installed with the other scripts by
# dhrta/CMakeLists.txt); their pytest lives in test/python (test_mission*,
# test_coordinator*, test_report*).  Here: the rostests of a whole small mission, and of one AUV failing in it.
if(CATKIN_ENABLE_TESTING)
  add_rostest(test/mission_small.test)
  add_rostest(test/mission_failure.test)
endif()
