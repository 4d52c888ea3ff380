#include "pushgrasp/learning/models.hpp"

#include "pushgrasp/core/orientation.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace pushgrasp::learning {

namespace {

void checkOri(int ori, const char* what) {
  if (ori < 0 || ori >= core::kNumOrientations)
    throw std::invalid_argument(std::string(what) + ": orientation must be 0..71, got " +
                                std::to_string(ori));
}

void checkWeight(double w, const char* what) {
  if (!std::isfinite(w) || w < 0)
    throw std::invalid_argument(std::string(what) + ": weight must be finite and >= 0, got " +
                                std::to_string(w));
}

void checkDims(const core::ObjectDims& d, double D, const char* what) {
  if (!(d.x > 0 && d.y > 0 && d.z > 0) || !std::isfinite(d.z) || d.x > d.y || d.y > d.z)
    throw std::invalid_argument(std::string(what) +
                                ": dims must be canonical (0 < x <= y <= z), got " +
                                std::to_string(d.x) + "," + std::to_string(d.y) + "," +
                                std::to_string(d.z));
  if (!(D > 0) || !std::isfinite(D))
    throw std::invalid_argument(std::string(what) + ": D must be > 0, got " + std::to_string(D));
}

bool sameDims(const core::ObjectDims& a, const core::ObjectDims& b) {
  return std::abs(a.x - b.x) < 1e-9 && std::abs(a.y - b.y) < 1e-9 && std::abs(a.z - b.z) < 1e-9;
}

// uniform double in [0, 1) from the low 32 bits of a draw
inline double unitFromLow(std::uint64_t u) {
  return static_cast<double>(u & 0xffffffffULL) * (1.0 / 4294967296.0);
}

}  // namespace

int outcomeToWorld(int ori, int outcome_ori) {
  checkOri(ori, "outcomeToWorld");
  checkOri(outcome_ori, "outcomeToWorld");
  return core::rotateYaw(outcome_ori, core::yawStep(ori));
}

int outcomeFromWorld(int ori, int world_ori) {
  checkOri(ori, "outcomeFromWorld");
  checkOri(world_ori, "outcomeFromWorld");
  return core::rotateYaw(world_ori, -core::yawStep(ori));
}

// ---------------------------------------------------------------------------------------------
// PushModel

PushModel::PushModel(core::ObjectDims dims, double D, double prior_alpha)
    : dims_(dims), D_(D), prior_(prior_alpha) {
  checkDims(dims, D, "PushModel");
  if (!std::isfinite(prior_alpha) || prior_alpha < 0)
    throw std::invalid_argument("PushModel: prior alpha must be finite and >= 0, got " +
                                std::to_string(prior_alpha));
  auto parts = core::objectParts(dims, D);
  parts_ = static_cast<int>(parts.size());
  facets_.reserve(parts.size());
  for (const auto& p : parts) facets_.push_back(p.facet);
  counts_.assign(static_cast<std::size_t>(kCanonical) * parts_ * kOutcomes, 0.0);
  totals_.assign(static_cast<std::size_t>(kCanonical) * parts_, 0.0);
  alias_.assign(static_cast<std::size_t>(kCanonical) * parts_, Alias{});
}

const core::ObjectDims& PushModel::dims() const { return dims_; }
core::ObjectClass PushModel::objectClass() const { return core::classify(dims_, D_); }
int PushModel::parts() const { return parts_; }
double PushModel::priorAlpha() const { return prior_; }

void PushModel::check(int ori, int part, const char* what) const {
  checkOri(ori, what);
  if (part < 0 || part >= parts_)
    throw std::invalid_argument(std::string(what) + ": part must be 0.." +
                                std::to_string(parts_ - 1) + ", got " + std::to_string(part));
}

core::Axis PushModel::facet(int part) const {
  check(0, part, "PushModel::facet");
  return facets_[part];
}

bool PushModel::pushable(int ori, int part) const {
  check(ori, part, "PushModel::pushable");
  // the facet whose normal is the up axis faces up; the opposite one lies on the table
  const int up = static_cast<int>(core::upAxis(ori));
  const int f = static_cast<int>(facets_[part]);
  return f != up && f != (up + 3) % 6;
}

void PushModel::add(int ori, int part, int cell, int outcome_ori, double weight) {
  check(ori, part, "PushModel::add");
  if (cell < 0 || cell >= core::kGridCells)
    throw std::invalid_argument("PushModel::add: cell must be 0..8, got " + std::to_string(cell));
  checkOri(outcome_ori, "PushModel::add: outcome");
  checkWeight(weight, "PushModel::add");
  const int c = core::canonicalOf(ori) / core::kYawSteps;
  const std::size_t r = row(c, part);
  counts_[r * kOutcomes + outcomeIndex(cell, outcome_ori)] += weight;
  totals_[r] += weight;
  alias_[r].valid = false;
}

double PushModel::trials(int ori, int part) const {
  check(ori, part, "PushModel::trials");
  return totals_[row(core::canonicalOf(ori) / core::kYawSteps, part)];
}

double PushModel::count(int canonical, int part, int outcome) const {
  if (canonical < 0 || canonical >= kCanonical)
    throw std::invalid_argument("PushModel::count: canonical row must be 0..5, got " +
                                std::to_string(canonical));
  check(0, part, "PushModel::count");
  if (outcome < 0 || outcome >= kOutcomes)
    throw std::invalid_argument("PushModel::count: outcome must be 0..647, got " +
                                std::to_string(outcome));
  return counts_[row(canonical, part) * kOutcomes + outcome];
}

double PushModel::probability(int ori, int part, int cell, int outcome_ori) const {
  check(ori, part, "PushModel::probability");
  if (cell < 0 || cell >= core::kGridCells)
    throw std::invalid_argument("PushModel::probability: cell must be 0..8, got " +
                                std::to_string(cell));
  checkOri(outcome_ori, "PushModel::probability: outcome");
  const std::size_t r = row(core::canonicalOf(ori) / core::kYawSteps, part);
  const double denom = totals_[r] + prior_ * kOutcomes;
  if (denom <= 0) return 1.0 / kOutcomes;  // no data, no prior: uniform
  return (counts_[r * kOutcomes + outcomeIndex(cell, outcome_ori)] + prior_) / denom;
}

double PushModel::probabilityWorld(int ori, int part, int cell, int world_ori) const {
  return probability(ori, part, cell, outcomeFromWorld(ori, world_ori));
}

void PushModel::rebuild(int canonical, int part) const {
  // Vose's alias method over the outcomes with mass > 0
  const std::size_t r = row(canonical, part);
  Alias& a = alias_[r];
  a.prob.clear();
  a.alias.clear();
  a.outcome.clear();
  const double* cnt = &counts_[r * kOutcomes];
  double total = 0;
  for (int o = 0; o < kOutcomes; ++o) {
    const double m = cnt[o] + prior_;
    if (m > 0) {
      a.outcome.push_back(o);
      a.prob.push_back(m);
      total += m;
    }
  }
  const int n = static_cast<int>(a.outcome.size());
  a.alias.assign(n, 0);
  if (n == 0) {
    a.valid = true;
    return;
  }
  std::vector<int> small, large;
  small.reserve(n);
  large.reserve(n);
  for (int i = 0; i < n; ++i) {
    a.prob[i] = a.prob[i] * n / total;
    (a.prob[i] < 1.0 ? small : large).push_back(i);
  }
  while (!small.empty() && !large.empty()) {
    const int s = small.back();
    small.pop_back();
    const int l = large.back();
    a.alias[s] = l;
    a.prob[l] = (a.prob[l] + a.prob[s]) - 1.0;
    if (a.prob[l] < 1.0) {
      large.pop_back();
      small.push_back(l);
    }
  }
  for (int i : large) a.prob[i] = 1.0, a.alias[i] = i;
  for (int i : small) a.prob[i] = 1.0, a.alias[i] = i;  // round-off leftovers
  // store the alias as an outcome index directly
  for (int i = 0; i < n; ++i) a.alias[i] = a.outcome[a.alias[i]];
  a.valid = true;
}

void PushModel::prepare() const {
  for (int c = 0; c < kCanonical; ++c)
    for (int p = 0; p < parts_; ++p)
      if (!alias_[row(c, p)].valid) rebuild(c, p);
}

PushOutcome PushModel::sample(int ori, int part, std::mt19937_64& rng) const {
  check(ori, part, "PushModel::sample");
  const int c = core::canonicalOf(ori) / core::kYawSteps;
  const std::size_t r = row(c, part);
  PushOutcome out;
  out.world_ori = ori;
  if (totals_[r] <= 0) return out;  // unobserved row: probability 0, the planner skips it
  if (!alias_[r].valid) rebuild(c, part);
  const Alias& a = alias_[r];
  const std::uint64_t u = rng();
  const int n = static_cast<int>(a.outcome.size());
  const int slot = static_cast<int>(((u >> 32) * static_cast<std::uint64_t>(n)) >> 32);
  const int o = unitFromLow(u) < a.prob[slot] ? a.outcome[slot] : a.alias[slot];
  out.cell = o / core::kNumOrientations;
  out.ori = o % core::kNumOrientations;
  out.probability = (counts_[r * kOutcomes + o] + prior_) / (totals_[r] + prior_ * kOutcomes);
  out.world_ori = core::rotateYaw(out.ori, core::yawStep(ori));
  return out;
}

PushOutcome PushModel::mostLikely(int ori, int part) const {
  check(ori, part, "PushModel::mostLikely");
  const std::size_t r = row(core::canonicalOf(ori) / core::kYawSteps, part);
  PushOutcome out;
  out.world_ori = ori;
  if (totals_[r] <= 0) return out;
  const double* cnt = &counts_[r * kOutcomes];
  int best = 0;
  for (int o = 1; o < kOutcomes; ++o)
    if (cnt[o] > cnt[best]) best = o;
  out.cell = best / core::kNumOrientations;
  out.ori = best % core::kNumOrientations;
  out.probability = (cnt[best] + prior_) / (totals_[r] + prior_ * kOutcomes);
  out.world_ori = core::rotateYaw(out.ori, core::yawStep(ori));
  return out;
}

double PushModel::entropy(int ori, int part) const {
  check(ori, part, "PushModel::entropy");
  const std::size_t r = row(core::canonicalOf(ori) / core::kYawSteps, part);
  const double denom = totals_[r] + prior_ * kOutcomes;
  if (totals_[r] <= 0 || denom <= 0) return std::log(static_cast<double>(kOutcomes));
  double h = 0;
  const double* cnt = &counts_[r * kOutcomes];
  for (int o = 0; o < kOutcomes; ++o) {
    const double p = (cnt[o] + prior_) / denom;
    if (p > 0) h -= p * std::log(p);
  }
  return h;
}

void PushModel::merge(const PushModel& other) {
  if (!sameDims(dims_, other.dims_) || parts_ != other.parts_ || std::abs(D_ - other.D_) > 1e-12)
    throw std::invalid_argument("PushModel::merge: models of different objects (dims " +
                                std::to_string(dims_.x) + "," + std::to_string(dims_.y) + "," +
                                std::to_string(dims_.z) + " vs " + std::to_string(other.dims_.x) +
                                "," + std::to_string(other.dims_.y) + "," +
                                std::to_string(other.dims_.z) + ")");
  for (std::size_t i = 0; i < counts_.size(); ++i) counts_[i] += other.counts_[i];
  for (std::size_t i = 0; i < totals_.size(); ++i) totals_[i] += other.totals_[i];
  for (auto& a : alias_) a.valid = false;
}

// ---------------------------------------------------------------------------------------------
// GraspModel

GraspModel::GraspModel(core::ObjectDims dims, double D, double prior_a, double prior_b)
    : dims_(dims), D_(D), a_(prior_a), b_(prior_b) {
  checkDims(dims, D, "GraspModel");
  if (!std::isfinite(prior_a) || !std::isfinite(prior_b) || !(prior_a > 0) || !(prior_b > 0))
    throw std::invalid_argument("GraspModel: Beta prior a, b must be > 0, got " +
                                std::to_string(prior_a) + ", " + std::to_string(prior_b));
  parts_ = static_cast<int>(core::objectParts(dims, D).size());
  success_.assign(static_cast<std::size_t>(kCanonical) * parts_ * 4, 0.0);
  total_.assign(success_.size(), 0.0);
}

const core::ObjectDims& GraspModel::dims() const { return dims_; }
int GraspModel::parts() const { return parts_; }

std::size_t GraspModel::index(int ori, int part, int roll) const {
  checkOri(ori, "GraspModel");
  if (part < 0 || part >= parts_)
    throw std::invalid_argument("GraspModel: part must be 0.." + std::to_string(parts_ - 1) +
                                ", got " + std::to_string(part));
  if (roll < 0 || roll > 3)
    throw std::invalid_argument("GraspModel: roll must be 0..3, got " + std::to_string(roll));
  const int c = core::canonicalOf(ori) / core::kYawSteps;
  return (static_cast<std::size_t>(c) * parts_ + part) * 4 + roll;
}

void GraspModel::add(int ori, int part, int roll, bool success, double weight) {
  const std::size_t i = index(ori, part, roll);
  checkWeight(weight, "GraspModel::add");
  total_[i] += weight;
  if (success) success_[i] += weight;
}

double GraspModel::probability(int ori, int part, int roll) const {
  const std::size_t i = index(ori, part, roll);
  return (success_[i] + a_) / (total_[i] + a_ + b_);
}

double GraspModel::trials(int ori, int part, int roll) const {
  return total_[index(ori, part, roll)];
}

double GraspModel::successes(int canonical, int part, int roll) const {
  if (canonical < 0 || canonical >= kCanonical)
    throw std::invalid_argument("GraspModel::successes: canonical row must be 0..5, got " +
                                std::to_string(canonical));
  return success_[index(canonical * core::kYawSteps, part, roll)];
}

void GraspModel::merge(const GraspModel& other) {
  if (!sameDims(dims_, other.dims_) || parts_ != other.parts_ || std::abs(D_ - other.D_) > 1e-12)
    throw std::invalid_argument("GraspModel::merge: models of different objects");
  for (std::size_t i = 0; i < total_.size(); ++i) {
    total_[i] += other.total_[i];
    success_[i] += other.success_[i];
  }
}

}  // namespace pushgrasp::learning
