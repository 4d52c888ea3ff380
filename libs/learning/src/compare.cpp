#include "pushgrasp/learning/compare.hpp"

#include <cmath>
#include <stdexcept>

namespace pushgrasp::learning {

int modalOutcome(const PushModel& m, int canonical, int part) {
  int best = 0;
  for (int o = 1; o < kOutcomes; ++o)
    if (m.count(canonical, part, o) > m.count(canonical, part, best)) best = o;
  return best;
}

double rowTotalVariation(const PushModel& a, const PushModel& b, int canonical, int part) {
  const double na = a.trials(12 * canonical, part), nb = b.trials(12 * canonical, part);
  if (na <= 0 || nb <= 0) return 1.0;
  double sum = 0;
  for (int o = 0; o < kOutcomes; ++o) sum += std::abs(a.count(canonical, part, o) / na - b.count(canonical, part, o) / nb);
  return 0.5 * sum;
}

Comparison comparePushModels(const PushModel& a, const PushModel& b) {
  const auto da = a.dims(), db = b.dims();
  if (a.parts() != b.parts() || std::abs(da.x - db.x) > 1e-9 || std::abs(da.y - db.y) > 1e-9 ||
      std::abs(da.z - db.z) > 1e-9)
    throw std::invalid_argument("compare: the models are of different objects");
  Comparison out;
  for (int c = 0; c < kCanonical; ++c) {
    for (int p = 0; p < a.parts(); ++p) {
      const double na = a.trials(12 * c, p), nb = b.trials(12 * c, p);
      if (na <= 0 || nb <= 0) continue;
      RowComparison r;
      r.ori = 12 * c;
      r.part = p;
      r.trials_a = na;
      r.trials_b = nb;
      r.tv = rowTotalVariation(a, b, c, p);
      r.modal_a = modalOutcome(a, c, p);
      r.modal_b = modalOutcome(b, c, p);
      r.modal_agree = r.modal_a == r.modal_b;
      out.rows.push_back(r);
    }
  }
  if (!out.rows.empty()) {
    double agree = 0, tv = 0;
    for (const auto& r : out.rows) {
      agree += r.modal_agree ? 1 : 0;
      tv += r.tv;
    }
    out.modal_agreement = agree / double(out.rows.size());
    out.mean_tv = tv / double(out.rows.size());
  }
  return out;
}

}  // namespace pushgrasp::learning
