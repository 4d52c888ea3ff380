pushgrasp_add_test(learning_test
  SOURCES models_test.cpp experience_test.cpp
  LIBS pushgrasp::learning)
