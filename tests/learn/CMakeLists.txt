# pushgrasp-learn: the CLI end to end, and the physics checks that need whole models
# (Bullet vs ODE agreement, derived rows vs direct simulation at a yaw).
pushgrasp_add_test(learn_cli_test
  SOURCES learn_cli_test.cpp
  LIBS pushgrasp_learn_app pushgrasp::core nlohmann_json::nlohmann_json
  LABELS integration)
add_dependencies(learn_cli_test pushgrasp-learn)

pushgrasp_add_test(learn_models_test
  SOURCES learn_models_test.cpp
  LIBS pushgrasp_learn_app pushgrasp::physics pushgrasp::learning pushgrasp::core
  LABELS integration)
