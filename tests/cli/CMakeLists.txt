# Every command shown in README.md's ```sh blocks and in any --help (apps, subcommands, tools/
# scripts, the Python client), read from the files and the programs at run time and run on the
# demo's data (tools/demo --no-build into a private folder); benchmarks and the learning of every
# class at the small sizes README.md shows for them; as many at a time as there are cores, each
# after the earlier ones that write what it reads. `documented_commands_test.py --list` prints
# what it would run and what each waits for.
add_test(NAME documented_commands
  COMMAND ${PUSHGRASP_VENV}/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/documented_commands_test.py)
# The demo's SSL model is the system tests' fixture's (tests/system): learned once. About 5 min
# of CPU; sanitized (--sanitize) the same commands take several times as long.
if(PUSHGRASP_SANITIZE)
  set(documented_timeout 3600)
else()
  set(documented_timeout 900)
endif()
set_tests_properties(documented_commands PROPERTIES
  LABELS integration TIMEOUT ${documented_timeout} RUN_SERIAL TRUE FIXTURES_REQUIRED system_data
  ENVIRONMENT "PUSHGRASP_SOURCE_DIR=${CMAKE_SOURCE_DIR};PUSHGRASP_BIN_DIR=${CMAKE_BINARY_DIR}/bin;PUSHGRASP_PYTHON_TYPES=${CMAKE_BINARY_DIR}/python;PUSHGRASP_TEST_DATA=${CMAKE_BINARY_DIR}/test-data/system")

# The README's tools/fuzz commands (the fuzz table's protocol) at the small size the README shows:
# tools/fuzz builds its clang/libFuzzer tree in build/fuzz-tree (clang installed when missing),
# every target must run clean. Apart from documented_commands: it needs none of the demo's data,
# and its first build takes minutes of its own.
add_test(NAME documented_fuzz
  COMMAND ${PUSHGRASP_VENV}/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/documented_commands_test.py --fuzz)
set_tests_properties(documented_fuzz PROPERTIES LABELS integration TIMEOUT 3000
  ENVIRONMENT "PUSHGRASP_SOURCE_DIR=${CMAKE_SOURCE_DIR};PUSHGRASP_BIN_DIR=${CMAKE_BINARY_DIR}/bin;PUSHGRASP_PYTHON_TYPES=${CMAKE_BINARY_DIR}/python")

# The one command-line convention of apps/common (global options on either side of the
# subcommand, unknown subcommands named, strict numbers, errors named by flag or file).
add_test(NAME cli_convention
  COMMAND ${PUSHGRASP_VENV}/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/convention_test.py)
set_tests_properties(cli_convention PROPERTIES LABELS integration TIMEOUT 300
  ENVIRONMENT "PUSHGRASP_BIN_DIR=${CMAKE_BINARY_DIR}/bin;PUSHGRASP_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
