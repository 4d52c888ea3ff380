# pushgrasp::core — the discretization of the paper (tables I-III, eq. 1-7), config, utilities.
pushgrasp_add_library(core
  SOURCES
    src/orientation.cpp
    src/object.cpp
    src/grid.cpp
    src/transforms.cpp
    src/config.cpp
    src/util.cpp
  PUBLIC_LIBS Eigen3::Eigen yaml-cpp)

pushgrasp_add_test(core_test
  SOURCES
    test/orientation_test.cpp
    test/object_test.cpp
    test/grid_test.cpp
    test/transforms_test.cpp
    test/config_test.cpp
    test/util_test.cpp
  LIBS pushgrasp::core Threads::Threads)
