#pragma once
// Planner parameters (section V-C defaults), declared once in a table (after OMPL's
// declareParam: name, type, range, default, help) that planner.yaml loading, `--set`, plan
// requests, validation and `--help` all read. A parameter's name is its YAML path below
// `planner:` ("mixed.samples" is `planner: mixed: samples:`), and `--set mixed.samples=12`
// sets the same thing.

#include "pushgrasp/core/config.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace pushgrasp::planning {

/// How selectAction (algorithm 5) picks among candidate pushes.
enum class ActionRule {
  Paper = 0,        // the paper: N sampled pushes, each with a sampled outcome; keep the closest
  Progress = 1,     // ours: every observed outcome of every map-pushable part, scored by its
                    // expected progress p * (bestDist - d); no sampling
  Probability = 2,  // ours: the same candidates, scored by the outcome's probability p
};
/// "paper", "progress", "probability". parseActionRule takes exactly these three (see
/// withRuleName for the request names, "ours" among them) and throws std::invalid_argument.
std::string actionRuleName(ActionRule r);
ActionRule parseActionRule(const std::string& name);

struct PlannerParams {
  // RRT (algorithms 1-3)
  double goal_bias = 0.1;            // p of algorithm 2
  int max_targets = 1000;            // fail after this many targets (section V-C)
  double goal_threshold_m = 0.03;    // Threshold of algorithm 1, pose distance
  double orientation_weight = 0.03 / (3.14159265358979323846 / 6.0);  // m per rad (3 cm / 30 deg)
  double time_limit_s = 1.0;         // wall-clock budget of one planning call, every stage included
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
  bool edge_fall_risk = false;       // ours: what of an outcome counts off the table for
                                     // max_edge_risk: false, the whole outcome when its footprint
                                     // reaches over an edge; true, the share of its cell (the
                                     // executed centre anywhere in it) beyond the edges, where
                                     // the box falls
  double rescue_max_edge_risk = 1;   // ours: a dead-end start's rescue never takes a push whose
                                     // edge risk is above this (1: any push)
  // grasp (algorithm 6)
  double finger_length_m = 0.06;     // palm to finger tip
  double gripper_opening_m = 0.07;   // widest thumb-to-finger gap
  // mixed (section IV-A3)
  int mixed_samples = 12;            // random poses around start / goal
  double mixed_radius_m = 0.06;      // neighbourhood radius
  int mixed_targets = 300;           // target budget of each neighbourhood RRT
  double place_step_m = 0.01;        // grid step of the place-pose search in grasp mode

  /// Sets one parameter by its table name ("goal_bias", "mixed.samples", "rule", ...) from
  /// text. Throws std::invalid_argument for an unknown name or a value out of the table's
  /// range, and then leaves every parameter as it was.
  void set(const std::string& name, const std::string& value);
  /// Throws std::invalid_argument naming the field when a value is outside the table's range.
  void validate() const;
};

enum class ParamType { Real, Integer, Boolean, Rule };
/// Model parameters shape tables a Planner builds once (orientation distances, grippability,
/// the pusher path): they are fixed per Planner. Search parameters may differ per solve().
enum class ParamScope { Search, Model };

/// One row of the parameter table.
struct ParamSpec {
  const char* name;    // YAML path below `planner:` and `--set` name
  ParamType type;
  double min, max;     // range in the unit of `name` (Real, Integer)
  bool min_open;       // true: value > min (else >= min)
  ParamScope scope;
  const char* help;
  // where the value lives; the value in PlannerParams is `scale` times the value in `name`'s unit
  double PlannerParams::*real = nullptr;
  int PlannerParams::*integer = nullptr;
  bool PlannerParams::*boolean = nullptr;
  ActionRule PlannerParams::*rule = nullptr;
  double scale = 1.0;
};

/// The table, in the order of config/planner.yaml.
const std::vector<ParamSpec>& plannerParameters();
/// The row of `name`, or nullptr.
const ParamSpec* findPlannerParameter(const std::string& name);
/// A parameter's value as text in its own unit ("0.1", "300", "true", "paper").
std::string parameterText(const PlannerParams& p, const ParamSpec& spec);
/// Its range as text ("0..1", "> 0 ..1", "paper | progress | probability").
std::string parameterRange(const ParamSpec& spec);
/// The table for --help: one line per parameter with type, range, default and help.
std::string plannerParametersHelp();
/// The name of the first model parameter in which a and b differ ("" when none).
std::string modelParameterDifference(const PlannerParams& a, const PlannerParams& b);

/// The one reading of a rule name (requests, CLIs, benches): "" keeps `base`; "paper" is the
/// published algorithm (rule paper, goal_once off); "ours" is the base rule when it is not the
/// paper's (else progress) with goal_once on; "progress" and "probability" set that rule.
/// Throws std::invalid_argument naming the accepted names.
PlannerParams withRuleName(const PlannerParams& base, const std::string& rule);
/// The rule names withRuleName accepts.
const std::vector<std::string>& ruleNames();

/// The parameters of one plan request (plan_request_t): the rule by withRuleName;
/// `time_limit_s` / `max_targets` > 0 replace the base values, through the table's ranges
/// (0 keeps the base value). Throws std::invalid_argument naming the field.
PlannerParams paramsForRequest(const PlannerParams& base, const std::string& rule, double time_limit_s,
                               long long max_targets);

/// Reads the `planner:` section of config/planner.yaml (every key optional, defaults above).
/// Throws std::invalid_argument naming the file and key.
PlannerParams loadPlannerParams(const core::ConfigReader& file_root);
PlannerParams loadPlannerParams(const std::filesystem::path& file);

}  // namespace pushgrasp::planning
