#include "pushgrasp/planning/policy.hpp"
#include "param_text.hpp"

#include "pushgrasp/core/orientation.hpp"

#include <algorithm>
#include <atomic>
#include <barrier>
#include <bit>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

namespace pushgrasp::planning {

namespace {

double toNumber(const std::string& name, const std::string& value) { return detail::toNumber("policy", name, value); }
int toInt(const std::string& name, const std::string& value) { return detail::toInt("policy", name, value); }
void need(bool ok, const std::string& field, double value, const std::string& what) {
  detail::need(ok, "policy", field, value, what);
}

// lattice points along an extent: i * cell for i = 0 .. floor(extent / cell)
int latticePoints(double extent, double cell) { return static_cast<int>(std::floor(extent / cell + 1e-9)) + 1; }

// one term of a push backup: probability w of landing on the state at base + off
struct Entry {
  int off = 0;
  double w = 0;
};

// a grasp the policy may take at a state: success probability p, place key (face family, part, roll)
struct GraspOption {
  int key = 0;
  double p = 0;
};

// a lattice state the sweeps update
struct Work {
  int idx = 0;        // padded index of the state
  int base = 0;       // padded index without its orientation slab
  int ori = 0;
  std::uint64_t pushes = 0;  // bit per part: allowed push
  int grasp_begin = 0, grasp_end = 0;
  double cost = 0;    // terms per sweep (for splitting the work over threads)
};

constexpr int kNone = -1;
constexpr int kGraspCode = 1 << 20;  // action codes: part for a push, kGraspCode + k for grasp option k

}  // namespace

std::string unobservedName(UnobservedOutcomes u) { return u == UnobservedOutcomes::Loss ? "loss" : "renormalise"; }

UnobservedOutcomes parseUnobserved(const std::string& name) {
  if (name == "renormalise") return UnobservedOutcomes::Renormalise;
  if (name == "loss") return UnobservedOutcomes::Loss;
  throw std::invalid_argument("policy.unobserved: expected renormalise or loss, got '" + name + "'");
}

void PolicyParams::set(const std::string& name, const std::string& value) {
  PolicyParams next = *this;  // a refused value leaves the parameters as they were
  if (name == "cell_m") next.cell_m = toNumber(name, value);
  else if (name == "tolerance") next.tolerance = toNumber(name, value);
  else if (name == "max_iterations") next.max_iterations = toInt(name, value);
  else if (name == "unobserved") next.unobserved = parseUnobserved(value);
  else if (name == "threads") next.threads = toInt(name, value);
  else
    throw std::invalid_argument("unknown policy parameter '" + name +
                                "' (cell_m, tolerance, max_iterations, unobserved, threads)");
  next.validate();
  *this = next;
}

void PolicyParams::validate() const {
  need(std::isfinite(cell_m) && cell_m >= 0.002 && cell_m <= 0.1, "cell_m", cell_m, "expected 0.002 .. 0.1 m");
  need(std::isfinite(tolerance) && tolerance >= 1e-12 && tolerance <= 0.1, "tolerance", tolerance,
       "expected 1e-12 .. 0.1");
  need(max_iterations >= 1 && max_iterations <= 1000000, "max_iterations", max_iterations, "expected 1 .. 1000000");
  need(threads >= 0 && threads <= 256, "threads", threads, "expected 0 .. 256");
}

PolicyParams loadPolicyParams(const core::ConfigReader& root) {
  PolicyParams p;
  if (!root.has("policy")) return p;
  const core::ConfigReader r = root.child("policy");
  if (r.has("cell_m")) p.cell_m = r.number("cell_m", 0.002, 0.1);
  if (r.has("tolerance")) p.tolerance = r.number("tolerance", 1e-12, 0.1);
  if (r.has("max_iterations")) p.max_iterations = r.integer("max_iterations", 1, 1000000);
  if (r.has("threads")) p.threads = r.integer("threads", 0, 256);
  if (r.has("unobserved")) {
    const std::string u = r.string("unobserved");
    if (u != "renormalise" && u != "loss") r.fail("unobserved", "expected renormalise or loss");
    p.unobserved = parseUnobserved(u);
  }
  p.validate();
  return p;
}

// ---------------------------------------------------------------------------------------------
// the lattice

core::ObjectPose Policy::pose(int s) const {
  const int i = s % nx, j = (s / nx) % ny, ori = s / (nx * ny);
  return {i * cell_m, j * cell_m, ori};
}

int Policy::nearest(const core::ObjectPose& p) const {
  if (p.ori < 0 || p.ori >= 72 || !std::isfinite(p.x) || !std::isfinite(p.y)) return -1;
  if (p.x < 0 || p.y < 0 || p.x > table_x_m || p.y > table_y_m) return -1;
  const int i = std::clamp(static_cast<int>(std::lround(p.x / cell_m)), 0, nx - 1);
  const int j = std::clamp(static_cast<int>(std::lround(p.y / cell_m)), 0, ny - 1);
  return index(i, j, p.ori);
}

double Policy::valueAt(const core::ObjectPose& p) const {
  const int s = nearest(p);
  return s < 0 ? 0.0 : value[static_cast<std::size_t>(s)];
}

void Policy::validate() const {
  auto bad = [](const std::string& what) { throw std::invalid_argument("policy: " + what); };
  if (!(std::isfinite(cell_m) && cell_m >= 0.002 && cell_m <= 0.1)) bad("cell_m " + std::to_string(cell_m) + " is not 0.002 .. 0.1 m");
  if (!(std::isfinite(table_x_m) && std::isfinite(table_y_m) && table_x_m > 0 && table_y_m > 0 && table_x_m <= 10 &&
        table_y_m <= 10))
    bad("table size is not 0 .. 10 m");
  if (nx != latticePoints(table_x_m, cell_m) || ny != latticePoints(table_y_m, cell_m))
    bad("lattice " + std::to_string(nx) + " x " + std::to_string(ny) + " does not match the table and cell_m");
  if (goal.ori < 0 || goal.ori >= 72 || !std::isfinite(goal.x) || !std::isfinite(goal.y)) bad("goal is not a pose");
  if (!(std::isfinite(goal_threshold_m) && goal_threshold_m > 0)) bad("goal threshold is not positive");
  if (!(std::isfinite(orientation_weight) && orientation_weight >= 0)) bad("orientation weight is negative");
  if (parts < 1 || parts > 64) bad("parts " + std::to_string(parts) + " is not 1 .. 64");
  const std::size_t n = static_cast<std::size_t>(states());
  if (value.size() != n || action.size() != n)
    bad(std::to_string(value.size()) + " values and " + std::to_string(action.size()) + " actions for " +
        std::to_string(n) + " states");
  for (std::size_t s = 0; s < n; ++s) {
    const float v = value[s];
    if (!(v >= 0.0f && v <= 1.0f)) bad("value of state " + std::to_string(s) + " is not a probability");
    const PolicyAction& a = action[s];
    switch (a.kind) {
      case PolicyActionKind::None: break;
      case PolicyActionKind::Push:
        if (a.part < 0 || a.part >= parts) bad("push part of state " + std::to_string(s) + " is out of range");
        break;
      case PolicyActionKind::GraspPlace:
        if (a.part < 0 || a.part >= parts || a.roll < 0 || a.roll > 3 || a.place < 0 || a.place >= static_cast<int>(n))
          bad("grasp of state " + std::to_string(s) + " is out of range");
        break;
      default: bad("action kind of state " + std::to_string(s) + " is unknown");
    }
  }
}

// ---------------------------------------------------------------------------------------------
// value iteration

Policy solvePolicy(const Planner& planner, const core::ObjectPose& goal, PlanMode mode, const PolicyParams& params,
                   const PolicyProgress& progress) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  params.validate();
  const Problem& pb = planner.problem();
  const PlannerParams& pp = planner.params();
  if (mode != PlanMode::Push && !pb.grasp_model)
    throw std::invalid_argument("policy: grasp and mixed modes need a grasp model");
  const std::string bad_goal = planner.stateProblem(goal);
  if (!bad_goal.empty()) throw std::invalid_argument("policy: invalid goal: " + bad_goal);
  const learning::PushModel& pm = *pb.push_model;
  const int parts = pm.parts();
  if (parts > 64) throw std::invalid_argument("policy: more than 64 object parts");

  Policy pol;
  pol.goal = goal;
  pol.mode = mode;
  pol.cell_m = params.cell_m;
  pol.table_x_m = pb.table.size_x_m;
  pol.table_y_m = pb.table.size_y_m;
  pol.nx = latticePoints(pb.table.size_x_m, params.cell_m);
  pol.ny = latticePoints(pb.table.size_y_m, params.cell_m);
  pol.goal_threshold_m = pp.goal_threshold_m;
  pol.orientation_weight = pp.orientation_weight;
  pol.tolerance = params.tolerance;
  pol.unobserved = params.unobserved;
  pol.parts = parts;
  pol.object_class = core::className(pm.objectClass());
  const int T = std::max(1, params.threads > 0 ? params.threads : static_cast<int>(std::thread::hardware_concurrency()));
  pol.threads = T;
  const int nx = pol.nx, ny = pol.ny, n = pol.states();
  const double cell = params.cell_m, L = pb.table.push_length_m;

  // padded lattice: a border wider than any push outcome's reach holds zeros (off the table)
  const int pad = static_cast<int>(std::ceil(1.5 * std::sqrt(2.0) * L / cell)) + 2;
  const int PX = nx + 2 * pad, PY = ny + 2 * pad, slab = PX * PY;
  const auto padded = [&](int i, int j, int ori) { return ori * slab + (j + pad) * PX + (i + pad); };

  // push stencils per (ori, part): observed outcomes, each spread bilinearly over the four
  // lattice points around its pose (the displacement is the same from every lattice point)
  std::vector<Entry> entries;
  std::vector<int> stencil(static_cast<std::size_t>(72 * parts + 1), 0);
  std::vector<core::ObjectPose> mode_outcome(static_cast<std::size_t>(72 * parts));  // most likely, from (0, 0)
  const double alpha = pm.priorAlpha();
  for (int ori = 0; ori < 72; ++ori)
    for (int part = 0; part < parts; ++part) {
      const std::size_t k = static_cast<std::size_t>(ori * parts + part);
      stencil[k] = static_cast<int>(entries.size());
      const double total = pm.trials(ori, part);
      if (mode == PlanMode::Grasp || !pm.pushable(ori, part) || !(total > 0)) continue;
      const learning::PushOutcome ml = pm.mostLikely(ori, part);
      mode_outcome[k] = core::applyLocalOutcome({0, 0, ori}, ml.cell, ml.ori, L);
      const int c = core::canonicalOf(ori) / core::kYawSteps;
      const double denom = total + learning::kOutcomes * alpha;
      std::vector<Entry> row;
      for (int o = 0; o < learning::kOutcomes; ++o) {
        const double cnt = pm.count(c, part, o);
        if (!(cnt > 0)) continue;
        const double q = params.unobserved == UnobservedOutcomes::Renormalise ? cnt / total : (cnt + alpha) / denom;
        const core::ObjectPose to = core::applyLocalOutcome({0, 0, ori}, o / 72, o % 72, L);
        double u = to.x / cell, v = to.y / cell;
        if (std::abs(u - std::round(u)) < 1e-9) u = std::round(u);
        if (std::abs(v - std::round(v)) < 1e-9) v = std::round(v);
        const int i0 = static_cast<int>(std::floor(u)), j0 = static_cast<int>(std::floor(v));
        const double fx = u - i0, fy = v - j0;
        const double w[4] = {(1 - fx) * (1 - fy), fx * (1 - fy), (1 - fx) * fy, fx * fy};
        for (int corner = 0; corner < 4; ++corner) {
          if (!(w[corner] > 0)) continue;
          const int di = i0 + (corner & 1), dj = j0 + (corner >> 1);
          row.push_back({to.ori * slab + dj * PX + di, q * w[corner]});
        }
      }
      std::sort(row.begin(), row.end(), [](const Entry& a, const Entry& b) { return a.off < b.off; });
      for (const Entry& e : row) {
        if (static_cast<int>(entries.size()) > stencil[k] && entries.back().off == e.off) entries.back().w += e.w;
        else entries.push_back(e);
      }
    }
  stencil[static_cast<std::size_t>(72 * parts)] = static_cast<int>(entries.size());

  // states: validity (footprint on the table, clear of obstacles), the goal region, actions
  std::vector<std::uint8_t> valid(static_cast<std::size_t>(72) * slab, 0), in_goal(static_cast<std::size_t>(n), 0);
  std::vector<std::uint8_t> grippable(static_cast<std::size_t>(72 * parts * 4), 0);
  for (int ori = 0; ori < 72; ++ori)
    for (int part = 0; part < parts; ++part)
      for (int roll = 0; roll < 4; ++roll)
        grippable[static_cast<std::size_t>((ori * parts + part) * 4 + roll)] =
            mode != PlanMode::Push && planner.grippable(ori, part, roll);
  // per orientation slab, filled in parallel: pushes allowed, grasps possible
  struct SlabData {
    std::vector<Work> work;       // valid states outside the goal region with an action
    std::vector<Work> edge;       // states whose footprint leaves the table (value after the sweeps)
    std::vector<GraspOption> grasps;
    std::vector<std::pair<int, int>> places;  // (key, padded state) where a grasp can be placed
  };
  std::vector<SlabData> slabs(72);
  const bool obstacles = !pb.obstacles.empty();
  const auto buildSlab = [&](int ori) {
    SlabData& sd = slabs[static_cast<std::size_t>(ori)];
    const int fam = core::canonicalOf(ori) / core::kYawSteps;
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const core::ObjectPose s{i * cell, j * cell, ori};
        const int idx = padded(i, j, ori);
        const bool ok = planner.stateValid(s);
        valid[static_cast<std::size_t>(idx)] = ok;
        const bool goal_state = planner.distance(s, goal) <= pp.goal_threshold_m;
        in_goal[static_cast<std::size_t>(pol.index(i, j, ori))] = goal_state;
        Work w;
        w.idx = idx;
        w.base = idx - ori * slab;
        w.ori = ori;
        for (int part = 0; part < parts; ++part) {
          const std::size_t k = static_cast<std::size_t>(ori * parts + part);
          if (stencil[k + 1] == stencil[k] || planner.pushRoll(s, part) < 0) continue;
          if (obstacles) {
            const core::ObjectPose& d = mode_outcome[k];
            if (!planner.pushClear(s, part, {s.x + d.x, s.y + d.y, d.ori})) continue;
          }
          w.pushes |= std::uint64_t{1} << part;
          w.cost += stencil[k + 1] - stencil[k];
        }
        w.grasp_begin = static_cast<int>(sd.grasps.size());
        for (int part = 0; part < parts; ++part)
          for (int roll = 0; roll < 4; ++roll) {
            if (!grippable[static_cast<std::size_t>((ori * parts + part) * 4 + roll)]) continue;
            const auto g = planner.graspAt(s, part, roll);
            if (!g) continue;
            const int key = (fam * parts + part) * 4 + roll;
            if (ok) sd.places.emplace_back(key, idx);
            if (g->observed && g->probability > 0) sd.grasps.push_back({key, g->probability});
          }
        w.grasp_end = static_cast<int>(sd.grasps.size());
        w.cost += w.grasp_end - w.grasp_begin;
        if (goal_state && ok) continue;
        (ok ? sd.work : sd.edge).push_back(w);
      }
  };
  {
    std::atomic<int> next_ori{0};
    std::vector<std::thread> pool;
    const auto worker = [&] {
      for (int ori; (ori = next_ori.fetch_add(1)) < 72;) buildSlab(ori);
    };
    for (int t = 1; t < T; ++t) pool.emplace_back(worker);
    worker();
    for (auto& th : pool) th.join();
  }

  // place lists per key, nearest the goal first (ties of the best place go to it)
  const int keys = 6 * parts * 4;
  std::vector<std::vector<int>> places(static_cast<std::size_t>(keys));
  for (const SlabData& sd : slabs)
    for (const auto& [key, idx] : sd.places) places[static_cast<std::size_t>(key)].push_back(idx);
  const auto unpadded = [&](int idx) {
    const int ori = idx / slab, r = idx % slab;
    return pol.index(r % PX - pad, r / PX - pad, ori);
  };
  for (auto& list : places) {
    std::vector<std::pair<double, int>> by;
    by.reserve(list.size());
    for (int idx : list) by.emplace_back(planner.distance(pol.pose(unpadded(idx)), goal), idx);
    std::sort(by.begin(), by.end());
    for (std::size_t k = 0; k < list.size(); ++k) list[k] = by[k].second;
  }
  // gather the work: grasps whose key has no place are dropped
  std::vector<Work> work, edge;
  std::vector<GraspOption> grasps;
  for (SlabData& sd : slabs) {
    for (auto* list : {&sd.work, &sd.edge})
      for (Work w : *list) {
        const int b = static_cast<int>(grasps.size());
        for (int k = w.grasp_begin; k < w.grasp_end; ++k)
          if (!places[static_cast<std::size_t>(sd.grasps[static_cast<std::size_t>(k)].key)].empty())
            grasps.push_back(sd.grasps[static_cast<std::size_t>(k)]);
        w.grasp_begin = b;
        w.grasp_end = static_cast<int>(grasps.size());
        if (w.pushes == 0 && w.grasp_end == w.grasp_begin) continue;
        (list == &sd.work ? work : edge).push_back(w);
      }
    sd = SlabData{};
  }
  for (const Work& w : work) pol.state_actions += std::popcount(w.pushes) + (w.grasp_end - w.grasp_begin);

  // values: the goal region 1, everything else 0 (value iteration from below: the sweeps only
  // raise values and converge to the least fixed point, the maximum probability of reaching it)
  std::vector<double> cur(static_cast<std::size_t>(72) * slab, 0.0);
  for (int s = 0; s < n; ++s)
    if (in_goal[static_cast<std::size_t>(s)]) {
      const core::ObjectPose p = pol.pose(s);
      const int idx = padded(static_cast<int>(std::lround(p.x / cell)), static_cast<int>(std::lround(p.y / cell)), p.ori);
      if (valid[static_cast<std::size_t>(idx)]) cur[static_cast<std::size_t>(idx)] = 1.0;
    }
  std::vector<double> next = cur;
  std::vector<double> best_place(static_cast<std::size_t>(keys), 0.0);
  std::vector<int> best_place_idx(static_cast<std::size_t>(keys), -1);
  std::vector<int> code(work.size(), kNone);

  const auto updatePlaces = [&](const std::vector<double>& v) {
    for (int key = 0; key < keys; ++key) {
      double b = 0;
      int bi = -1;
      for (int idx : places[static_cast<std::size_t>(key)])
        if (v[static_cast<std::size_t>(idx)] > b) b = v[static_cast<std::size_t>(idx)], bi = idx;
      best_place[static_cast<std::size_t>(key)] = b;
      best_place_idx[static_cast<std::size_t>(key)] = bi;
    }
  };
  // the Bellman backup of one state from values v: the best action's value and its code
  const auto backup = [&](const Work& w, const std::vector<double>& v, int& best_code) {
    double best = 0;
    best_code = kNone;
    for (std::uint64_t m = w.pushes; m; m &= m - 1) {
      const int part = std::countr_zero(m);
      const std::size_t k = static_cast<std::size_t>(w.ori * parts + part);
      const Entry* e = entries.data() + stencil[k];
      const Entry* end = entries.data() + stencil[k + 1];
      double sum = 0;
      for (; e != end; ++e) sum += e->w * v[static_cast<std::size_t>(w.base + e->off)];
      if (sum > best) best = sum, best_code = part;
    }
    for (int g = w.grasp_begin; g < w.grasp_end; ++g) {
      const GraspOption& o = grasps[static_cast<std::size_t>(g)];
      const double val = o.p * best_place[static_cast<std::size_t>(o.key)];
      if (val > best) best = val, best_code = kGraspCode + g;
    }
    return std::min(best, 1.0);
  };

  // split the work into T contiguous ranges of about equal cost
  std::vector<std::size_t> split(static_cast<std::size_t>(T) + 1, work.size());
  {
    double total = 0;
    for (const Work& w : work) total += 1 + w.cost;
    double acc = 0;
    int t = 1;
    split[0] = 0;
    for (std::size_t k = 0; k < work.size() && t < T; ++k) {
      acc += 1 + work[k].cost;
      if (acc >= total * t / T) split[static_cast<std::size_t>(t++)] = k + 1;
    }
  }
  std::vector<double> delta(static_cast<std::size_t>(T), 0.0);
  const auto sweep = [&](int t) {
    double d = 0;
    for (std::size_t k = split[static_cast<std::size_t>(t)]; k < split[static_cast<std::size_t>(t) + 1]; ++k) {
      const Work& w = work[k];
      int c = kNone;
      const double v = backup(w, cur, c);
      const double old = cur[static_cast<std::size_t>(w.idx)];
      next[static_cast<std::size_t>(w.idx)] = v;
      if (v > old) {  // the action of the last strict improvement: it makes progress
        code[k] = c;
        d = std::max(d, v - old);
      }
    }
    delta[static_cast<std::size_t>(t)] = d;
  };

  // sweeps: thread 0 is this one; the others wait at the barrier between sweeps
  bool stop = false;
  std::barrier sync(T);
  std::vector<std::thread> pool;
  for (int t = 1; t < T; ++t)
    pool.emplace_back([&, t] {
      while (true) {
        sync.arrive_and_wait();
        if (stop) return;
        sweep(t);
        sync.arrive_and_wait();
      }
    });
  while (true) {
    updatePlaces(cur);
    sync.arrive_and_wait();
    sweep(0);
    sync.arrive_and_wait();
    std::swap(cur, next);  // the next sweep writes every work state of `next`; the rest agree
    ++pol.iterations;
    pol.residual = *std::max_element(delta.begin(), delta.end());
    if (progress) progress(pol.iterations, pol.residual);
    pol.converged = pol.residual < params.tolerance;
    if (pol.converged || pol.iterations >= params.max_iterations) break;
  }
  stop = true;
  sync.arrive_and_wait();
  for (auto& th : pool) th.join();

  // the result: values and actions of every lattice state; states whose footprint leaves the
  // table are never entered by an outcome, but an executor may observe one: one backup each
  updatePlaces(cur);
  pol.value.assign(static_cast<std::size_t>(n), 0.0f);
  pol.action.assign(static_cast<std::size_t>(n), PolicyAction{});
  const auto store = [&](const Work& w, double v, int c) {
    const int s = unpadded(w.idx);
    pol.value[static_cast<std::size_t>(s)] = static_cast<float>(v);
    if (!(v > 0) || c == kNone) return;
    PolicyAction& a = pol.action[static_cast<std::size_t>(s)];
    if (c < kGraspCode) {
      a.kind = PolicyActionKind::Push;
      a.part = static_cast<std::int16_t>(c);
    } else {
      const GraspOption& o = grasps[static_cast<std::size_t>(c - kGraspCode)];
      a.kind = PolicyActionKind::GraspPlace;
      a.part = static_cast<std::int16_t>((o.key / 4) % parts);
      a.roll = static_cast<std::int8_t>(o.key % 4);
      a.place = unpadded(best_place_idx[static_cast<std::size_t>(o.key)]);
    }
  };
  for (std::size_t k = 0; k < work.size(); ++k) {
    int c = code[k];
    if (c >= kGraspCode) {  // the place of a grasp is the best one now
      const GraspOption& o = grasps[static_cast<std::size_t>(c - kGraspCode)];
      if (best_place_idx[static_cast<std::size_t>(o.key)] < 0) c = kNone;
    }
    store(work[k], cur[static_cast<std::size_t>(work[k].idx)], c);
  }
  for (const Work& w : edge) {
    int c = kNone;
    const double v = backup(w, cur, c);
    store(w, v, c);
  }
  for (int s = 0; s < n; ++s)
    if (in_goal[static_cast<std::size_t>(s)]) pol.value[static_cast<std::size_t>(s)] = 1.0f, pol.action[static_cast<std::size_t>(s)] = {};
  pol.time_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  return pol;
}

// ---------------------------------------------------------------------------------------------
// following the policy

namespace {

// the action of lattice state `s` executed from `at` (empty when it cannot be taken there)
std::vector<PlanAction> stateActions(const Planner& planner, const Policy& policy, int s, const core::ObjectPose& at) {
  std::vector<PlanAction> out;
  const PolicyAction& a = policy.action[static_cast<std::size_t>(s)];
  const Problem& pb = planner.problem();
  const int parts = pb.push_model->parts();
  if (a.part >= parts) return out;  // a policy of another object
  const core::ObjectPose lattice = policy.pose(s);
  if (a.kind == PolicyActionKind::Push) {
    int roll = planner.pushRoll(at, a.part);
    if (roll < 0) roll = planner.pushRoll(lattice, a.part);
    if (roll < 0) return out;
    const learning::PushOutcome ml = pb.push_model->mostLikely(at.ori, a.part);
    const core::ObjectPose expected = core::applyLocalOutcome(at, ml.cell, ml.ori, pb.table.push_length_m);
    out.push_back(planner.pushAction(at, a.part, roll, expected, ml.probability));
  } else if (a.kind == PolicyActionKind::GraspPlace) {
    std::optional<GraspChoice> g = planner.graspAt(at, a.part, a.roll);
    if (!g) g = planner.graspAt(lattice, a.part, a.roll);
    if (!g || a.place < 0 || a.place >= policy.states()) return out;
    const core::ObjectPose place = policy.pose(a.place);
    if (!planner.placeable(place, a.part, a.roll)) return out;
    PlanAction grasp;
    grasp.kind = ActionKind::Grasp;
    grasp.part = g->part;
    grasp.gripper_roll = g->roll;
    grasp.gripper_ori = g->g;
    grasp.gripper_world_ori = g->world_ori;
    grasp.gripper_position_W = g->position_W;
    grasp.before = at;
    grasp.expected = at;  // held where it was grasped, then carried (as the planners' grasps)
    grasp.probability = g->probability;
    out.push_back(grasp);
    out.push_back(planner.placeAction(*g, at, place));
  }
  return out;
}

}  // namespace

std::vector<PlanAction> policyActions(const Planner& planner, const Policy& policy, const core::ObjectPose& at) {
  const int s = policy.nearest(at);
  if (s < 0 || planner.distance(at, policy.goal) <= policy.goal_threshold_m) return {};
  // the nearest lattice state first, then the other corners of the lattice square around `at`
  // (same orientation) by value: an observed pose between lattice points may take a neighbour's
  // action where the nearest one's cannot be taken or its value is 0
  std::vector<int> order{s};
  const int i0 = static_cast<int>(std::floor(at.x / policy.cell_m)), j0 = static_cast<int>(std::floor(at.y / policy.cell_m));
  for (int j = j0; j <= j0 + 1; ++j)
    for (int i = i0; i <= i0 + 1; ++i)
      if (i >= 0 && i < policy.nx && j >= 0 && j < policy.ny && policy.index(i, j, at.ori) != s)
        order.push_back(policy.index(i, j, at.ori));
  std::stable_sort(order.begin() + 1, order.end(), [&](int a, int b) {
    return policy.value[static_cast<std::size_t>(a)] > policy.value[static_cast<std::size_t>(b)];
  });
  for (const int c : order) {
    if (!(policy.value[static_cast<std::size_t>(c)] > 0.0f)) continue;
    std::vector<PlanAction> out = stateActions(planner, policy, c, at);
    if (!out.empty()) return out;
  }
  return {};
}

Plan greedyPlan(const Planner& planner, const Policy& policy, const core::ObjectPose& start, int max_actions) {
  Plan plan;
  plan.mode = policy.mode;
  plan.start = start;
  plan.goal = policy.goal;
  plan.tree.push_back({start, -1});
  plan.path_nodes.push_back(0);
  core::ObjectPose cur = start;
  std::string why;
  while (static_cast<int>(plan.actions.size()) < max_actions) {
    if (planner.distance(cur, policy.goal) <= policy.goal_threshold_m) break;
    const std::vector<PlanAction> next = policyActions(planner, policy, cur);
    if (next.empty()) {
      why = policy.valueAt(cur) > 0 ? "the policy's action cannot be taken here"
                                    : "no action reaches the goal region from here (optimum 0)";
      break;
    }
    for (const PlanAction& a : next) plan.actions.push_back(a);
    cur = next.back().expected;
    plan.tree.push_back({cur, static_cast<int>(plan.tree.size()) - 1});
    plan.path_nodes.push_back(static_cast<int>(plan.tree.size()) - 1);
  }
  plan.cost = 0;
  plan.success_probability = 1;
  for (const PlanAction& a : plan.actions) {
    plan.cost += 1.0 - a.probability;
    plan.success_probability *= a.probability;
  }
  plan.final_pose = cur;
  plan.distance = planner.distance(cur, policy.goal);
  if (plan.distance <= policy.goal_threshold_m) {
    plan.status = PlanStatus::Solved;
  } else {
    plan.success_probability = 0;  // a path that does not reach the goal has no success
    plan.status = plan.distance < planner.distance(start, policy.goal) - 1e-12 ? PlanStatus::Approximate : PlanStatus::Failed;
    plan.reason = why.empty() ? "the most likely outcomes do not reach the goal region within " +
                                    std::to_string(max_actions) + " actions"
                              : why;
  }
  return plan;
}

}  // namespace pushgrasp::planning
