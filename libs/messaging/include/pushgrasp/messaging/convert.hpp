#pragma once
// Library types <-> LCM types. Conversions from messages validate what they read and throw
// std::invalid_argument naming the field and value (a message from the bus is untrusted input).

#include "pushgrasp/core/config.hpp"
#include "pushgrasp/core/grid.hpp"
#include "pushgrasp/learning/experience.hpp"
#include "pushgrasp/learning/models.hpp"
#include "pushgrasp/planning/plan.hpp"
#include "pushgrasp/planning/policy.hpp"
#include "pushgrasp/planning/service.hpp"
#include "pushgrasp/reachability/reach_map.hpp"

#include "pushgrasp/action_outcome_t.hpp"
#include "pushgrasp/object_pose_t.hpp"
#include "pushgrasp/object_spec_t.hpp"
#include "pushgrasp/plan_request_t.hpp"
#include "pushgrasp/plan_t.hpp"
#include "pushgrasp/policy_t.hpp"
#include "pushgrasp/reach_map_t.hpp"
#include "pushgrasp/transition_model_t.hpp"

#include <cstdint>
#include <optional>

namespace pushgrasp::messaging {

/// Microseconds since the epoch, now.
std::int64_t nowUtime();

pushgrasp::object_pose_t toMsg(const core::ObjectPose& p);
/// Throws for a non-finite position or an orientation outside 0..71.
core::ObjectPose fromMsg(const pushgrasp::object_pose_t& m);

pushgrasp::object_spec_t toMsg(const core::ObjectSpec& s);
/// Throws for non-finite or non-positive dims, mass or friction. The class follows from dims.
core::ObjectSpec fromMsg(const pushgrasp::object_spec_t& m);

pushgrasp::reach_map_t toMsg(const reachability::ReachMap& map);
/// Throws for inconsistent sizes (grid dims, bit array lengths) or absurd dims.
reachability::ReachMap fromMsg(const pushgrasp::reach_map_t& m);

/// Either model may be absent.
pushgrasp::transition_model_t toMsg(const learning::PushModel* push, const learning::GraspModel* grasp);
struct Models {
  std::optional<learning::PushModel> push;
  std::optional<learning::GraspModel> grasp;
};
/// Throws for unknown class, dims that do not match the class, indices out of range, negative counts.
Models fromMsg(const pushgrasp::transition_model_t& m);

/// An executed outcome as the learner takes it. Throws for a kind other than 0 (push) / 1 (grasp);
/// indices and dims are checked against the model by learning::applyExperience.
learning::Experience fromMsg(const pushgrasp::action_outcome_t& m);

pushgrasp::plan_t toMsg(const planning::Plan& plan);
/// Throws for a status or action kind outside the enums, indices out of range, a tree whose
/// parents point nowhere.
planning::Plan fromMsg(const pushgrasp::plan_t& m);

/// Throws std::invalid_argument when two states' grasps of one (face, part, roll) are placed at
/// different states (the message keeps one place per grasp).
pushgrasp::policy_t toMsg(const planning::Policy& policy);
/// Throws for inconsistent sizes, values that are not probabilities, unknown action codes or
/// mode, and places out of range (planning::Policy::validate).
planning::Policy fromMsg(const pushgrasp::policy_t& m);
/// A plan request in domain types. Throws for a bad object, pose or mode, num_obstacles
/// outside 0..1000 or unlike the array, num_refused outside 0..216 or unlike its arrays, a
/// refused kind other than 0 (push) or 1 (grasp) or a refused part outside 0..53 (the object's
/// own part count is checked by the planner); the rule, time limit, budget and obstacle fields are
/// checked by PlanningService::plan, which every planner answers through.
planning::PlanRequest fromMsg(const pushgrasp::plan_request_t& m);

}  // namespace pushgrasp::messaging
