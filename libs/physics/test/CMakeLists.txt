pushgrasp_add_test(physics_test
  SOURCES physics_test.cpp
  LIBS pushgrasp::physics)
