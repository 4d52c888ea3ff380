# Integration tests: processes over LCM, the CLIs, the end-to-end pipeline.
# Each area keeps its own folder; unit tests live beside their library (libs/<name>/test).
foreach(area IN ITEMS lcm cli reach learn plan exec report system faults fuzz tools cluster install)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
