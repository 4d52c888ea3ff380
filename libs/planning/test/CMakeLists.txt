pushgrasp_add_test(planning_test
  SOURCES planner_test.cpp ${PUSHGRASP_PLANNING_REACH_FALLBACK}
  LIBS pushgrasp::planning)
pushgrasp_add_test(policy_test
  SOURCES policy_test.cpp ${PUSHGRASP_PLANNING_REACH_FALLBACK}
  LIBS pushgrasp::planning)
