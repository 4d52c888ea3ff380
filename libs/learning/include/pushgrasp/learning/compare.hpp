#pragma once
// Comparing two push models row by row (Bullet vs ODE): total variation distance of the
// empirical outcome distributions and whether the most likely outcomes agree.

#include "pushgrasp/learning/models.hpp"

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

}  // namespace pushgrasp::learning
