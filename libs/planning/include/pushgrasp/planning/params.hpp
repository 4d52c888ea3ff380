#pragma once
// Planner parameters (section V-C defaults) read from config/planner.yaml, settable by name.

#include "pushgrasp/core/config.hpp"

#include <filesystem>
#include <string>

namespace pushgrasp::planning {

/// How selectAction (algorithm 5) picks among candidate pushes.
enum class ActionRule {
  Paper = 0,        // the paper: N sampled pushes, each with a sampled outcome; keep the closest
  Progress = 1,     // ours: every observed outcome of every map-pushable part, scored by its
                    // expected progress p * (bestDist - d); no sampling
  Probability = 2,  // ours: the same candidates, scored by the outcome's probability p
};
/// "paper", "progress", "probability". parseActionRule throws std::invalid_argument.
std::string actionRuleName(ActionRule r);
ActionRule parseActionRule(const std::string& name);

struct PlannerParams {
  // RRT (algorithms 1-3)
  double goal_bias = 0.1;            // p of algorithm 2
  int max_targets = 1000;            // fail after this many targets (section V-C)
  double goal_threshold_m = 0.03;    // Threshold of algorithm 1, pose distance
  double orientation_weight = 0.03 / (3.14159265358979323846 / 6.0);  // m per rad (3 cm / 30 deg)
  double time_limit_s = 1.0;         // wall-clock budget of one RRT
  bool goal_once = false;            // beyond the paper: extend each node towards the goal at
                                     // most once (Nearest skips nodes already tried)
  // local push planner (algorithm 4) and selectAction (algorithm 5)
  double eps_m = 0.001;              // eps: stop extending when this close to the target (the
                                     // paper's "eps = 0.1" read in cm, like its threshold)
  int pushes_per_step = 300;         // N
  int max_iter = 3;                  // MaxIter
  int max_fail = 3;                  // MaxFail
  ActionRule rule = ActionRule::Paper;
  int unobserved_after = 150;        // ours (progress, probability): after this many targets
                                     // without getting closer to the goal, an extension towards
                                     // the goal may also use outcomes never observed (their
                                     // prior mass) where no observed one gets closer
  double approach_m = 0.03;          // pusher path checked from this far before the part
  double max_edge_risk = 0.05;       // ours: a push is not taken when its observed outcomes put
                                     // more than this probability mass off the table top
  // grasp (algorithm 6)
  double finger_length_m = 0.06;     // palm to finger tip
  double gripper_opening_m = 0.07;   // widest thumb-to-finger gap
  // mixed (section IV-A3)
  int mixed_samples = 12;            // random poses around start / goal
  double mixed_radius_m = 0.06;      // neighbourhood radius
  int mixed_targets = 300;           // target budget of each neighbourhood RRT
  double place_step_m = 0.01;        // grid step of the place-pose search in grasp mode

  /// Sets one parameter by its YAML name ("goal_bias", "pushes_per_step", "rule", ...).
  /// Throws std::invalid_argument for an unknown name or a value out of range, and then leaves
  /// every parameter as it was.
  void set(const std::string& name, const std::string& value);
  /// Throws std::invalid_argument naming the field when a value is out of range.
  void validate() const;

 private:
  void assign(const std::string& name, const std::string& value);  // set() without the checks
};

/// The parameters of one plan request (plan_request_t): `rule` "" keeps the base rule, "ours" is
/// the base rule when it is not the paper's (else progress) with goal_once on, any other name
/// is parsed; `time_limit_s` / `max_targets` > 0 replace the base values. Throws
/// std::invalid_argument for an unknown rule, a time limit outside 0..60 s (or NaN) or
/// max_targets outside 0..10^6.
PlannerParams paramsForRequest(const PlannerParams& base, const std::string& rule, double time_limit_s,
                               long long max_targets);

/// Reads the `planner:` section of config/planner.yaml (every key optional, defaults above).
PlannerParams loadPlannerParams(const core::ConfigReader& file_root);
PlannerParams loadPlannerParams(const std::filesystem::path& file);

}  // namespace pushgrasp::planning
