# Fuzz targets (tests/fuzz/targets/*.cpp, one LLVMFuzzerTestOneInput each) for every loader,
# message handler, config and text parser that takes outside input.
#  - normal build (any compiler): fuzz_replay_<target> replays tests/fuzz/corpus/<target> and
#    tests/fuzz/regressions/<target> through the entry function, as the ctest test fuzz_<target>;
#  - PUSHGRASP_FUZZ=ON with clang: also fuzz_<target>, a libFuzzer binary (tools/fuzz runs them).
# And limits_test: what input may cost (huge array claims, absurd plan requests, huge URDFs).

set(fuzz_dir ${CMAKE_CURRENT_SOURCE_DIR})
set(plan_src ${CMAKE_SOURCE_DIR}/apps/plan/src)
set(learn_src ${CMAKE_SOURCE_DIR}/apps/learn)

# what each target links: the libraries, plus the app sources holding its handler
set(fuzz_pgmap_libs pushgrasp::messaging)
set(fuzz_pgmodel_libs pushgrasp::messaging)
set(fuzz_pgplan_libs pushgrasp::messaging)
set(fuzz_lcmlog_libs pushgrasp::messaging)
set(fuzz_pose_libs pushgrasp::core)
set(fuzz_config_libs pushgrasp::core pushgrasp::kinematics pushgrasp::physics pushgrasp::planning)
set(fuzz_urdf_libs pushgrasp::kinematics)
set(fuzz_msg_heartbeat_libs pushgrasp::lcmtypes)
set(fuzz_msg_plan_libs pushgrasp::messaging)
set(fuzz_msg_plan_request_libs pushgrasp_fuzz_plan_service)
set(fuzz_msg_reach_map_libs pushgrasp_fuzz_plan_service)
set(fuzz_msg_model_libs pushgrasp_fuzz_plan_service)
set(fuzz_msg_action_outcome_libs pushgrasp_learn_app)
set(fuzz_msg_task_libs pushgrasp::execution)
set(fuzz_targets pgmap pgmodel pgplan lcmlog pose config urdf msg_heartbeat msg_plan msg_plan_request
    msg_reach_map msg_model msg_action_outcome msg_task)

set(fuzz_libfuzzer OFF)
if(PUSHGRASP_FUZZ)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    set(fuzz_libfuzzer ON)
  else()
    message(WARNING "PUSHGRASP_FUZZ needs clang (CC=clang CXX=clang++): only the replay tests are built")
  endif()
endif()

# the handlers that live in apps: their sources compiled once for all fuzz targets and tests
add_library(pushgrasp_fuzz_plan_service STATIC ${plan_src}/serve.cpp)
target_include_directories(pushgrasp_fuzz_plan_service PUBLIC ${plan_src})
target_link_libraries(pushgrasp_fuzz_plan_service PUBLIC pushgrasp::planning pushgrasp::messaging spdlog::spdlog)
foreach(t IN ITEMS pushgrasp_fuzz_plan_service)
  target_compile_options(${t} PRIVATE ${PUSHGRASP_WARNINGS})
  set_target_properties(${t} PROPERTIES EXCLUDE_FROM_ALL ON)
endforeach()

foreach(name IN LISTS fuzz_targets)
  set(src ${fuzz_dir}/targets/${name}.cpp)
  set(libs ${fuzz_${name}_libs})
  # replay driver: every build, a ctest test
  add_executable(fuzz_replay_${name} ${src} ${fuzz_dir}/replay_main.cpp)
  target_link_libraries(fuzz_replay_${name} PRIVATE ${libs})
  target_compile_options(fuzz_replay_${name} PRIVATE ${PUSHGRASP_WARNINGS})
  target_compile_definitions(fuzz_replay_${name} PRIVATE PUSHGRASP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  set_target_properties(fuzz_replay_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  add_test(NAME fuzz_${name} COMMAND fuzz_replay_${name} ${fuzz_dir}/corpus/${name} ${fuzz_dir}/regressions/${name})
  set_tests_properties(fuzz_${name} PROPERTIES LABELS unit TIMEOUT 300)
  if(fuzz_libfuzzer)
    add_executable(fuzz_${name} ${src})
    target_link_libraries(fuzz_${name} PRIVATE ${libs})
    target_compile_options(fuzz_${name} PRIVATE ${PUSHGRASP_WARNINGS} -fsanitize=fuzzer,address,undefined)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_compile_definitions(fuzz_${name} PRIVATE PUSHGRASP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
    list(APPEND fuzz_binaries fuzz_${name})
  endif()
endforeach()
if(fuzz_libfuzzer)
  add_custom_target(fuzz_all DEPENDS ${fuzz_binaries})
endif()

pushgrasp_add_test(limits_test SOURCES ${fuzz_dir}/limits_test.cpp
  LIBS pushgrasp_fuzz_plan_service pushgrasp::execution pushgrasp::messaging pushgrasp::kinematics pushgrasp::planning
       pushgrasp::physics)

# the seed corpus writer (run by hand after a format change; see make_corpus.cpp)
add_executable(fuzz_make_corpus EXCLUDE_FROM_ALL ${fuzz_dir}/make_corpus.cpp)
target_link_libraries(fuzz_make_corpus PRIVATE pushgrasp_fuzz_plan_service pushgrasp::messaging)
target_compile_options(fuzz_make_corpus PRIVATE ${PUSHGRASP_WARNINGS} -Wno-restrict)  # gcc 12 false positive in std::string
target_compile_definitions(fuzz_make_corpus PRIVATE PUSHGRASP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_target_properties(fuzz_make_corpus PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
