#pragma once
// LCM channel names (ARCHITECTURE.md data flow).

namespace pushgrasp::messaging {

inline constexpr const char* kChannelReachMap = "PUSHGRASP_REACH_MAP";
inline constexpr const char* kChannelModel = "PUSHGRASP_MODEL";
inline constexpr const char* kChannelActionOutcome = "PUSHGRASP_ACTION_OUTCOME";
inline constexpr const char* kChannelTask = "PUSHGRASP_TASK";
inline constexpr const char* kChannelPlanRequest = "PUSHGRASP_PLAN_REQUEST";
inline constexpr const char* kChannelPlan = "PUSHGRASP_PLAN";
inline constexpr const char* kChannelPolicy = "PUSHGRASP_POLICY";
inline constexpr const char* kChannelExecStatus = "PUSHGRASP_EXEC_STATUS";
inline constexpr const char* kChannelJointTrajectory = "PUSHGRASP_JOINT_TRAJECTORY";
inline constexpr const char* kChannelObjectState = "PUSHGRASP_OBJECT_STATE";
inline constexpr const char* kChannelHeartbeat = "PUSHGRASP_HEARTBEAT";
// the robot-driver protocol (pushgrasp-sim, or a bridge to a real robot)
inline constexpr const char* kChannelArmCommand = "PUSHGRASP_ARM_COMMAND";
inline constexpr const char* kChannelArmState = "PUSHGRASP_ARM_STATE";
inline constexpr const char* kChannelGripperCommand = "PUSHGRASP_GRIPPER_COMMAND";
inline constexpr const char* kChannelGripperState = "PUSHGRASP_GRIPPER_STATE";
inline constexpr const char* kChannelSimControl = "PUSHGRASP_SIM_CONTROL";

/// The project's default LCM URL: multicast that never leaves this host.
inline constexpr const char* kDefaultLcmUrl = "udpm://239.255.76.67:7667?ttl=0";

}  // namespace pushgrasp::messaging
