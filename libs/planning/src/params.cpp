#include "pushgrasp/planning/params.hpp"
#include "param_text.hpp"

#include "pushgrasp/planning/planner.hpp"
#include "pushgrasp/planning/policy.hpp"

#include <cmath>
#include <stdexcept>

namespace pushgrasp::planning {

namespace {
constexpr double kPi = 3.14159265358979323846;

double toNumber(const std::string& name, const std::string& value) { return detail::toNumber("planner", name, value); }
int toInt(const std::string& name, const std::string& value) { return detail::toInt("planner", name, value); }
void need(bool ok, const std::string& field, double value, const std::string& what) {
  detail::need(ok, "planner", field, value, what);
}
}  // namespace

std::string actionRuleName(ActionRule r) {
  switch (r) {
    case ActionRule::Paper: return "paper";
    case ActionRule::Progress: return "progress";
    case ActionRule::Probability: return "probability";
  }
  return "paper";
}

ActionRule parseActionRule(const std::string& name) {
  if (name == "paper") return ActionRule::Paper;
  if (name == "progress" || name == "ours") return ActionRule::Progress;
  if (name == "probability") return ActionRule::Probability;
  throw std::invalid_argument("planner.rule: expected paper, progress, probability or ours, got '" +
                              name + "'");
}

void PlannerParams::set(const std::string& name, const std::string& value) {
  // on a copy: a refused value leaves these parameters as they were
  PlannerParams next = *this;
  next.assign(name, value);
  next.validate();
  *this = next;
}

void PlannerParams::assign(const std::string& name, const std::string& value) {
  if (name == "goal_bias") goal_bias = toNumber(name, value);
  else if (name == "max_targets") max_targets = toInt(name, value);
  else if (name == "goal_threshold_m") goal_threshold_m = toNumber(name, value);
  else if (name == "orientation_weight_m_per_30deg")
    orientation_weight = toNumber(name, value) / (kPi / 6.0);
  else if (name == "time_limit_s") time_limit_s = toNumber(name, value);
  else if (name == "goal_once") {
    if (value != "true" && value != "false")
      throw std::invalid_argument("planner parameter goal_once: expected true or false, got '" +
                                  value + "'");
    goal_once = value == "true";
  } else if (name == "eps_m") eps_m = toNumber(name, value);
  else if (name == "pushes_per_step") pushes_per_step = toInt(name, value);
  else if (name == "max_iter") max_iter = toInt(name, value);
  else if (name == "max_fail") max_fail = toInt(name, value);
  else if (name == "rule") rule = parseActionRule(value);
  else if (name == "unobserved_after") unobserved_after = toInt(name, value);
  else if (name == "approach_m") approach_m = toNumber(name, value);
  else if (name == "max_edge_risk") max_edge_risk = toNumber(name, value);
  else if (name == "finger_length_m") finger_length_m = toNumber(name, value);
  else if (name == "gripper_opening_m") gripper_opening_m = toNumber(name, value);
  else if (name == "mixed_samples") mixed_samples = toInt(name, value);
  else if (name == "mixed_radius_m") mixed_radius_m = toNumber(name, value);
  else if (name == "mixed_targets") mixed_targets = toInt(name, value);
  else if (name == "place_step_m") place_step_m = toNumber(name, value);
  else
    throw std::invalid_argument("unknown planner parameter '" + name + "'");
}

void PlannerParams::validate() const {
  need(goal_bias >= 0 && goal_bias <= 1, "goal_bias", goal_bias, "expected 0..1");
  need(max_targets >= 1 && max_targets <= 100000000, "max_targets", max_targets, "expected 1..100000000");
  need(goal_threshold_m > 0, "goal_threshold_m", goal_threshold_m, "expected > 0");
  need(orientation_weight >= 0, "orientation_weight_m_per_30deg", orientation_weight * kPi / 6,
       "expected >= 0");
  need(time_limit_s > 0, "time_limit_s", time_limit_s, "expected > 0");
  need(eps_m >= 0, "eps_m", eps_m, "expected >= 0");
  need(pushes_per_step >= 1 && pushes_per_step <= 1000000, "pushes_per_step", pushes_per_step, "expected 1..1000000");
  need(max_iter >= 1, "max_iter", max_iter, "expected >= 1");
  need(max_fail >= 1, "max_fail", max_fail, "expected >= 1");
  need(unobserved_after >= 0, "unobserved_after", unobserved_after, "expected >= 0");
  need(approach_m >= 0, "approach_m", approach_m, "expected >= 0");
  need(max_edge_risk >= 0 && max_edge_risk <= 1, "max_edge_risk", max_edge_risk, "expected 0..1");
  need(finger_length_m > 0, "gripper.finger_length_m", finger_length_m, "expected > 0");
  need(gripper_opening_m > 0, "gripper.opening_m", gripper_opening_m, "expected > 0");
  need(mixed_samples >= 1, "mixed.samples", mixed_samples, "expected >= 1");
  need(mixed_radius_m > 0, "mixed.radius_m", mixed_radius_m, "expected > 0");
  need(mixed_targets >= 1, "mixed.targets", mixed_targets, "expected >= 1");
  need(place_step_m > 0, "place_step_m", place_step_m, "expected > 0");
}

PlannerParams paramsForRequest(const PlannerParams& base, const std::string& rule, double time_limit_s,
                               long long max_targets) {
  PlannerParams p = base;
  if (rule == "ours") {
    p.rule = base.rule == ActionRule::Paper ? ActionRule::Progress : base.rule;
    p.goal_once = true;
  } else if (!rule.empty()) {
    p.rule = parseActionRule(rule);
  }
  if (!(time_limit_s >= 0 && time_limit_s <= 60))
    throw std::invalid_argument("time_limit " + std::to_string(time_limit_s) + " s is outside 0..60");
  if (time_limit_s > 0) p.time_limit_s = time_limit_s;
  if (max_targets < 0 || max_targets > 1000000)
    throw std::invalid_argument("max_targets " + std::to_string(max_targets) + " is outside 0..1000000");
  if (max_targets > 0) p.max_targets = static_cast<int>(max_targets);
  return p;
}

PlannerParams loadPlannerParams(const core::ConfigReader& root) {
  PlannerParams p;
  const core::ConfigReader r = root.child("planner");
  if (r.has("goal_bias")) p.goal_bias = r.number("goal_bias", 0.0, 1.0);
  if (r.has("max_targets")) p.max_targets = r.integer("max_targets", 1, 100000000);
  if (r.has("goal_threshold_m")) p.goal_threshold_m = r.positive("goal_threshold_m");
  if (r.has("orientation_weight_m_per_30deg"))
    p.orientation_weight = r.number("orientation_weight_m_per_30deg", 0.0, 10.0) / (kPi / 6.0);
  if (r.has("time_limit_s")) p.time_limit_s = r.positive("time_limit_s");
  if (r.has("goal_once")) p.goal_once = r.boolean("goal_once");
  if (r.has("eps_m")) p.eps_m = r.number("eps_m", 0.0, 10.0);
  if (r.has("pushes_per_step")) p.pushes_per_step = r.integer("pushes_per_step", 1, 1000000);
  if (r.has("max_iter")) p.max_iter = r.integer("max_iter", 1, 1000);
  if (r.has("max_fail")) p.max_fail = r.integer("max_fail", 1, 1000);
  if (r.has("rule")) {
    try {
      p.rule = parseActionRule(r.string("rule"));
    } catch (const std::invalid_argument&) {
      r.fail("rule", "expected paper, progress or probability");
    }
  }
  if (r.has("unobserved_after"))
    p.unobserved_after = r.integer("unobserved_after", 0, 100000000);
  if (r.has("approach_m")) p.approach_m = r.number("approach_m", 0.0, 1.0);
  if (r.has("max_edge_risk")) p.max_edge_risk = r.number("max_edge_risk", 0.0, 1.0);
  if (r.has("gripper")) {
    const auto g = r.child("gripper");
    if (g.has("finger_length_m")) p.finger_length_m = g.positive("finger_length_m");
    if (g.has("opening_m")) p.gripper_opening_m = g.positive("opening_m");
  }
  if (r.has("mixed")) {
    const auto m = r.child("mixed");
    if (m.has("samples")) p.mixed_samples = m.integer("samples", 1, 100000);
    if (m.has("radius_m")) p.mixed_radius_m = m.positive("radius_m");
    if (m.has("targets")) p.mixed_targets = m.integer("targets", 1, 100000000);
    if (m.has("place_step_m")) p.place_step_m = m.positive("place_step_m");
  }
  (void)loadObstacles(r);  // validated here too, so the whole section is checked in one place
  r.checkAllRead();        // a key no loader read is refused with its path
  p.validate();
  (void)loadPolicyParams(root);  // planner.yaml's policy: section, read and checked with the file
  return p;
}

PlannerParams loadPlannerParams(const std::filesystem::path& file) {
  const core::ConfigReader root = core::ConfigReader::load(file);
  PlannerParams p = loadPlannerParams(root);
  root.checkAllRead();
  return p;
}

}  // namespace pushgrasp::planning
