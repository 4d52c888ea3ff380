# apps/common: the command-line convention every app shares (global options before or after the
# subcommand, unknown subcommands named, one `error:` line per mistake). Apps only; not installed.
add_library(pushgrasp_app_common STATIC src/cli.cpp)
target_include_directories(pushgrasp_app_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(pushgrasp_app_common PRIVATE ${PUSHGRASP_WARNINGS})
target_link_libraries(pushgrasp_app_common PUBLIC CLI11::CLI11 pushgrasp::core PRIVATE pushgrasp::messaging)
add_library(pushgrasp::app_common ALIAS pushgrasp_app_common)
