# The per-AUV ROSPlan-style stack: knowledge_base, problem_interface,
# planner_interface, parsing_interface and plan_dispatcher are Python scripts in
# scripts/ (installed by dhrta/CMakeLists.txt) over dhrta.rosplan; their pytest
# lives in test/python. Here: the rostest of two AUV stacks with fake executors.
if(CATKIN_ENABLE_TESTING)
  add_rostest(test/rosplan_stack.test)
  # a ROSPlan-protocol action interface running an AUV of auv_sim under the stack
  add_rostest(test/rosplan_protocol.test)
endif()
