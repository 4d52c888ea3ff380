pushgrasp_add_test(lcm_interop_test SOURCES interop_test.cpp LIBS pushgrasp::lcmtypes LABELS integration)
target_compile_definitions(lcm_interop_test PRIVATE
  PUSHGRASP_INTEROP_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/interop.py"
  PUSHGRASP_PYTHON_TYPES="${CMAKE_BINARY_DIR}/python")
add_test(NAME lcm_spy_check COMMAND ${CMAKE_SOURCE_DIR}/tools/lcm-spy --check)
set_tests_properties(lcm_spy_check PROPERTIES LABELS integration ENVIRONMENT "PUSHGRASP_BUILD_DIR=${CMAKE_BINARY_DIR}")
add_test(NAME python_url_rule COMMAND ${PUSHGRASP_VENV}/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/url_rule.py)
set_tests_properties(python_url_rule PROPERTIES LABELS unit
  ENVIRONMENT "PUSHGRASP_PYTHON_TYPES=${CMAKE_BINARY_DIR}/python")
