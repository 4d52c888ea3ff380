#include "pushgrasp/learning/experience.hpp"

#include "pushgrasp/core/grid.hpp"

#include <cmath>
#include <stdexcept>

namespace pushgrasp::learning {
namespace {

bool sameDims(const core::ObjectDims& a, const core::ObjectDims& b) {
  return std::abs(a.x - b.x) <= 1e-6 && std::abs(a.y - b.y) <= 1e-6 && std::abs(a.z - b.z) <= 1e-6;
}

ExperienceResult refuse(ExperienceStatus s, std::string reason) { return {s, std::move(reason)}; }

std::string range(const char* field, int v, int hi) {
  return std::string(field) + ": " + std::to_string(v) + " is outside 0.." + std::to_string(hi);
}

}  // namespace

std::string experienceStatusName(ExperienceStatus s) {
  switch (s) {
    case ExperienceStatus::Learned: return "learned";
    case ExperienceStatus::OtherObject: return "other object";
    case ExperienceStatus::BadIndex: return "bad index";
    case ExperienceStatus::NotPushable: return "not pushable";
    case ExperienceStatus::NoGraspModel: return "no grasp model";
  }
  return "unknown";
}

ExperienceResult applyExperience(PushModel& push, GraspModel* grasp, const Experience& e,
                                 const ExperienceSettings& settings) {
  // the object: the model's dims (any order on the wire)
  const double dx = e.dims.x, dy = e.dims.y, dz = e.dims.z;
  if (!std::isfinite(dx) || !std::isfinite(dy) || !std::isfinite(dz) || !(dx > 0 && dy > 0 && dz > 0))
    return refuse(ExperienceStatus::OtherObject, "dims: not the sides of a box");
  if (!sameDims(core::canonicalDims(dx, dy, dz), push.dims()))
    return refuse(ExperienceStatus::OtherObject, "dims: not the model's object");
  if (e.ori < 0 || e.ori >= core::kNumOrientations) return refuse(ExperienceStatus::BadIndex, range("ori", e.ori, 71));
  if (e.part < 0 || e.part >= push.parts())
    return refuse(ExperienceStatus::BadIndex, range("part", e.part, push.parts() - 1));
  if (e.kind == Experience::Kind::Push) {
    if (e.cell < 0 || e.cell >= core::kGridCells) return refuse(ExperienceStatus::BadIndex, range("cell", e.cell, 8));
    if (e.outcome_ori < 0 || e.outcome_ori >= core::kNumOrientations)
      return refuse(ExperienceStatus::BadIndex, range("outcome_ori", e.outcome_ori, 71));
    if (!push.pushable(e.ori, e.part))
      return refuse(ExperienceStatus::NotPushable, "part " + std::to_string(e.part) +
                                                       " cannot be pushed in orientation " + std::to_string(e.ori));
    push.add(e.ori, e.part, e.cell, e.outcome_ori, settings.push_weight);
    return {};
  }
  if (!grasp) return refuse(ExperienceStatus::NoGraspModel, "a grasp outcome, but the model has no grasp section");
  if (e.roll < 0 || e.roll > 3) return refuse(ExperienceStatus::BadIndex, range("gripper_roll", e.roll, 3));
  grasp->add(e.ori, e.part, e.roll, e.success, settings.grasp_weight);
  return {};
}

void checkModelObject(const PushModel& model, const core::ObjectDims& dims, const std::string& what) {
  if (sameDims(model.dims(), core::canonicalDims(dims.x, dims.y, dims.z))) return;
  const auto& d = model.dims();
  throw std::invalid_argument(what + ": a model of " + core::className(model.objectClass()) + " (" +
                              std::to_string(d.x) + " x " + std::to_string(d.y) + " x " + std::to_string(d.z) +
                              " m), not of the tasks' object (" + std::to_string(dims.x) + " x " +
                              std::to_string(dims.y) + " x " + std::to_string(dims.z) + " m)");
}

}  // namespace pushgrasp::learning
