# pushgrasp-plan from the command line: JSON keys, exit codes, error messages.
pushgrasp_add_test(plan_cli_test
  SOURCES cli_test.cpp
  LIBS nlohmann_json::nlohmann_json
  LABELS integration)
add_dependencies(plan_cli_test pushgrasp-plan)

# files made by libs/messaging (.pgmap, .pgmodel, .pgplan) through --map / --model / --out
if(TARGET pushgrasp::messaging)
  pushgrasp_add_test(plan_files_test
    SOURCES files_test.cpp
    LIBS pushgrasp::messaging pushgrasp::learning pushgrasp::reachability nlohmann_json::nlohmann_json
    LABELS integration)
  add_dependencies(plan_files_test pushgrasp-plan)
endif()

# pushgrasp-plan policy and its .pgpolicy file
if(TARGET pushgrasp::messaging)
  pushgrasp_add_test(plan_policy_cli_test
    SOURCES policy_cli_test.cpp
    LIBS pushgrasp::messaging nlohmann_json::nlohmann_json
    LABELS integration)
  add_dependencies(plan_policy_cli_test pushgrasp-plan)
endif()
