# Failures: per-robot replanning after an action failure, reallocation
# of a lost AUV's goals, coordinator restart.  Code: src/dhrta/coordinator/recovery.py (plain)
# + coordinator{,_ros}.py; pytest: test/python/test_reallocation.py,
# test_goal_status.py; rostests here (small mission, high speed factor).
if(CATKIN_ENABLE_TESTING)
  add_rostest(test/failure_action.test)
  add_rostest(test/failure_restart.test)
  add_rostest(test/failure_centralised.test)
  add_rostest(test/executor_restart.test)
  add_rostest(test/master_crash.test)
  add_rostest(test/bad_waypoint.test)
  add_rostest(test/planner_hang.test)
  add_rostest(test/kb_restart.test)
  add_rostest(test/lying_planner.test)
  add_rostest(test/sigint_resume.test)
  add_rostest(test/goal_isolation.test)
endif()
