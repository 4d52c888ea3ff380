# libs/planning: RRT push planner, grasp planner, mixed planner (section IV, algorithms 1-6).
pushgrasp_add_library(planning
  SOURCES
    src/plan.cpp
    src/params.cpp
    src/planner.cpp
    src/planner_grasp.cpp
    src/planner_mixed.cpp
    src/planner_rrt.cpp
    src/policy.cpp
    src/service.cpp
    src/termination.cpp
  PUBLIC_LIBS pushgrasp::core pushgrasp::learning)
if(TARGET pushgrasp::reachability)
  target_link_libraries(pushgrasp_planning PUBLIC pushgrasp::reachability)
  set(PUSHGRASP_PLANNING_REACH_FALLBACK "" CACHE INTERNAL "")
else()
  # reachability not built yet: its header only; tests and apps link the fallback below
  target_include_directories(pushgrasp_planning PUBLIC ${CMAKE_SOURCE_DIR}/libs/reachability/include)
  set(PUSHGRASP_PLANNING_REACH_FALLBACK ${CMAKE_CURRENT_SOURCE_DIR}/test/reach_map_fallback.cpp
      CACHE INTERNAL "temporary ReachMap implementation until libs/reachability exists")
endif()

if(BUILD_TESTING)
  add_subdirectory(test)
endif()
