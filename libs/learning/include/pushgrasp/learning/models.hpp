#pragma once
// Transition models (section II-B4, III-A2/3, III-B): per object class, a push model
// P(cell', ori' | ori, part) over 9 x 72 outcomes and a grasp model P(success | ori, part, roll).
// Rows are learned for the six canonical orientations (yaw 0); a row at yaw k*30 deg is the
// canonical row with the outcome grid and orientation turned by the same yaw (section V-A).

#include "pushgrasp/core/grid.hpp"
#include "pushgrasp/core/object.hpp"

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace pushgrasp::learning {

inline constexpr int kOutcomes = core::kGridCells * core::kNumOrientations;  // 9 x 72 = 648
inline constexpr int kCanonical = 6;  // canonical orientations 0, 12, 24, 36, 48, 60

/// Outcome index = cell * 72 + ori (ori in the canonical frame of the row).
inline int outcomeIndex(int cell, int ori) { return cell * core::kNumOrientations + ori; }

struct PushOutcome {
  int cell = 4;             // local grid cell 0..8 (in the object's yaw frame before the push)
  int ori = 0;              // resulting orientation 0..71 in the canonical frame of the row
                            // (as learned at yaw 0; what core::applyLocalOutcome takes)
  double probability = 0;   // posterior mean probability of this outcome in its row
  int world_ori = 0;        // resulting orientation in W: `ori` turned by the query's yaw
};

/// Outcome orientations: a row learned at yaw 0 (canonical c -> outcome o) applies at yaw k*30
/// deg as c+k -> rotateYaw(o, k). The models store and take outcome orientations in the
/// canonical frame (as core::toLocalOutcome returns them); these convert to and from W.
int outcomeToWorld(int ori, int outcome_ori);    // rotateYaw(outcome_ori, yawStep(ori))
int outcomeFromWorld(int ori, int world_ori);    // rotateYaw(world_ori, -yawStep(ori))

/// Where a model came from.
struct ModelProvenance {
  std::string engine;       // "bullet", "ode", "experience", "hand" ...
  std::string config_hash;
  std::uint64_t seed = 0;
  std::int64_t created_utime = 0;
  int shard_k = 0, shard_n = 1;
};

class PushModel {
 public:
  PushModel() = default;
  /// An empty model (all counts zero) for a class with its dims; prior alpha per outcome.
  PushModel(core::ObjectDims dims, double D, double prior_alpha);

  const core::ObjectDims& dims() const;
  core::ObjectClass objectClass() const;
  int parts() const;
  double priorAlpha() const;
  double D() const { return D_; }  // discretization constant the parts were made with, m

  /// Parts that can be pushed in orientation `ori`: not on the facet against the table and not
  /// on the facet facing up.
  bool pushable(int ori, int part) const;

  /// Adds `weight` observations of outcome (cell, outcome_ori) for a push on `part` with the
  /// object in orientation `ori` (any yaw: the row is canonicalOf(ori); `cell` is local and
  /// `outcome_ori` in the canonical frame, as core::toLocalOutcome gives them; for an outcome
  /// orientation in W use outcomeFromWorld first). Throws std::invalid_argument on bad indices
  /// or a negative / non-finite weight.
  void add(int ori, int part, int cell, int outcome_ori, double weight = 1.0);
  /// Total observations in the canonical row of (ori, part) (L_P).
  double trials(int ori, int part) const;
  /// Raw count of outcome in canonical row c (0..5) for part.
  double count(int canonical, int part, int outcome) const;

  /// Posterior mean P(cell, outcome_ori | ori, part) = (n + alpha) / (L_P + 648 alpha) for any
  /// ori (derived for yaw != 0). outcome_ori is in the canonical frame of `ori`'s yaw (i.e. as
  /// learned); use probabilityWorld for an outcome orientation in W.
  double probability(int ori, int part, int cell, int outcome_ori) const;
  /// The same with the outcome orientation given in W (turned back by ori's yaw).
  double probabilityWorld(int ori, int part, int cell, int world_ori) const;
  /// Samples an outcome with its probability (alias table, O(1)).
  /// Only rows with observations are sampled from; an unobserved row returns probability 0.
  PushOutcome sample(int ori, int part, std::mt19937_64& rng) const;
  /// The most likely outcome.
  PushOutcome mostLikely(int ori, int part) const;
  /// Shannon entropy of the row's posterior mean in nats (log 648 for an unobserved row).
  double entropy(int ori, int part) const;
  /// Builds every alias table now. Sampling from a prepared model does not write to it, so a
  /// prepared model can be shared by threads (until the next add/merge).
  void prepare() const;
  /// Facet of a part (object frame).
  core::Axis facet(int part) const;

  /// Joins counts of another model of the same dims (shards, experience).
  void merge(const PushModel& other);

  ModelProvenance provenance;

 private:
  void rebuild(int canonical, int part) const;
  void check(int ori, int part, const char* what) const;
  std::size_t row(int canonical, int part) const {
    return static_cast<std::size_t>(canonical) * parts_ + part;
  }
  core::ObjectDims dims_;
  double D_ = core::kDefaultD;
  double prior_ = 0;
  int parts_ = 0;
  std::vector<core::Axis> facets_;  // per part
  std::vector<double> counts_;  // [canonical][part][outcome]
  std::vector<double> totals_;  // [canonical][part]
  // lazily rebuilt alias tables per canonical row
  struct Alias {
    std::vector<double> prob;
    std::vector<int> alias;
    std::vector<int> outcome;  // outcome index of each slot (only outcomes with mass > 0)
    bool valid = false;
  };
  mutable std::vector<Alias> alias_;
};

class GraspModel {
 public:
  GraspModel() = default;
  /// Beta(a, b) prior on success for every (canonical ori, part, roll 0..3).
  GraspModel(core::ObjectDims dims, double D, double prior_a, double prior_b);

  const core::ObjectDims& dims() const;
  int parts() const;
  double D() const { return D_; }
  double priorA() const { return a_; }
  double priorB() const { return b_; }
  /// Records a grasp trial on `part` with roll r (0..3: index into
  /// core::admissibleGripperOrientations(Grasp, facet)) with the object in orientation `ori`.
  void add(int ori, int part, int roll, bool success, double weight = 1.0);
  /// Posterior mean success probability (s + a) / (L_G + a + b), any yaw (canonical row).
  double probability(int ori, int part, int roll) const;
  double trials(int ori, int part, int roll) const;  // L_G
  double successes(int canonical, int part, int roll) const;
  /// Joins counts of another model of the same dims. Throws std::invalid_argument otherwise.
  void merge(const GraspModel& other);

  ModelProvenance provenance;

 private:
  std::size_t index(int ori, int part, int roll) const;
  core::ObjectDims dims_;
  double D_ = core::kDefaultD;
  double a_ = 1, b_ = 1;
  int parts_ = 0;
  std::vector<double> success_, total_;  // [canonical][part][roll]
};

}  // namespace pushgrasp::learning
