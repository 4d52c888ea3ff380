#pragma once
// Push planning with an RRT (algorithms 1-5), grasp planning (algorithm 6), carry and place,
// and the mixed push-grasp planner (section IV-A3).
//
// A Planner is built once per problem (object, models, map, table, obstacles); it precomputes
// the gripper poses of every (orientation, part, roll) and keeps its search buffers, so repeated
// solve() calls do not allocate in the inner loop. One Planner per thread.

#include "pushgrasp/core/config.hpp"
#include "pushgrasp/core/grid.hpp"
#include "pushgrasp/learning/models.hpp"
#include "pushgrasp/planning/params.hpp"
#include "pushgrasp/planning/plan.hpp"
#include "pushgrasp/planning/termination.hpp"
#include "pushgrasp/reachability/reach_map.hpp"

#include <Eigen/Core>

#include <array>
#include <chrono>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <vector>

namespace pushgrasp::planning {

/// A box standing on the table (lcmtypes/obstacle_t).
struct Obstacle {
  Eigen::Vector2d center_W = Eigen::Vector2d::Zero();  // m, footprint centre in W
  Eigen::Vector2d half_size = Eigen::Vector2d::Zero(); // m, along the obstacle's own x, y
  double yaw = 0;                                      // rad about W z
  double height_m = 0.1;                               // m above the table top
};

/// Reads `obstacles:` (a list of {center_m: [x, y], half_size_m: [hx, hy], yaw_deg, height_m})
/// under the given node; an absent key gives none. Throws std::invalid_argument.
std::vector<Obstacle> loadObstacles(const core::ConfigReader& node);

/// Everything a planning call needs. The pointers must outlive the Planner.
struct Problem {
  core::TableConfig table;
  std::vector<Obstacle> obstacles;
  const learning::PushModel* push_model = nullptr;   // required
  const learning::GraspModel* grasp_model = nullptr; // required for grasp and mixed modes
  const reachability::ReachMap* map = nullptr;       // required
};

/// A chosen grasp (algorithm 6).
struct GraspChoice {
  int part = 0;
  int roll = 0;        // index into admissibleGripperOrientations(Grasp, facet)
  int g = 0;           // table III row
  int world_ori = 0;   // eq. (4)
  Eigen::Vector3d position_W = Eigen::Vector3d::Zero();  // thumb point
  double probability = 0;
  bool observed = true;  // the grasp trials saw it succeed at least once
};

/// Why a state is not a valid object pose (the validity check, as an enum).
enum class StateCheck {
  Valid = 0,
  BadOrientation = 1,  // not 0..71
  NotFinite = 2,       // x or y NaN or infinite
  OffTable = 3,        // the footprint leaves the table top
  InObstacle = 4,      // the footprint overlaps an obstacle
};

/// How the local push planner (algorithm 4) picks each step (algorithm 5), one per rule:
/// Sampled (the paper: N random pushes with sampled outcomes, the closest kept), Scored (ours:
/// every observed outcome of every pushable part, scored by the rule), ScoredGraspPlace (the
/// mixed RRT: Scored, then a grasp, carry and place competing with the push it found).
enum class ActionSelector { Sampled = 0, Scored = 1, ScoredGraspPlace = 2 };
/// The selector of a rule: paper -> Sampled, progress / probability -> Scored.
ActionSelector actionSelector(ActionRule rule);
/// The grasp-and-place decorator: Scored -> ScoredGraspPlace; the paper's selector is kept.
ActionSelector withGraspPlace(ActionSelector base);

class Planner {
 public:
  /// Throws std::invalid_argument when the models or map are missing or the models' dims
  /// differ, or the parameters are out of range. The parameters are fixed from here on: the
  /// tables built from them (orientation distances, grippability) never go stale.
  Planner(Problem problem, PlannerParams params);

  const PlannerParams& params() const { return params_; }
  const Problem& problem() const { return problem_; }

  /// Plans from start to goal in the given mode with its own RNG seeded by `seed` (same seed,
  /// same plan). Invalid start / goal give InvalidStart / InvalidGoal; no path gives Failed or
  /// Approximate with a reason. Grasp and mixed need a grasp model (else invalid_argument).
  /// The whole call, every sub-search included, stops at `time_limit_s` or when `stop` says so.
  /// The planner is immutable: solve() keeps its search data per call, so one planner may serve
  /// several threads at once.
  Plan solve(const core::ObjectPose& start, const core::ObjectPose& goal, PlanMode mode,
             std::uint64_t seed, const Termination& stop = {}) const;
  /// The same with other search parameters (rule, budgets, time limit, ...: every parameter
  /// whose table entry is not `model`). Throws std::invalid_argument when `search` is out of
  /// range or differs from the planner's in a model parameter (orientation weight, gripper,
  /// approach): those need a planner of their own.
  Plan solve(const core::ObjectPose& start, const core::ObjectPose& goal, PlanMode mode,
             std::uint64_t seed, const PlannerParams& search, const Termination& stop = {}) const;
  /// The same, leaving out actions the robot cannot make at `start` (`refused`: no plan begins
  /// with one of them; the push RRT's root, every grasp at the start and the mixed planners'
  /// holds at the start skip them). Throws std::invalid_argument for a refused action that is
  /// not a push or grasp, or whose part is not one of the object's.
  Plan solve(const core::ObjectPose& start, const core::ObjectPose& goal, PlanMode mode,
             std::uint64_t seed, const PlannerParams& search, const std::vector<RefusedAction>& refused,
             const Termination& stop = {}) const;

  /// Pose distance of ARCHITECTURE.md with the configured orientation weight.
  double distance(const core::ObjectPose& a, const core::ObjectPose& b) const;
  /// Footprint inside the table and clear of every obstacle (and a valid orientation).
  bool stateValid(const core::ObjectPose& s) const;
  /// Footprint inside the table top (obstacles aside).
  bool insideTable(const core::ObjectPose& s) const;
  /// How much of a push outcome's state `o` counts as off the table for the edge risk
  /// (max_edge_risk), 0..1. With `fall` (edge_fall_risk): the share of the outcome's cell, a
  /// square of side push_length_m around o's centre along the table's axes (the executed push
  /// leaves the centre anywhere in it), beyond the table's edges, where the box falls off.
  /// Without: 1 when o's footprint leaves the table top (insideTable), else 0.
  double outcomeOffTable(const core::ObjectPose& o, bool fall) const;
  /// Why a state is invalid (`obstacle`, when given, receives the obstacle's index).
  StateCheck checkState(const core::ObjectPose& s, int* obstacle = nullptr) const;
  /// checkState as a sentence ("" when valid).
  std::string stateProblem(const core::ObjectPose& s) const;
  /// The first admissible roll (0..3) whose gripper pose is pushable in the map for a push on
  /// `part` at `s`, or -1. Checks the facet (not on the table, not facing up) too.
  int pushRoll(const core::ObjectPose& s, int part) const;
  /// True when the pusher path for that push (approach + push length along the push direction)
  /// and the object's sweep to `after` stay clear of the obstacles.
  bool pushClear(const core::ObjectPose& before, int part, const core::ObjectPose& after) const;
  /// Algorithm 6: the most probable graspable, grippable grasp at `s`.
  std::optional<GraspChoice> bestGrasp(const core::ObjectPose& s) const;
  /// Whether a grasp (part, roll) can be placed at `s`: the same gripper pose relative to the
  /// object is graspable in the map there, and `s` is a valid state.
  bool placeable(const core::ObjectPose& s, int part, int roll) const;
  /// Grippable by the hand's geometry (finger length, opening), see the source for the rule.
  bool grippable(int ori, int part, int roll) const;
  /// The grasp (part, roll) at `s` when it is grippable and graspable in the map (any rule).
  std::optional<GraspChoice> graspAt(const core::ObjectPose& s, int part, int roll) const;

  /// Nearest node (algorithm 3) of `tree` (a plan's tree) to `target`, through the search's
  /// nearest-neighbour index built over it (exact; ties to the lowest index). For tests and tools.
  int nearestIn(const std::vector<TreeNode>& tree, const core::ObjectPose& target) const;

  /// The place action of grasp `g` made at `hold`, putting the object down at `place`.
  PlanAction placeAction(const GraspChoice& g, const core::ObjectPose& hold, const core::ObjectPose& place) const;
  /// Fills the PlanAction of a push on `part` with roll `roll` from `before` to `after`.
  PlanAction pushAction(const core::ObjectPose& before, int part, int roll,
                        const core::ObjectPose& after, double probability) const;

 private:
  struct Geom {  // per (ori, part)
    Eigen::Vector3d offset_W = Eigen::Vector3d::Zero();  // part point minus (x, y, 0)
    Eigen::Vector3d push_dir_W = Eigen::Vector3d::Zero();
    std::array<int, 4> push_g{}, push_world{}, grasp_g{}, grasp_world{};
    bool facet_side = false;  // facet neither on the table nor facing up
    std::array<bool, 4> grippable{};  // per roll (computeGrippable, once)
    int map_iz = -1;                  // the reach map's layer at the part point's height
  };
  struct Node {
    core::ObjectPose pose;
    int parent = -1;
    int action_begin = 0, action_end = 0;  // into Scratch::actions
    double cost = 0;                       // from the root
    int next_in_cell = -1;                 // nearest-neighbour index chain
    bool goal_tried = false;               // extended towards the goal already (goal_once)
  };
  struct Support {  // observed outcomes of a canonical row
    std::vector<int> cell, ori;
    std::vector<double> p;  // normalised over the observed outcomes
    int mode = -1;          // index of the most likely one
    double mode_p = 0;      // its posterior probability
    double prior_p = 0;     // posterior probability of each unobserved outcome (prior mass)
  };
  struct RrtResult {
    bool solved = false;
    StopReason stop = StopReason::None;  // why the search stopped when not solved
    int best = 0;  // node closest to the goal
    int targets = 0;
  };
  // the data of one solve() call (the planner itself is immutable): the current RRT's nodes and
  // actions, its nearest-neighbour index, the local planner's pushable parts
  struct Scratch {
    Scratch(int cells, int parts);
    std::vector<Node> nodes;
    std::vector<PlanAction> actions;
    std::vector<int> head;     // [ori][cell] -> first node
    std::vector<int> touched;  // heads to reset
    std::vector<int> bucket_count;  // nodes per orientation
    std::vector<std::vector<int>> ori_nodes;  // the nodes of each orientation
    std::vector<int> allowed;  // per part: roll or -1 (current local planner state)
    core::ObjectPose start;                // the request's start, where `refused` applies
    std::vector<RefusedAction> refused;    // actions the robot cannot make at `start`
    bool edge_refused_at_start = false;    // a push from `start` was left out for max_edge_risk
    double start_min_edge_risk = 1;        // the least edge risk of the pushes left out at `start`
    double start_edge_limit = -1;          // >= 0: the edge-risk limit of the pushes from `start`
                                           // (a dead-end start's rescue), max_edge_risk elsewhere
  };
  // one search: its parameters, its termination (the request's, handed down), its RNG, its
  // action selector, its data
  struct Search {
    const PlannerParams& p;
    const Termination& stop;
    std::mt19937_64& rng;
    std::uint64_t seed = 0;
    ActionSelector select = ActionSelector::Sampled;
    Scratch& w;
  };
  // one step of the local planner as a selector chose it
  struct Step {
    int part = -1;                     // the part pushed or grasped; -1: nothing closer found
    core::ObjectPose state;            // where the step leaves the object
    double p = 0;                      // its probability
    double score = -std::numeric_limits<double>::infinity();  // the selector's score
    double d = std::numeric_limits<double>::infinity();       // distance to the target
    std::optional<GraspChoice> grasp;  // a grasp, carry and place instead of a push
  };
  // a finished push RRT's nodes and actions, handed to the mixed planner as a value
  struct PushTree {
    std::vector<Node> nodes;
    std::vector<PlanAction> actions;
  };

  const Geom& geom(int ori, int part) const { return geom_[ori * parts_ + part]; }
  // the robot cannot make this action with the object at `at` (the request's start only)
  bool refusedAt(const Scratch& w, const core::ObjectPose& at, ActionKind kind, int part) const;
  bool computeGrippable(int ori, int part, int roll) const;
  // core::applyLocalOutcome(cur, cell, ori, L_) from the precomputed displacements
  core::ObjectPose outcomeState(const core::ObjectPose& cur, int cell, int ori) const;
  // `stop` is the search's termination with the RRT's own target budget
  RrtResult rrt(const Search& s, const core::ObjectPose& start, const core::ObjectPose& goal,
                const Termination& stop) const;
  // algorithm 4; returns whether the goal was reached on the way. `unobserved`: rules other
  // than the paper's may use never-observed outcomes when no observed one gets closer;
  // each step is the one the search's action selector picks
  bool localPushPlanner(const Search& s, int near, const core::ObjectPose& target, const core::ObjectPose& goal,
                        bool unobserved) const;
  // within 1.5 L plus the footprint's radius of an edge (where an outcome may leave the table)
  bool nearEdge(const core::ObjectPose& s) const;
  // the observed outcome mass of a push from `s` with outcomes `sup` off the table (outcomeOffTable;
  // 0 unless nearEdge(s), which the caller checks)
  double edgeRisk(const core::ObjectPose& s, const Support& sup, bool fall) const;
  // the action selectors (algorithm 5) of a local planner step from `cur` towards `target`,
  // given the distance `best` still to beat: sampled pushes (the paper), every observed outcome
  // scored (ours; `unobserved`: then the unobserved ones when none gets closer), and a grasp,
  // carry and place competing with the step already in `step` (the mixed RRT)
  void selectSampled(const Search& s, const core::ObjectPose& cur, const core::ObjectPose& target, double best,
                     Step& step) const;
  void selectScored(const Search& s, const core::ObjectPose& cur, const core::ObjectPose& target, double best,
                    bool unobserved, Step& step) const;
  void selectGraspPlace(const Search& s, const core::ObjectPose& cur, const core::ObjectPose& target, double best,
                        Step& step) const;
  core::ObjectPose randomState(std::mt19937_64& rng) const;
  // nearest-neighbour index: per orientation, a grid of table cells with node chains
  void indexClear(Scratch& w) const;
  void indexAdd(Scratch& w, int node) const;
  int nearest(const Scratch& w, const core::ObjectPose& target, bool skip_goal_tried = false) const;
  // writes the RRT path ending at `node` into plan (tree, path_nodes, actions)
  void appendPath(const std::vector<Node>& nodes, const std::vector<PlanAction>& actions, int node, Plan& plan) const;
  void finishPlan(Plan& plan) const;
  // the push RRT with a budget of `max_targets`; `tree` receives its nodes when given
  Plan solvePush(const Search& s, const core::ObjectPose& start, const core::ObjectPose& goal, int max_targets,
                 PushTree* tree = nullptr) const;
  Plan solveGrasp(const Search& s, const core::ObjectPose& start, const core::ObjectPose& goal) const;
  Plan solveMixed(const Search& s, const core::ObjectPose& start, const core::ObjectPose& goal) const;
  Plan solveMixedByProbability(const Search& s, const core::ObjectPose& start, const core::ObjectPose& goal) const;
  std::string stopText(const Search& s, StopReason why, int targets) const;
  // algorithm 6 under a rule (the paper's takes grasps the trials never saw succeed), without
  // the grasps the search's request refused at its start (`w`)
  std::optional<GraspChoice> bestGrasp(const core::ObjectPose& s, ActionRule rule, const Scratch* w = nullptr) const;
  // the push-only plan as the mixed planner's answer / a grasp path assembled from its stages
  Plan pushOnly(Plan push, double push_cost, double grasp_cost, int targets) const;
  Plan assembleMixed(const Search& s, const core::ObjectPose& start, const core::ObjectPose& goal,
                     const Plan* pre, const core::ObjectPose& hold, const GraspChoice& grasp,
                     const core::ObjectPose& place, const Plan* post, double push_cost, double grasp_cost,
                     int targets) const;

  Problem problem_;
  PlannerParams params_;
  core::ObjectDims dims_;
  int parts_ = 0;
  double L_ = 0.03;  // push length = local cell size
  std::vector<Geom> geom_;
  std::vector<std::array<Eigen::Vector2d, 4>> corners_;  // footprint corners per ori, centre 0
  double footprint_radius_ = 0;                          // farthest footprint corner, any ori
  std::array<Eigen::Vector2d, 12 * 9> outcome_offset_{};  // [yaw step][local cell] displacement
  std::array<double, 72 * 72> angle_{};                  // orientation weight * geodesic angle
  std::vector<std::vector<int>> candidates_;             // per ori: side-facet observed parts
  std::vector<Support> support_;                         // per canonical row * parts
  std::vector<std::array<Eigen::Vector2d, 4>> obstacle_corners_;
  static constexpr int kLinearBucket = 24;  // nearest: buckets of up to this many nodes scanned node by node
  int gx_ = 1, gy_ = 1;
  double gcell_ = 0.03;
};

}  // namespace pushgrasp::planning
