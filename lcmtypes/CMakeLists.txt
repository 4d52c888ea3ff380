# LCM message types (package pushgrasp). lcm-gen runs into the build tree for C++, Python and
# Java; generated code is never committed.
file(GLOB PUSHGRASP_LCM_TYPES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm)
pushgrasp_lcm_types(pushgrasp_lcmtypes ${PUSHGRASP_LCM_TYPES})
