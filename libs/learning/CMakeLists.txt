# libs/learning: push and grasp transition models (section II-B4, III).
pushgrasp_add_library(learning
  SOURCES src/models.cpp src/kinematic.cpp src/compare.cpp src/experience.cpp
  PUBLIC_LIBS pushgrasp::core)

if(BUILD_TESTING)
  add_subdirectory(test)
endif()
