#pragma once
// Learning from executed outcomes (section III-B): one outcome of a push or a grasp the robot
// made is added to the model's row with a weight. How much experience weighs against the
// simulated trials is the learner's setting (config/learner.yaml `learner.experience`): the
// simulated rows hold about 40 push trials and 10 grasp trials each, so an outcome that counts
// as one trial barely moves a row. The same code serves `pushgrasp-learn serve`, `pushgrasp-learn
// experience` and `pushgrasp-exec bench-learning`.

#include "pushgrasp/core/object.hpp"
#include "pushgrasp/learning/models.hpp"

#include <string>

namespace pushgrasp::learning {

/// Pseudo-trials one executed outcome adds to its row.
struct ExperienceSettings {
  double push_weight = 1;   // per executed push outcome (a push row: 9 x 72 outcomes)
  double grasp_weight = 1;  // per executed grasp (a Beta row per orientation, part and roll)
};

/// One executed outcome in plain form (what PUSHGRASP_ACTION_OUTCOME carries).
struct Experience {
  enum class Kind { Push = 0, Grasp = 1 };
  Kind kind = Kind::Push;
  core::ObjectDims dims;  // object sides, any order (compared as canonical dims)
  int ori = 0;            // orientation 0..71 before the action
  int part = 0;
  int cell = 4;           // push: local grid cell 0..8 the object ended in
  int outcome_ori = 0;    // push: resulting orientation in the canonical frame of `ori`
  int roll = 0;           // grasp: gripper roll 0..3
  bool success = false;   // grasp: lifted without slipping or turning
};

enum class ExperienceStatus {
  Learned = 0,
  OtherObject,   // dims of another object than the model's
  BadIndex,      // orientation, part, cell, outcome orientation or roll out of range
  NotPushable,   // a push on a part that cannot be pushed in that orientation
  NoGraspModel,  // a grasp outcome for a push-only model
};
std::string experienceStatusName(ExperienceStatus s);

struct ExperienceResult {
  ExperienceStatus status = ExperienceStatus::Learned;
  std::string reason;  // empty when learned; names the field and value otherwise
  bool learned() const { return status == ExperienceStatus::Learned; }
};

/// Checks the outcome against the models and adds it with the settings' weight; a refused
/// outcome leaves both models unchanged. `grasp` may be null (push-only model).
ExperienceResult applyExperience(PushModel& push, GraspModel* grasp, const Experience& e,
                                 const ExperienceSettings& settings);

/// What a learner did with the outcomes it was given.
struct ExperienceCounts {
  long learned = 0, refused = 0;
  void add(const ExperienceResult& r) { (r.learned() ? learned : refused) += 1; }
};

/// Throws std::invalid_argument (naming `what`) when the model is not of the object `dims`
/// (a prior of another class or size than the tasks' object).
void checkModelObject(const PushModel& model, const core::ObjectDims& dims, const std::string& what);

}  // namespace pushgrasp::learning
