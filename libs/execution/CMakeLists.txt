# libs/execution: the executor (plan -> actions -> observe -> replan) and the worlds it drives
# through one interface (world.hpp): point (the learning scene), arm (in-process), lcm (the sim).
pushgrasp_add_library(execution
  SOURCES src/executor.cpp src/point_world.cpp src/plan_source.cpp src/kinematic_arm.cpp
  PUBLIC_LIBS pushgrasp::core pushgrasp::kinematics pushgrasp::physics pushgrasp::planning
              pushgrasp::messaging
  PRIVATE_LIBS spdlog::spdlog)

if(BUILD_TESTING)
  pushgrasp_add_test(execution_test SOURCES test/execution_test.cpp LIBS pushgrasp::execution)
endif()
