# Reachability: pushability and graspability maps (build with threads and shards, merge, stats).
pushgrasp_add_library(reachability
  SOURCES src/reach_map.cpp src/builder.cpp
  PUBLIC_LIBS pushgrasp::core pushgrasp::kinematics Eigen3::Eigen Threads::Threads)

if(BUILD_TESTING)
  pushgrasp_add_test(reachability_test SOURCES test/reachability_test.cpp
    LIBS pushgrasp::reachability)
endif()
