#include "pushgrasp/planning/params.hpp"
#include "param_text.hpp"

#include "pushgrasp/planning/planner.hpp"
#include "pushgrasp/planning/policy.hpp"

#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace pushgrasp::planning {

namespace {
constexpr double kPi = 3.14159265358979323846;
using P = PlannerParams;
using T = ParamType;
constexpr auto S = ParamScope::Search;
constexpr auto M = ParamScope::Model;

ParamSpec real(const char* name, double lo, double hi, bool open, ParamScope scope, double P::*f, const char* help,
               double scale = 1.0) {
  ParamSpec s{name, T::Real, lo, hi, open, scope, help};
  s.real = f;
  s.scale = scale;
  return s;
}
ParamSpec integer(const char* name, double lo, double hi, ParamScope scope, int P::*f, const char* help) {
  ParamSpec s{name, T::Integer, lo, hi, false, scope, help};
  s.integer = f;
  return s;
}
ParamSpec boolean(const char* name, ParamScope scope, bool P::*f, const char* help) {
  ParamSpec s{name, T::Boolean, 0, 1, false, scope, help};
  s.boolean = f;
  return s;
}

std::string num(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

// the value in the unit of the parameter's name (Real, Integer)
double numberOf(const PlannerParams& p, const ParamSpec& s) {
  if (s.real) return p.*s.real / s.scale;
  return p.*s.integer;
}

bool inRange(const ParamSpec& s, double v) {
  return std::isfinite(v) && (s.min_open ? v > s.min : v >= s.min) && v <= s.max;
}

[[noreturn]] void refuse(const ParamSpec& s, const std::string& value) {
  throw std::invalid_argument("planner." + std::string(s.name) + ": expected " + parameterRange(s) + ", got '" +
                              value + "'");
}

// assigns a checked number
void assignNumber(PlannerParams& p, const ParamSpec& s, double v, const std::string& text) {
  if (!inRange(s, v)) refuse(s, text);
  if (s.type == T::Integer) {
    if (v != std::floor(v)) refuse(s, text);
    p.*s.integer = static_cast<int>(v);
  } else {
    p.*s.real = v * s.scale;
  }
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
  if (name == "progress") return ActionRule::Progress;
  if (name == "probability") return ActionRule::Probability;
  throw std::invalid_argument("planner.rule: expected paper | progress | probability, got '" + name + "'");
}

const std::vector<ParamSpec>& plannerParameters() {
  static const std::vector<ParamSpec> table = [] {
    std::vector<ParamSpec> t;
    t.push_back(real("goal_bias", 0, 1, false, S, &P::goal_bias, "p of algorithm 2: the goal is the target with this probability"));
    t.push_back(integer("max_targets", 1, 1e8, S, &P::max_targets, "targets of the RRT before it gives up (section V-C)"));
    t.push_back(real("goal_threshold_m", 0, 1, true, S, &P::goal_threshold_m, "Threshold of algorithm 1: goal reached within this pose distance (m)"));
    t.push_back(real("orientation_weight_m_per_30deg", 0, 10, false, M, &P::orientation_weight,
                     "w of the pose distance, m per 30 deg of geodesic angle", 1.0 / (kPi / 6.0)));
    t.push_back(real("time_limit_s", 0, 60, true, S, &P::time_limit_s, "wall-clock budget of a whole planning call, every stage and mode (s)"));
    t.push_back(boolean("goal_once", S, &P::goal_once, "beyond the paper: extend a node towards the goal at most once"));
    t.push_back(real("eps_m", 0, 10, false, S, &P::eps_m, "eps of algorithm 4: stop extending this close to the target (m)"));
    t.push_back(integer("pushes_per_step", 1, 1e6, S, &P::pushes_per_step, "N of algorithm 4: sampled pushes per step (rule paper)"));
    t.push_back(integer("max_iter", 1, 1000, S, &P::max_iter, "MaxIter of algorithm 4"));
    t.push_back(integer("max_fail", 1, 1000, S, &P::max_fail, "MaxFail of algorithm 4"));
    {
      ParamSpec r{"rule", T::Rule, 0, 2, false, S, "selectAction (algorithm 5): paper | progress | probability"};
      r.rule = &P::rule;
      t.push_back(r);
    }
    t.push_back(integer("unobserved_after", 0, 1e8, S, &P::unobserved_after,
                        "progress/probability: targets without progress before unobserved outcomes count"));
    t.push_back(real("max_edge_risk", 0, 1, false, S, &P::max_edge_risk,
                     "progress/probability: refuse a push with more outcome mass than this off the table"));
    t.push_back(boolean("edge_fall_risk", S, &P::edge_fall_risk,
                        "progress/probability: max_edge_risk counts the share of an outcome's cell beyond the table edge (else an outcome whose footprint reaches over it)"));
    t.push_back(real("rescue_max_edge_risk", 0, 1, false, S, &P::rescue_max_edge_risk,
                     "progress/probability: a dead-end start's rescue never takes a push whose edge risk is above this"));
    t.push_back(real("approach_m", 0, 1, false, M, &P::approach_m, "pusher path checked from this far before the part (m)"));
    t.push_back(real("gripper.finger_length_m", 0, 1, true, M, &P::finger_length_m, "palm to finger tips: how deep a grasped part may lie (m)"));
    t.push_back(real("gripper.opening_m", 0, 1, true, M, &P::gripper_opening_m, "widest thumb-to-finger gap: object thickness limit (m)"));
    t.push_back(integer("mixed.samples", 1, 100000, S, &P::mixed_samples, "mixed: random poses around the start / the goal"));
    t.push_back(real("mixed.radius_m", 0, 1, true, S, &P::mixed_radius_m, "mixed: neighbourhood radius (m)"));
    t.push_back(integer("mixed.targets", 1, 1e8, S, &P::mixed_targets, "mixed: target budget of each neighbourhood RRT"));
    t.push_back(real("mixed.place_step_m", 1e-5, 1, false, S, &P::place_step_m, "grasp mode: grid step of the place search (m)"));
    return t;
  }();
  return table;
}

const ParamSpec* findPlannerParameter(const std::string& name) {
  for (const ParamSpec& s : plannerParameters())
    if (name == s.name) return &s;
  return nullptr;
}

std::string parameterText(const PlannerParams& p, const ParamSpec& s) {
  switch (s.type) {
    case T::Real:
    case T::Integer: return num(numberOf(p, s));
    case T::Boolean: return p.*s.boolean ? "true" : "false";
    case T::Rule: return actionRuleName(p.*s.rule);
  }
  return "";
}

std::string parameterRange(const ParamSpec& s) {
  switch (s.type) {
    case T::Real: return (s.min_open ? "> " + num(s.min) + " and <= " : num(s.min) + "..") + num(s.max);
    case T::Integer: return "an integer " + num(s.min) + ".." + num(s.max);
    case T::Boolean: return "true | false";
    case T::Rule: return "paper | progress | probability";
  }
  return "";
}

std::string plannerParametersHelp() {
  const PlannerParams defaults;
  std::ostringstream o;
  o << "Planner parameters (config/planner.yaml under planner:, --set NAME=VALUE):\n";
  for (const ParamSpec& s : plannerParameters()) {
    char line[512];
    std::snprintf(line, sizeof line, "  %-31s %-9s default %-8s %s; %s\n", s.name,
                  s.type == T::Real ? "real" : s.type == T::Integer ? "integer" : s.type == T::Boolean ? "bool" : "rule",
                  parameterText(defaults, s).c_str(), s.help, parameterRange(s).c_str());
    o << line;
  }
  return o.str();
}

std::string modelParameterDifference(const PlannerParams& a, const PlannerParams& b) {
  for (const ParamSpec& s : plannerParameters())
    if (s.scope == ParamScope::Model && parameterText(a, s) != parameterText(b, s)) return s.name;
  return "";
}

void PlannerParams::set(const std::string& name, const std::string& value) {
  const ParamSpec* s = findPlannerParameter(name);
  if (!s) {
    std::string names;
    for (const ParamSpec& p : plannerParameters()) names += (names.empty() ? "" : ", ") + std::string(p.name);
    throw std::invalid_argument("unknown planner parameter '" + name + "' (known: " + names + ")");
  }
  // on a copy: a refused value leaves these parameters as they were
  PlannerParams next = *this;
  switch (s->type) {
    case T::Real:
    case T::Integer: {
      double v = 0;
      try {
        v = detail::toNumber("planner", s->name, value);  // the one strict reading of a number
      } catch (const std::invalid_argument&) {
        refuse(*s, value);
      }
      assignNumber(next, *s, v, value);
      break;
    }
    case T::Boolean:
      if (value != "true" && value != "false") refuse(*s, value);
      next.*s->boolean = value == "true";
      break;
    case T::Rule:
      try {
        next.*s->rule = parseActionRule(value);
      } catch (const std::invalid_argument&) {
        refuse(*s, value);
      }
      break;
  }
  next.validate();
  *this = next;
}

void PlannerParams::validate() const {
  for (const ParamSpec& s : plannerParameters()) {
    if (s.type != T::Real && s.type != T::Integer) continue;
    const double v = numberOf(*this, s);
    if (!inRange(s, v)) refuse(s, num(v));
  }
}

PlannerParams withRuleName(const PlannerParams& base, const std::string& rule) {
  PlannerParams p = base;
  if (rule.empty()) return p;
  if (rule == "paper") {
    p.rule = ActionRule::Paper;
    p.goal_once = false;
  } else if (rule == "ours") {
    p.rule = base.rule == ActionRule::Paper ? ActionRule::Progress : base.rule;
    p.goal_once = true;
  } else if (rule == "progress" || rule == "probability") {
    p.rule = parseActionRule(rule);
  } else {
    throw std::invalid_argument("rule '" + rule + "': expected paper | ours | progress | probability");
  }
  return p;
}

const std::vector<std::string>& ruleNames() {
  static const std::vector<std::string> names{"paper", "ours", "progress", "probability"};
  return names;
}

PlannerParams paramsForRequest(const PlannerParams& base, const std::string& rule, double time_limit_s,
                               long long max_targets) {
  PlannerParams p = withRuleName(base, rule);
  if (!(time_limit_s == 0)) {  // NaN is not 0: refused by the table
    try {
      assignNumber(p, *findPlannerParameter("time_limit_s"), time_limit_s, num(time_limit_s));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("time_limit: ") + e.what());
    }
  }
  if (max_targets != 0) {
    try {
      assignNumber(p, *findPlannerParameter("max_targets"), static_cast<double>(max_targets), std::to_string(max_targets));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("max_targets: ") + e.what());
    }
  }
  return p;
}

PlannerParams loadPlannerParams(const core::ConfigReader& root) {
  PlannerParams p;
  const core::ConfigReader r = root.child("planner");
  for (const ParamSpec& s : plannerParameters()) {
    // the YAML path: "mixed.samples" is mixed: samples: (readers are re-made, never assigned:
    // assigning a YAML::Node would write into the document)
    std::optional<core::ConfigReader> at(r);
    std::string key = s.name;
    bool present = true;
    for (std::size_t dot; (dot = key.find('.')) != std::string::npos;) {
      const std::string section = key.substr(0, dot);
      if (!at->has(section)) {
        present = false;
        break;
      }
      core::ConfigReader next = at->child(section);
      at.emplace(next);
      key = key.substr(dot + 1);
    }
    if (!present || !at->has(key)) continue;
    const core::ConfigReader& node = *at;
    switch (s.type) {
      case T::Real:
      case T::Integer: {
        const double v = node.number(key);
        try {
          assignNumber(p, s, v, num(v));
        } catch (const std::invalid_argument&) {
          node.fail(key, "expected " + parameterRange(s));
        }
        break;
      }
      case T::Boolean: p.*s.boolean = node.boolean(key); break;
      case T::Rule:
        try {
          p.*s.rule = parseActionRule(node.string(key));
        } catch (const std::invalid_argument&) {
          node.fail(key, "expected paper | progress | probability");
        }
        break;
    }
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
