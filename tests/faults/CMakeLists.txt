# Fault tests with real processes (issue 8): kill -9 of each service during a task, a planner that
# stalls (SIGSTOP/SIGCONT), a burst of 1000 plan requests, two tasks at once. They use the system
# tests' fixture (reach map + SSL model) and harness (tests/system/system_test.py).
set(data ${CMAKE_BINARY_DIR}/test-data/system)
foreach(case IN ITEMS kill_plan kill_learn kill_exec slow_plan burst two_tasks two_executors task_flood)
  add_test(NAME fault_${case} COMMAND ${PUSHGRASP_VENV}/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/fault_test.py ${case})
  set_tests_properties(fault_${case} PROPERTIES
    FIXTURES_REQUIRED system_data LABELS integration TIMEOUT 240 RUN_SERIAL TRUE
    ENVIRONMENT "PUSHGRASP_SOURCE_DIR=${CMAKE_SOURCE_DIR};PUSHGRASP_BIN_DIR=${CMAKE_BINARY_DIR}/bin;PUSHGRASP_TEST_DATA=${data};PUSHGRASP_PYTHON_TYPES=${CMAKE_BINARY_DIR}/python")
endforeach()
