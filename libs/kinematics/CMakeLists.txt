# Kinematics: URDF chain model, FK, Jacobian, IK (DLS + NLopt), collision geometry from the URDF
# (primitives, meshes via assimp), table and self-collision, Cartesian paths.
pushgrasp_add_library(kinematics
  SOURCES src/chain.cpp src/geometry.cpp src/ik.cpp src/collision.cpp src/path.cpp src/robot.cpp
  PUBLIC_LIBS pushgrasp::core Eigen3::Eigen
  PRIVATE_LIBS urdfdom::urdfdom_model NLopt::nlopt assimp::assimp PkgConfig::TINYXML)

if(BUILD_TESTING)
  pushgrasp_add_test(kinematics_test SOURCES test/kinematics_test.cpp
    LIBS pushgrasp::kinematics)
  pushgrasp_add_test(geometry_test SOURCES test/geometry_test.cpp
    LIBS pushgrasp::kinematics)
endif()

# Under ASan, Eigen switches to its handmade aligned allocator (Memory.h checks
# __SANITIZE_ADDRESS__) while Debian's orocos-KDL (the bench-ik baseline) was built with glibc's
# aligned malloc; template instantiations are shared across the executable, so a VectorXd allocated
# inside KDL would be freed by the other allocator. glibc's and ASan's malloc are both 16-byte
# aligned on x86-64: keep Eigen on malloc in sanitizer builds too.
if(PUSHGRASP_SANITIZE)
  target_compile_definitions(pushgrasp_kinematics PUBLIC EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
