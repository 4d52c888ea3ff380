# libs/execution: the executor (plan -> actions -> observe -> replan), the arm's motions for each
# action (OMPL's RRTConnect for approaches), and the worlds it drives through one interface
# (world.hpp): point (the learning scene), arm (in-process), lcm (the sim process).
if(NOT (ompl_FOUND OR OMPL_FOUND))
  message(FATAL_ERROR "libs/execution needs OMPL (Debian: libompl-dev; tools/bootstrap installs it)")
endif()
pushgrasp_add_library(execution
  SOURCES src/executor.cpp src/point_world.cpp src/plan_source.cpp src/policy_source.cpp src/kinematic_arm.cpp src/arm_motion.cpp
          src/arm_world.cpp src/lcm_world.cpp src/worlds.cpp
          src/bench_tasks.cpp src/learning_bench.cpp src/world_model.cpp
  PUBLIC_LIBS pushgrasp::core pushgrasp::kinematics pushgrasp::physics pushgrasp::planning
              pushgrasp::messaging
  PRIVATE_LIBS spdlog::spdlog)
target_include_directories(pushgrasp_execution SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
# only libompl itself: its boost dependencies come through its DT_NEEDED entries (Debian 12 ships
# libboost_serialization.so.1.74.0 without the dev symlink OMPL's config names)
set(execution_ompl_libs ${OMPL_LIBRARIES})
list(FILTER execution_ompl_libs INCLUDE REGEX "ompl")
target_link_libraries(pushgrasp_execution PRIVATE ${execution_ompl_libs})

if(BUILD_TESTING)
  pushgrasp_add_test(execution_test SOURCES test/execution_test.cpp test/arm_motion_test.cpp test/policy_source_test.cpp
    test/world_model_test.cpp
    LIBS pushgrasp::execution)
endif()
