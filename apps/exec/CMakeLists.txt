pushgrasp_add_app(exec
  SOURCES src/main.cpp src/executor.cpp src/sim_robot.cpp src/plan_source.cpp src/arm.cpp
  LIBS pushgrasp::messaging pushgrasp::physics pushgrasp::planning pushgrasp::kinematics
       CLI11::CLI11 nlohmann_json::nlohmann_json spdlog::spdlog)
