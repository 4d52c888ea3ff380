# The installed package: cmake --install + find_package(pushgrasp) from a project outside the tree.
add_test(NAME install_find_package COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(install_find_package PROPERTIES LABELS integration TIMEOUT 900)
