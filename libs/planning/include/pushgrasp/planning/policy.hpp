#pragma once
// The optimal policy (beyond the paper): the table as a Markov decision process solved by value
// iteration. States are object poses on a lattice of `cell_m` (x, y) times the 72 orientations of
// table II, plus one absorbing "off the table" state; actions are the pushes the map allows,
// with the learned push model's outcome distribution (section II-B4) spread bilinearly over the
// lattice points around each outcome pose, and grasp-and-place (section IV-A2) to every pose the
// map allows, with the grasp model's success probability. The goal region (pose distance within
// the RRT's goal threshold) is absorbing success. The value of a state is the largest
// probability, under the model, of ever reaching the goal region from it: the limit every plan's
// success probability is measured against; the greedy action of every state is a policy an
// executor follows without replanning.
//
// Modelling decisions (and why), also in libs/planning/README.md:
// - An outcome whose footprint leaves the table top (or overlaps an obstacle) is the off-table
//   state: the learned model does not know the edge, the RRT's state check and max_edge_risk
//   count such outcomes as lost too.
// - Unobserved outcomes: `renormalise` (default) uses the observed outcomes of a row with their
//   observed frequencies, as the RRT's rules `progress` / `probability` score their candidates
//   (observed outcomes only); `loss` gives each observed outcome its posterior mean and counts
//   the prior mass of the unobserved ones as lost (how a plan's success probability counts it).
//   A row without observations gives no push (as for the RRT).
// - Grasps: only those the trials saw succeed at least once, with the posterior mean success
//   probability (the mixed planner of our rules); a failed grasp is lost (no model says where a
//   dropped object lands); the carry keeps the face, so a place is any lattice pose of the same
//   face family where the same grasp (part, roll) is graspable; placing is certain (as the
//   planners take it).

#include "pushgrasp/core/config.hpp"
#include "pushgrasp/core/grid.hpp"
#include "pushgrasp/planning/plan.hpp"
#include "pushgrasp/planning/planner.hpp"

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace pushgrasp::planning {

/// How the prior mass of never-observed push outcomes is treated (see above).
enum class UnobservedOutcomes { Renormalise = 0, Loss = 1 };
/// "renormalise", "loss". parseUnobserved throws std::invalid_argument.
std::string unobservedName(UnobservedOutcomes u);
UnobservedOutcomes parseUnobserved(const std::string& name);

struct PolicyParams {
  double cell_m = 0.01;          // lattice step along x and y, m (points at i * cell_m)
  double tolerance = 1e-7;       // value iteration stops when a sweep changes no value by more
  int max_iterations = 20000;    // ... or after this many sweeps (then not converged)
  UnobservedOutcomes unobserved = UnobservedOutcomes::Renormalise;
  int threads = 0;               // worker threads, 0: the hardware's (results do not depend on it)

  /// Sets one parameter by its YAML name (cell_m, tolerance, max_iterations, unobserved,
  /// threads). Throws std::invalid_argument for an unknown name or a bad value and then leaves
  /// every parameter as it was.
  void set(const std::string& name, const std::string& value);
  /// Throws std::invalid_argument naming the field: cell_m outside 0.002..0.1 m, tolerance
  /// outside 1e-12..0.1, max_iterations outside 1..10^6, threads outside 0..256.
  void validate() const;
};

/// Reads the `policy:` section of config/planner.yaml (every key optional, defaults above).
PolicyParams loadPolicyParams(const core::ConfigReader& file_root);

/// What the policy does in one state.
enum class PolicyActionKind : std::uint8_t { None = 0, Push = 1, GraspPlace = 2 };
struct PolicyAction {
  PolicyActionKind kind = PolicyActionKind::None;
  std::int16_t part = -1;  // object part pushed / grasped (thumb there)
  std::int8_t roll = -1;   // grasp: index into core::admissibleGripperOrientations; push: -1
                           // (the roll is the first the map allows at the executed pose)
  std::int32_t place = -1; // grasp: lattice state the object is placed at
};

/// The solved MDP for one goal: lattice, values and the greedy action of every state.
/// State index = (ori * ny + j) * nx + i for the lattice point (i * cell_m, j * cell_m).
struct Policy {
  core::ObjectPose goal;
  PlanMode mode = PlanMode::Mixed;
  double cell_m = 0.01;
  int nx = 0, ny = 0;                 // lattice points along x and y (table edges included)
  double table_x_m = 0.3, table_y_m = 0.3;  // table top extent: a centre outside is off the table
  double goal_threshold_m = 0.03;     // the goal region: pose distance <= this
  double orientation_weight = core::kDefaultOrientationWeight;  // m per rad
  double tolerance = 1e-7;
  UnobservedOutcomes unobserved = UnobservedOutcomes::Renormalise;
  int parts = 0;                      // object parts of the models it was solved with
  std::string object_class;           // their table I class ("SSL", ...)
  std::string map_name, model_name;   // where the map and models came from (set by the caller)
  std::vector<float> value;           // per state: max probability of reaching the goal region
  std::vector<PolicyAction> action;   // per state: the greedy action (None where value is 0)
  // statistics of the solve
  int iterations = 0;
  bool converged = false;
  double residual = 0;                // largest value change of the last sweep
  double time_ms = 0;
  std::int64_t state_actions = 0;     // (state, action) pairs of the MDP
  int threads = 1;

  int states() const { return nx * ny * 72; }  // lattice states (the off-table state aside)
  int index(int i, int j, int ori) const { return (ori * ny + j) * nx + i; }
  /// The pose of a lattice state.
  core::ObjectPose pose(int state) const;
  /// The lattice state nearest to a pose, -1 when its centre is off the table (or not finite,
  /// or the orientation is not 0..71).
  int nearest(const core::ObjectPose& p) const;
  /// Value at the nearest lattice state (0 off the table).
  double valueAt(const core::ObjectPose& p) const;
  /// Throws std::invalid_argument when sizes or fields are inconsistent (a loaded file).
  void validate() const;
};

/// Progress of value iteration: (iteration, residual). Called once per sweep.
using PolicyProgress = std::function<void(int, double)>;

/// Builds the MDP of `planner`'s problem for `goal` in `mode` (push, grasp or mixed) and solves
/// it by value iteration (Jacobi sweeps split over threads; the result does not depend on the
/// thread count). Throws std::invalid_argument for a goal that is not a valid state (off the
/// table, not finite, inside an obstacle), a grasp or mixed mode without a grasp model, or bad
/// parameters.
Policy solvePolicy(const Planner& planner, const core::ObjectPose& goal, PlanMode mode,
                   const PolicyParams& params, const PolicyProgress& progress = {});

/// The action the policy takes at an observed pose (its nearest lattice state), as a plan
/// action executed from `at`: a push (roll: the first the map allows at `at`, else at the lattice
/// pose; expected: the most likely outcome) or a grasp followed by its place. When the nearest
/// state's action cannot be taken at `at` or its value is 0, the action of another corner of the
/// lattice square around `at` (same orientation, highest value first). Empty when none of them
/// has one (value 0, off the table) or the goal region is reached.
std::vector<PlanAction> policyActions(const Planner& planner, const Policy& policy, const core::ObjectPose& at);

/// The greedy plan from `start`: the policy's actions followed through their most likely
/// outcome, at most `max_actions` actions or until the goal region. Status Solved when its last
/// expected pose is in the goal region, Approximate when it ends closer, else Failed; its
/// success_probability is the product along this one path when it is solved, else 0 (the
/// optimum, which counts every way, is `policy.valueAt(start)`).
Plan greedyPlan(const Planner& planner, const Policy& policy, const core::ObjectPose& start, int max_actions = 40);

}  // namespace pushgrasp::planning
