#pragma once
// The robot-driver protocol (issue 13): physics' arm world types <-> lcmtypes arm_command_t,
// arm_state_t, gripper_command_t, gripper_state_t, sim_control_t and object_state_t.
//
// fromMsg validates the structure of what it reads and throws std::invalid_argument naming the
// field and value (a message from the bus is untrusted): sizes, ids, enum values. The VALUES of a
// trajectory (NaN, limits, velocities) are not judged here: the driver refuses such a command with
// a reason in ARM_STATE, so the sender learns why.
//
// The physics types are only declared here: a caller includes pushgrasp/physics/arm_world.hpp and
// links pushgrasp::physics itself (messaging links it privately, so the many targets that use
// messaging for other messages build without physics on their include path).

#include "pushgrasp/arm_command_t.hpp"
#include "pushgrasp/arm_state_t.hpp"
#include "pushgrasp/gripper_command_t.hpp"
#include "pushgrasp/gripper_state_t.hpp"
#include "pushgrasp/object_state_t.hpp"
#include "pushgrasp/sim_control_t.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace pushgrasp::physics {
struct ArmCommand;
struct ArmState;
struct GripperCommand;
struct GripperState;
struct WorldReset;
struct ObjectObservation;
}  // namespace pushgrasp::physics

namespace pushgrasp::messaging {

inline constexpr int kMaxArmJoints = 64;          // joints in a command or state
inline constexpr int kMaxTrajectoryPoints = 100000;
inline constexpr int kMaxContactLinks = 256;

/// utime of a simulated clock reading, µs (rounded).
std::int64_t simUtime(double time_s);

pushgrasp::arm_command_t toMsg(const physics::ArmCommand& c);
/// Throws for command_id <= 0, num_joints / num_points outside 0..kMax*, or array sizes that
/// disagree with them. NaN and out-of-limit values pass (the driver refuses them with a reason).
physics::ArmCommand fromMsg(const pushgrasp::arm_command_t& m);

/// `joint_names` in chain order; `reset_id` of the last reset.
pushgrasp::arm_state_t toMsg(const physics::ArmState& s, const std::string& robot,
                             const std::vector<std::string>& joint_names, std::int64_t reset_id);
/// Throws for sizes out of range or disagreeing, non-finite measurements, an unknown status or
/// refusal, a non-unit quaternion.
physics::ArmState fromMsg(const pushgrasp::arm_state_t& m);

pushgrasp::gripper_command_t toMsg(const physics::GripperCommand& c);
/// Throws for command_id <= 0 or an unknown mode (widths and forces are judged by the driver).
physics::GripperCommand fromMsg(const pushgrasp::gripper_command_t& m);

pushgrasp::gripper_state_t toMsg(const physics::GripperState& s, std::int64_t reset_id);
/// Throws for an unknown status or non-finite values.
physics::GripperState fromMsg(const pushgrasp::gripper_state_t& m);

pushgrasp::sim_control_t toMsg(const physics::WorldReset& r);
/// Throws for control_id <= 0, an unknown command, a bad object (messaging::fromMsg of
/// object_spec_t), a bad pose, joint arrays out of range or not finite, a negative seed.
physics::WorldReset fromMsg(const pushgrasp::sim_control_t& m);

/// The camera's frame as OBJECT_STATE (utime in simulated time, action_index -1).
pushgrasp::object_state_t toMsg(const physics::ObjectObservation& o, std::int64_t task_id);
/// Throws for non-finite values, a non-unit quaternion or a bad discrete pose.
physics::ObjectObservation observationFromMsg(const pushgrasp::object_state_t& m);

}  // namespace pushgrasp::messaging
