# The running mission: action executors (scripts/action_executor over
# src/dhrta/executor*.py), the fleet launcher and the top-level launch/ files.
# Their pytest lives in test/python; here: the rostests that need a running graph.
if(CATKIN_ENABLE_TESTING)
  add_rostest(test/executor_sim.test)
  add_rostest(test/executor_sim_fast.test)
  add_rostest(test/executor_fleet.test)
  add_rostest(test/mission_speeds.test)
endif()
