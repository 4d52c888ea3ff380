# Helpers shared by every CMakeLists.txt of the project.

set(PUSHGRASP_WARNINGS -Wall -Wextra -Werror)

# pushgrasp_add_library(name SOURCES a.cpp ... [PUBLIC_LIBS ...] [PRIVATE_LIBS ...])
# -> target pushgrasp_<name>, alias pushgrasp::<name>, headers in libs/<name>/include.
function(pushgrasp_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  add_library(pushgrasp_${name} STATIC ${ARG_SOURCES})
  add_library(pushgrasp::${name} ALIAS pushgrasp_${name})
  target_include_directories(pushgrasp_${name} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                     $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_options(pushgrasp_${name} PRIVATE ${PUSHGRASP_WARNINGS})
  target_link_libraries(pushgrasp_${name} PUBLIC ${ARG_PUBLIC_LIBS} PRIVATE ${ARG_PRIVATE_LIBS})
  set_target_properties(pushgrasp_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME ${name})
  # a sanitized build's libraries need the sanitizers' runtimes wherever they are linked, an
  # installed consumer's too
  if(PUSHGRASP_SANITIZE)
    target_link_options(pushgrasp_${name} INTERFACE -fsanitize=address,undefined)
  endif()
  # installed as pushgrasp::<name> (tools/cmake/pushgraspConfig.cmake.in)
  install(TARGETS pushgrasp_${name} EXPORT pushgraspTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# pushgrasp_add_app(name SOURCES main.cpp ... LIBS ...) -> executable bin/pushgrasp-<name>
function(pushgrasp_add_app name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(pushgrasp-${name} ${ARG_SOURCES})
  target_compile_options(pushgrasp-${name} PRIVATE ${PUSHGRASP_WARNINGS})
  target_link_libraries(pushgrasp-${name} PRIVATE ${ARG_LIBS})
  install(TARGETS pushgrasp-${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

# the Catch2 (v2) main, compiled once
if(NOT TARGET pushgrasp_catch_main)
  file(WRITE ${CMAKE_BINARY_DIR}/catch_main.cpp "#define CATCH_CONFIG_MAIN\n#include <catch2/catch.hpp>\n")
  add_library(pushgrasp_catch_main STATIC ${CMAKE_BINARY_DIR}/catch_main.cpp)
  target_link_libraries(pushgrasp_catch_main PUBLIC Catch2::Catch2)
endif()

# pushgrasp_add_test(name SOURCES a_test.cpp ... LIBS ... [LABELS ...])
# A Catch2 test executable whose TEST_CASEs become ctest tests. Tests find the source tree,
# the build tree, the apps and the project's Python through compile definitions.
function(pushgrasp_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_compile_options(${name} PRIVATE ${PUSHGRASP_WARNINGS})
  target_link_libraries(${name} PRIVATE pushgrasp_catch_main ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE
    PUSHGRASP_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    PUSHGRASP_BINARY_DIR="${CMAKE_BINARY_DIR}"
    PUSHGRASP_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
    PUSHGRASP_PYTHON="${PUSHGRASP_VENV}/bin/python")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  # one ctest test per TEST_CASE; "-w NoTests": a name the discovery mangles (CMake splits names
  # at ';') matches no test case and fails instead of passing without running anything
  catch_discover_tests(${name} PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT 600
    EXTRA_ARGS -w NoTests
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
endfunction()

# pushgrasp_lcm_types(target file.lcm ...)
# Generates C++ headers (INTERFACE target <target>, alias pushgrasp::lcmtypes), Python modules in
# ${CMAKE_BINARY_DIR}/python and, when a JDK is present, ${CMAKE_BINARY_DIR}/java/pushgrasp_lcmtypes.jar.
function(pushgrasp_lcm_types target)
  set(cpp_dir ${CMAKE_BINARY_DIR}/lcmtypes/cpp)
  set(py_dir ${CMAKE_BINARY_DIR}/python)
  set(java_dir ${CMAKE_BINARY_DIR}/lcmtypes/java)
  set(stamp ${CMAKE_BINARY_DIR}/lcmtypes/generated.stamp)
  # one struct per file, named as the file: declare the headers so that ninja rebuilds what
  # includes them when a type changes
  set(headers)
  foreach(f IN LISTS ARGN)
    get_filename_component(type ${f} NAME_WE)
    list(APPEND headers ${cpp_dir}/pushgrasp/${type}.hpp)
  endforeach()
  add_custom_command(OUTPUT ${stamp} ${headers}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${cpp_dir} ${java_dir} ${py_dir}/pushgrasp
    COMMAND ${CMAKE_COMMAND} -E make_directory ${cpp_dir} ${py_dir} ${java_dir}
    COMMAND ${LCM_GEN} --cpp --cpp-std c++11 --cpp-hpath ${cpp_dir} --python --ppath ${py_dir}
            --java --jpath ${java_dir} ${ARGN}
    COMMAND ${CMAKE_COMMAND} -DDIR=${cpp_dir} -P ${CMAKE_SOURCE_DIR}/tools/cmake/LcmGuardArrays.cmake
    COMMAND ${CMAKE_COMMAND} -E touch ${stamp}
    DEPENDS ${ARGN} ${CMAKE_SOURCE_DIR}/tools/cmake/LcmGuardArrays.cmake COMMENT "lcm-gen: ${target}" VERBATIM)
  add_custom_target(${target}_gen DEPENDS ${stamp})
  add_library(${target} INTERFACE)
  add_library(pushgrasp::lcmtypes ALIAS ${target})
  add_dependencies(${target} ${target}_gen)
  target_include_directories(${target} SYSTEM INTERFACE $<BUILD_INTERFACE:${cpp_dir}>
                                                        $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} INTERFACE PkgConfig::LCM)
  set_target_properties(${target} PROPERTIES EXPORT_NAME lcmtypes)
  install(TARGETS ${target} EXPORT pushgraspTargets)
  install(DIRECTORY ${cpp_dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(DIRECTORY ${py_dir}/pushgrasp DESTINATION ${CMAKE_INSTALL_DATADIR}/pushgrasp/python
          PATTERN __pycache__ EXCLUDE)
  if(Java_JAVAC_EXECUTABLE AND EXISTS /usr/share/java/lcm.jar)
    set(jar ${CMAKE_BINARY_DIR}/java/pushgrasp_lcmtypes.jar)
    add_custom_command(OUTPUT ${jar}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/java/classes
      COMMAND sh -c "${Java_JAVAC_EXECUTABLE} -nowarn -d ${CMAKE_BINARY_DIR}/java/classes -cp /usr/share/java/lcm.jar $(find ${java_dir} -name '*.java')"
      COMMAND ${Java_JAR_EXECUTABLE} cf ${jar} -C ${CMAKE_BINARY_DIR}/java/classes .
      DEPENDS ${stamp} COMMENT "javac: ${target}.jar" VERBATIM)
    add_custom_target(${target}_jar ALL DEPENDS ${jar})
    install(FILES ${jar} DESTINATION ${CMAKE_INSTALL_DATADIR}/pushgrasp/java)
  endif()
endfunction()
