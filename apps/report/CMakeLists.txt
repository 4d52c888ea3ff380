# apps/report: pushgrasp-report, PNG figures of plans, maps and models (issue 7).
# The drawing translation (plan -> scene, map -> heat map, model row -> bar chart) is a small
# library so tests/report can draw from structs they build; the app adds file loading.

if(NOT TARGET pushgrasp::core OR NOT TARGET pushgrasp::learning OR NOT TARGET pushgrasp::render)
  message(STATUS "pushgrasp-report: skipped (needs pushgrasp::core, learning, render)")
  return()
endif()

add_library(pushgrasp_report_figures STATIC src/figures.cpp src/policy_page.cpp)
target_include_directories(pushgrasp_report_figures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(pushgrasp_report_figures PRIVATE ${PUSHGRASP_WARNINGS})
target_link_libraries(pushgrasp_report_figures PUBLIC pushgrasp::core pushgrasp::learning pushgrasp::render)
# plan.hpp and reach_map.hpp are used as plain structs (no library code is called)
foreach(lib IN ITEMS planning reachability)
  if(TARGET pushgrasp::${lib})
    target_link_libraries(pushgrasp_report_figures PUBLIC pushgrasp::${lib})
  else()
    target_include_directories(pushgrasp_report_figures PUBLIC ${CMAKE_SOURCE_DIR}/libs/${lib}/include)
  endif()
endforeach()

if(TARGET pushgrasp::messaging AND TARGET pushgrasp::kinematics)
  pushgrasp_add_app(report
    SOURCES src/main.cpp src/report_io.cpp src/run_log.cpp src/run_report.cpp src/watch.cpp src/arm.cpp src/robot_view.cpp src/learning_curve.cpp
    LIBS pushgrasp::app_common pushgrasp_report_figures pushgrasp::messaging pushgrasp::kinematics CLI11::CLI11 nlohmann_json::nlohmann_json spdlog::spdlog)
else()
  message(STATUS "pushgrasp-report: app skipped until libs/messaging exists (figures library built)")
endif()
