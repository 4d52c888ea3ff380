# CLI integration tests of pushgrasp-reach: they run the app from PUSHGRASP_BIN_DIR and check exit
# codes, stderr and JSON. The map files are read back with the app's own map I/O.
if(TARGET pushgrasp-reach)
  pushgrasp_add_test(reach_cli_test
    SOURCES reach_cli_test.cpp ${CMAKE_SOURCE_DIR}/apps/reach/map_io.cpp
    LIBS pushgrasp::reachability nlohmann_json::nlohmann_json
    LABELS integration)
  target_include_directories(reach_cli_test PRIVATE ${CMAKE_SOURCE_DIR}/apps/reach)
  if(TARGET pushgrasp::messaging)
    target_compile_definitions(reach_cli_test PRIVATE PUSHGRASP_HAVE_MESSAGING=1)
    target_link_libraries(reach_cli_test PRIVATE pushgrasp::messaging)
  else()
    target_compile_definitions(reach_cli_test PRIVATE PUSHGRASP_HAVE_MESSAGING=0)
  endif()
  add_dependencies(reach_cli_test pushgrasp-reach)
  if(TARGET pushgrasp-exec)
    add_dependencies(reach_cli_test pushgrasp-exec)  # exec's refusal of a map of another robot
  endif()
  if(TARGET pushgrasp-plan)
    add_dependencies(reach_cli_test pushgrasp-plan)  # and plan's
  endif()
endif()
