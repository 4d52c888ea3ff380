# pushgrasp-reach: build / merge / info / robot / fk / ik / bench-ik / bench-build / verify.
set(reach_libs pushgrasp::app_common pushgrasp::reachability pushgrasp::kinematics pushgrasp::core CLI11::CLI11
    nlohmann_json::nlohmann_json)
pushgrasp_add_app(reach SOURCES main.cpp map_io.cpp bench.cpp robot_info.cpp LIBS ${reach_libs})
# .pgmap files through libs/messaging when it is part of the build, else map_io.cpp's format
if(TARGET pushgrasp::messaging)
  target_compile_definitions(pushgrasp-reach PRIVATE PUSHGRASP_HAVE_MESSAGING=1)
  target_link_libraries(pushgrasp-reach PRIVATE pushgrasp::messaging)
else()
  target_compile_definitions(pushgrasp-reach PRIVATE PUSHGRASP_HAVE_MESSAGING=0)
endif()
# the bench-ik baseline: orocos-KDL (Debian liborocos-kdl-dev)
if(orocos_kdl_FOUND)
  target_compile_definitions(pushgrasp-reach PRIVATE PUSHGRASP_HAVE_KDL=1)
  target_include_directories(pushgrasp-reach SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(pushgrasp-reach PRIVATE ${orocos_kdl_LIBRARIES})
else()
  target_compile_definitions(pushgrasp-reach PRIVATE PUSHGRASP_HAVE_KDL=0)
endif()
