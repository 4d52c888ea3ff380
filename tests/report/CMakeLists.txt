# Report figures and the pushgrasp-report CLI (issue 7).
if(NOT TARGET pushgrasp_report_figures)
  return()
endif()

pushgrasp_add_test(report_figures_test
  SOURCES figures_test.cpp
  LIBS pushgrasp_report_figures)

if(TARGET pushgrasp-report)
  pushgrasp_add_test(report_cli_test
    SOURCES cli_test.cpp
    LIBS pushgrasp::messaging pushgrasp::kinematics pushgrasp::core
    LABELS integration)
  add_dependencies(report_cli_test pushgrasp-report)
endif()
