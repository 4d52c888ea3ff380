pushgrasp_add_test(planning_test
  SOURCES planner_test.cpp ${PUSHGRASP_PLANNING_REACH_FALLBACK}
  LIBS pushgrasp::planning)
