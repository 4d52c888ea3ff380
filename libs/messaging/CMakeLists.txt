# messaging: the only library that knows LCM. Conversions between library types and lcmtypes,
# message files (.pgmap, .pgmodel, .pgplan), the bus with heartbeats.
pushgrasp_add_library(messaging
  SOURCES src/convert.cpp src/files.cpp src/log_file.cpp src/bus.cpp src/task_claims.cpp src/arm_convert.cpp
          src/policy_convert.cpp
  PUBLIC_LIBS pushgrasp::lcmtypes pushgrasp::core pushgrasp::reachability pushgrasp::learning
              pushgrasp::planning
  PRIVATE_LIBS spdlog::spdlog pushgrasp::physics)

pushgrasp_add_test(messaging_test
  SOURCES test/convert_test.cpp test/files_test.cpp test/bus_test.cpp test/arm_convert_test.cpp
  LIBS pushgrasp::messaging pushgrasp::physics)
