# The shell tools (tools/demo, tools/lcm-spy, ...): help and refusals, no build products needed.
add_test(NAME tools_scripts COMMAND ${PUSHGRASP_VENV}/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/scripts_test.py)
set_tests_properties(tools_scripts PROPERTIES LABELS integration TIMEOUT 120)
