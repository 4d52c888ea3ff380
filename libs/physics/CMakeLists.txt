# libs/physics: one engine-neutral scene/trial interface, Bullet and ODE backends, push and grasp
# trials, and the runner that fills push/grasp models (sections III-A2, III-A3, V-A); the arm world
# (the robot from its URDF as a Bullet multibody, issue 13).
pushgrasp_add_library(physics
  SOURCES src/settings.cpp src/scene.cpp src/bullet/bullet_scene.cpp src/ode/ode_scene.cpp
          src/trials.cpp src/runner.cpp src/arm_settings.cpp src/arm_world.cpp src/bullet/bullet_arm_world.cpp
          src/ode/ode_common.cpp src/ode/ode_arm_world.cpp
  PUBLIC_LIBS pushgrasp::core pushgrasp::learning Eigen3::Eigen
  PRIVATE_LIBS ${BULLET_LIBRARIES} PkgConfig::ODE Threads::Threads pushgrasp::kinematics urdfdom::urdfdom_model)
# Debian's default Bullet headers and libraries are single precision (FindBullet finds those);
# system includes keep Bullet's own warnings out of -Werror.
target_include_directories(pushgrasp_physics SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})

if(BUILD_TESTING)
  add_subdirectory(test)
endif()
