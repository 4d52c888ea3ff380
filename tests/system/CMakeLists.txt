# The whole system: real processes over real LCM (udpm, ttl=0, a private port per test).
# A fixture builds the reach map and the SSL model once into the build tree. These tests are
# about the processes (messages, liveness, learning, replay), so they plan on the ubiquitous map
# of the paper's fig. 10(b); the iCub map is built and checked by tests/reach and tools/demo.
set(data ${CMAKE_BINARY_DIR}/test-data/system)
add_test(NAME system_fixture_map
  COMMAND ${CMAKE_BINARY_DIR}/bin/pushgrasp-reach build --ubiquitous --quiet --out ${data}/reach.pgmap)
add_test(NAME system_fixture_model
  COMMAND ${CMAKE_BINARY_DIR}/bin/pushgrasp-learn all --class SSL --quiet --out-dir ${data})
set_tests_properties(system_fixture_map system_fixture_model PROPERTIES
  FIXTURES_SETUP system_data LABELS integration TIMEOUT 600)

foreach(case IN ITEMS task client objects watch watch_burst learning experience unsaved replay kill silent garbage policy mismatch)
  add_test(NAME system_${case} COMMAND ${PUSHGRASP_VENV}/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/system_test.py ${case})
  set_tests_properties(system_${case} PROPERTIES
    FIXTURES_REQUIRED system_data LABELS integration TIMEOUT 600 RUN_SERIAL TRUE
    ENVIRONMENT "PUSHGRASP_SOURCE_DIR=${CMAKE_SOURCE_DIR};PUSHGRASP_BIN_DIR=${CMAKE_BINARY_DIR}/bin;PUSHGRASP_TEST_DATA=${data};PUSHGRASP_PYTHON_TYPES=${CMAKE_BINARY_DIR}/python;PUSHGRASP_VENV=${PUSHGRASP_VENV}")
endforeach()

# pushgrasp-exec bench-learning and pushgrasp-report learning on the fixture
add_test(NAME exec_bench_learning COMMAND ${PUSHGRASP_VENV}/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/bench_learning_test.py)
set_tests_properties(exec_bench_learning PROPERTIES
  FIXTURES_REQUIRED system_data LABELS integration TIMEOUT 900
  ENVIRONMENT "PUSHGRASP_BIN_DIR=${CMAKE_BINARY_DIR}/bin;PUSHGRASP_TEST_DATA=${data}")

# pushgrasp-exec bench on the fixture: its JSON rows and the modes it compares
add_test(NAME exec_bench COMMAND ${PUSHGRASP_VENV}/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/exec_bench_test.py)
set_tests_properties(exec_bench PROPERTIES
  FIXTURES_REQUIRED system_data LABELS integration TIMEOUT 900
  ENVIRONMENT "PUSHGRASP_BIN_DIR=${CMAKE_BINARY_DIR}/bin;PUSHGRASP_TEST_DATA=${data}")

# pushgrasp-exec run --planner policy [--policy FILE] on the fixture, and its refusals
add_test(NAME exec_policy COMMAND ${PUSHGRASP_VENV}/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/exec_policy_test.py)
set_tests_properties(exec_policy PROPERTIES
  FIXTURES_REQUIRED system_data LABELS integration TIMEOUT 600
  ENVIRONMENT "PUSHGRASP_BIN_DIR=${CMAKE_BINARY_DIR}/bin;PUSHGRASP_TEST_DATA=${data}")

# pushgrasp-exec run --experience FILE: whole events appended, a cut-short tail cut, bad targets refused
add_test(NAME exec_experience COMMAND ${PUSHGRASP_VENV}/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/exec_experience_test.py)
set_tests_properties(exec_experience PROPERTIES
  FIXTURES_REQUIRED system_data LABELS integration TIMEOUT 600
  ENVIRONMENT "PUSHGRASP_BIN_DIR=${CMAKE_BINARY_DIR}/bin;PUSHGRASP_TEST_DATA=${data}")

# bench --shard K/N + merge: the merged result equals one run
add_test(NAME exec_bench_shard COMMAND ${PUSHGRASP_VENV}/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/exec_bench_shard_test.py)
set_tests_properties(exec_bench_shard PROPERTIES
  FIXTURES_REQUIRED system_data LABELS integration TIMEOUT 900
  ENVIRONMENT "PUSHGRASP_BIN_DIR=${CMAKE_BINARY_DIR}/bin;PUSHGRASP_TEST_DATA=${data}")

# pushgrasp-sim alone: trajectories tracked and refused, resets, garbage (no fixture needed)
foreach(case IN ITEMS track refuse reset garbage track_ode refuse_ode)
  string(REPLACE "_ode" ";ode" args ${case})  # CASE_ode: the case in pushgrasp-sim --engine ode
  add_test(NAME sim_${case} COMMAND ${PUSHGRASP_VENV}/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/sim_test.py ${args})
  set_tests_properties(sim_${case} PROPERTIES
    LABELS integration TIMEOUT 300 RUN_SERIAL TRUE
    ENVIRONMENT "PUSHGRASP_BIN_DIR=${CMAKE_BINARY_DIR}/bin;PUSHGRASP_PYTHON_TYPES=${CMAKE_BINARY_DIR}/python")
endforeach()

# pushgrasp-sim bench ends whatever the solver settings (10 solver iterations hung it: the joints
# left their limits, every command was refused, the clock stood still); TIMEOUT bounds it
add_test(NAME sim_bench_solver COMMAND ${PUSHGRASP_VENV}/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/sim_bench_test.py)
set_tests_properties(sim_bench_solver PROPERTIES
  LABELS integration TIMEOUT 300
  ENVIRONMENT "PUSHGRASP_SOURCE_DIR=${CMAKE_SOURCE_DIR};PUSHGRASP_BIN_DIR=${CMAKE_BINARY_DIR}/bin;PUSHGRASP_VENV=${PUSHGRASP_VENV}")

# pushgrasp-exec with the arm over LCM: the same task and seed give the same run in process
# (--world arm) and over LCM against pushgrasp-sim (--world lcm), in Bullet and in ODE; a dead or silent pushgrasp-sim
# ends the task failed with the reason.
foreach(case IN ITEMS same same_ode dead silent)
  add_test(NAME exec_world_${case} COMMAND ${PUSHGRASP_VENV}/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/exec_world_test.py ${case})
  set_tests_properties(exec_world_${case} PROPERTIES
    FIXTURES_REQUIRED system_data LABELS integration TIMEOUT 900 RUN_SERIAL TRUE
    ENVIRONMENT "PUSHGRASP_BIN_DIR=${CMAKE_BINARY_DIR}/bin;PUSHGRASP_TEST_DATA=${CMAKE_BINARY_DIR}/test-data/system;PUSHGRASP_PYTHON_TYPES=${CMAKE_BINARY_DIR}/python")
endforeach()
