#pragma once
// Comparing two push models row by row (Bullet vs ODE): total variation distance of the
// empirical outcome distributions and whether the most likely outcomes agree.

#include "pushgrasp/learning/experience.hpp"
#include "pushgrasp/learning/models.hpp"

#include <cstdint>

#include <vector>

namespace pushgrasp::learning {

struct RowComparison {
  int ori = 0, part = 0;         // canonical orientation, part
  double trials_a = 0, trials_b = 0;
  double tv = 0;                 // 0.5 * sum |p_a - p_b| over the 648 outcomes (counts / trials)
  int modal_a = 0, modal_b = 0;  // outcome index (cell * 72 + ori) with the largest count
  bool modal_agree = false;
};

struct Comparison {
  std::vector<RowComparison> rows;  // rows observed in both models
  double modal_agreement = 0;       // fraction of rows whose most likely outcomes agree
  double mean_tv = 0;
};

/// Throws std::invalid_argument when the models are of different objects.
Comparison comparePushModels(const PushModel& a, const PushModel& b);

/// Total variation distance between the empirical outcome distributions (counts / trials) of
/// canonical row (c, part) in two models of the same object; 1 when either row is unobserved.
double rowTotalVariation(const PushModel& a, const PushModel& b, int canonical, int part);

/// The outcome index with the largest count in canonical row (c, part); ties -> smallest index.
int modalOutcome(const PushModel& m, int canonical, int part);

/// One grasp row (canonical orientation, part, roll) with executed grasps.
struct GraspRowComparison {
  int ori = 0, part = 0, roll = 0;  // canonical orientation, part, roll
  double outcomes = 0;              // executed grasps counted in the row
  double observed = 0;              // their success fraction
  double model = 0;                 // the model's posterior success probability
};

/// An executor's experience against a model (model fidelity): the executed outcomes counted per
/// row and compared with the model's rows.
struct ExperienceComparison {
  Comparison push;  // rows with outcomes and model trials: trials_a the model's, trials_b the outcomes counted
  long push_outcomes = 0, grasp_outcomes = 0;
  int push_rows_unobserved = 0;  // rows with outcomes the model holds no trial of (not in `push`)
  double weighted_tv = 0;        // push rows' TV, each row weighted by its outcomes
  // the TV the same numbers of outcomes per row would show if they were drawn from the model's
  // own rows (the mean of 200 draws, weighted alike): what a model that is right still shows
  // with few outcomes per row; weighted_tv well above it says the world differs from the model
  double sampling_tv = 0;
  std::vector<double> row_sampling_tv;  // per row of `push`
  std::vector<GraspRowComparison> grasp;  // rows with executed grasps (empty without a grasp model)
  double grasp_error = -1;  // mean |observed - model| over the grasp rows, weighted by outcomes (-1: none)
};

/// Counts `outcomes` per row (weight 1 each) and compares them with `model` (and `grasp`, may be
/// null). Throws std::invalid_argument naming the outcome (its index) when one is not of the
/// model's object (another class or size) or not a valid outcome of it (learning::applyExperience's
/// checks), and when there is no push or grasp outcome at all. `seed` drives the sampling floor.
ExperienceComparison compareWithExperience(const PushModel& model, const GraspModel* grasp,
                                           const std::vector<Experience>& outcomes, std::uint64_t seed = 1);

}  // namespace pushgrasp::learning
