# Kinematics: URDF chain model, FK, Jacobian, IK (DLS + NLopt), table collision, Cartesian paths.
pushgrasp_add_library(kinematics
  SOURCES src/chain.cpp src/ik.cpp src/collision.cpp src/path.cpp src/robot.cpp
  PUBLIC_LIBS pushgrasp::core Eigen3::Eigen
  PRIVATE_LIBS urdfdom::urdfdom_model NLopt::nlopt)
target_compile_definitions(pushgrasp_kinematics PRIVATE PUSHGRASP_DEFAULT_VENV="${PUSHGRASP_VENV}")

if(BUILD_TESTING)
  pushgrasp_add_test(kinematics_test SOURCES test/kinematics_test.cpp
    LIBS pushgrasp::kinematics)
endif()
