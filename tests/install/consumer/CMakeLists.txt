# A project outside pushgrasp that uses its installed package (tests/install).
cmake_minimum_required(VERSION 3.25)
project(pushgrasp_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(pushgrasp 0.1 REQUIRED)
add_executable(case1 main.cpp)
target_link_libraries(case1 PRIVATE pushgrasp::planning pushgrasp::messaging)
target_compile_definitions(case1 PRIVATE CONSUMER_CONFIG_FILE="${pushgrasp_CONFIG_FILE}")
