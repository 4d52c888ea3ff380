cmake_minimum_required(VERSION 3.25)
project(pushgrasp VERSION 0.1.0 LANGUAGES C CXX)

# pushgrasp: push and grasp planning for a robot arm (Coelho & Bernardino, iCub).
# One target per library (pushgrasp::<name>), apps as pushgrasp-<name> in ${CMAKE_BINARY_DIR}/bin.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PUSHGRASP_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PUSHGRASP_FUZZ "Build libFuzzer targets (needs clang)" OFF)
set(PUSHGRASP_VENV "${CMAKE_SOURCE_DIR}/.venv" CACHE PATH "Python virtual environment made by tools/bootstrap")

# ccache when present: paths below the source folder are hashed relative to it, so separate
# checkouts of the tree share one cache
find_program(PUSHGRASP_CCACHE ccache)
if(PUSHGRASP_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_C_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${CMAKE_SOURCE_DIR} CCACHE_NOHASHDIR=1 ${PUSHGRASP_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${CMAKE_SOURCE_DIR} CCACHE_NOHASHDIR=1 ${PUSHGRASP_CCACHE})
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/tools/cmake)

if(PUSHGRASP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# dependencies, all from Debian's packages (tools/bootstrap installs them)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(urdfdom REQUIRED)             # no version file: never ask for a version
find_package(NLopt REQUIRED)
find_package(assimp REQUIRED)             # URDF collision meshes (libassimp-dev)
find_package(Bullet REQUIRED)              # CMake's FindBullet, not Bullet's own config
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(spdlog REQUIRED)
find_package(PNG REQUIRED)
find_package(Catch2 REQUIRED)
find_package(orocos_kdl QUIET)
find_package(ompl QUIET)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)  # SRDF (libtinyxml-dev, urdfdom's parser)
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)    # needs libglib2.0-dev
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_program(LCM_GEN lcm-gen REQUIRED)
find_package(Java COMPONENTS Development QUIET)

include(GNUInstallDirs)
include(PushgraspHelpers)
enable_testing()
include(CTest)
include(Catch)

add_subdirectory(lcmtypes)

# libraries in dependency order
foreach(lib IN ITEMS core kinematics reachability physics learning planning render messaging execution)
  if(EXISTS ${CMAKE_SOURCE_DIR}/libs/${lib}/CMakeLists.txt)
    add_subdirectory(libs/${lib})
  endif()
endforeach()

# processes
foreach(app IN ITEMS common reach learn plan exec report sim)
  if(EXISTS ${CMAKE_SOURCE_DIR}/apps/${app}/CMakeLists.txt)
    add_subdirectory(apps/${app})
  endif()
endforeach()

# the build tree looks like an install prefix to the programs: bin/../share/pushgrasp/config
# is where core::defaultConfigPath() looks (here a link to the checkout's config/)
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/share/pushgrasp)
file(CREATE_LINK ${CMAKE_SOURCE_DIR}/config ${CMAKE_BINARY_DIR}/share/pushgrasp/config SYMBOLIC)

# cmake --install: apps, libraries, headers, generated types, config examples and
# pushgraspConfig.cmake with the pushgrasp:: targets (tests/install builds a project against it)
include(CMakePackageConfigHelpers)
install(EXPORT pushgraspTargets NAMESPACE pushgrasp:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pushgrasp)
configure_package_config_file(tools/cmake/pushgraspConfig.cmake.in
  ${CMAKE_BINARY_DIR}/cmake/pushgraspConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pushgrasp
  PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/cmake/pushgraspConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/cmake/pushgraspConfig.cmake ${CMAKE_BINARY_DIR}/cmake/pushgraspConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pushgrasp)
# config examples; the installed pushgrasp.yaml keeps generated data in <prefix>/var/lib/pushgrasp
# (or $PUSHGRASP_DATA_DIR), not inside the checkout's build/
install(DIRECTORY config/ DESTINATION ${CMAKE_INSTALL_DATADIR}/pushgrasp/config PATTERN pushgrasp.yaml EXCLUDE)
install(CODE "
  file(READ \"${CMAKE_SOURCE_DIR}/config/pushgrasp.yaml\" text)
  string(REGEX REPLACE \"\ndata_dir: [^\n]*\" \"\ndata_dir: ../../../var/lib/pushgrasp   # <prefix>/var/lib/pushgrasp\" text \"\${text}\")
  set(dest \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/pushgrasp/config/pushgrasp.yaml\")
  message(STATUS \"Installing: \${dest}\")
  file(WRITE \"\${dest}\" \"\${text}\")")

add_subdirectory(tests)
