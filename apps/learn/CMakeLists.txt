# pushgrasp-learn: learns push/grasp models in Bullet or ODE, inspects, compares and merges them.
# The app's pieces are a small library so that tests/learn can use them too.
add_library(pushgrasp_learn_app STATIC serve.cpp)
target_include_directories(pushgrasp_learn_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(pushgrasp_learn_app PRIVATE ${PUSHGRASP_WARNINGS})
target_link_libraries(pushgrasp_learn_app PUBLIC pushgrasp::learning pushgrasp::core pushgrasp::messaging
  PRIVATE nlohmann_json::nlohmann_json spdlog::spdlog)

pushgrasp_add_app(learn
  SOURCES main.cpp
  LIBS pushgrasp::app_common pushgrasp_learn_app pushgrasp::execution pushgrasp::physics pushgrasp::core CLI11::CLI11 nlohmann_json::nlohmann_json)
