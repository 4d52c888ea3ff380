pushgrasp_add_app(exec
  SOURCES src/main.cpp src/bench.cpp src/bench_learning_cli.cpp
  LIBS pushgrasp::app_common pushgrasp::execution pushgrasp::messaging CLI11::CLI11 nlohmann_json::nlohmann_json spdlog::spdlog)
