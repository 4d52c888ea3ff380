pushgrasp_add_test(physics_test
  SOURCES physics_test.cpp
  LIBS pushgrasp::physics)

# the arm world: the iCub (icub-models in the venv) and a gantry arm written by the test
pushgrasp_add_test(arm_world_test
  SOURCES arm_world_test.cpp
  LIBS pushgrasp::physics pushgrasp::kinematics)
