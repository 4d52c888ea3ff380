# pushgrasp-sim: the world as a process (issue 13): `serve` speaks the robot-driver protocol over
# LCM, `bench` measures the arm world's real-time factor.
pushgrasp_add_app(sim
  SOURCES src/main.cpp src/serve.cpp src/bench.cpp
  LIBS pushgrasp::app_common pushgrasp::physics pushgrasp::messaging pushgrasp::kinematics
       CLI11::CLI11 nlohmann_json::nlohmann_json spdlog::spdlog)
