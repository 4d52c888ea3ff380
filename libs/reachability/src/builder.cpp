#include "pushgrasp/reachability/builder.hpp"

#include "pushgrasp/core/orientation.hpp"
#include "pushgrasp/core/util.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <thread>

namespace pushgrasp::reachability {
namespace kin = pushgrasp::kinematics;

namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

int resolveThreads(int threads) {
  if (threads > 0) return threads;
  return std::max(1u, std::thread::hardware_concurrency());
}

// runs fn(worker, item) for items 0..count-1 on `threads` threads (dynamic scheduling)
void parallelFor(int count, int threads, const std::function<void(int, int)>& fn) {
  std::atomic<int> next{0};
  auto work = [&](int worker) {
    for (int i = next++; i < count; i = next++) fn(worker, i);
  };
  threads = std::max(1, std::min(threads, count));
  std::vector<std::thread> pool;
  std::exception_ptr error;
  std::mutex error_mutex;
  for (int t = 1; t < threads; ++t)
    pool.emplace_back([&, t] {
      try {
        work(t);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = count;
      }
    });
  try {
    work(0);
  } catch (...) {
    std::lock_guard<std::mutex> lock(error_mutex);
    if (!error) error = std::current_exception();
    next = count;
  }
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace

std::uint64_t entrySeed(std::uint64_t seed, int cell, int ori) {
  return splitmix64(splitmix64(seed ^ 0x7075736867726173ull) + static_cast<std::uint64_t>(cell) * 73u +
                    static_cast<std::uint64_t>(ori));
}

ReachMap emptyMapFor(const core::TableConfig& table) {
  return ReachMap::empty(table.nx(), table.ny(), table.nz(), table.cell_size_m, Eigen::Vector3d::Zero());
}

// two IK solutions this close (every joint, rad) count as the same posture for path retries
constexpr double kSamePostureRad = 0.02;

EntrySolver::EntrySolver(const kin::Robot& robot) : robot_(robot), data_(robot.chain) {}

EntryResult EntrySolver::solve(const Eigen::Vector3d& p_W, int ori, std::span<const Eigen::VectorXd> seeds,
                               int first_seeds, int restarts, std::uint64_t stream_seed) {
  std::mt19937_64 rng(stream_seed);
  const Eigen::Isometry3d X_BW = robot_.X_W_B.inverse();
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
  X_WG.linear() = core::orientationRotation(ori);
  X_WG.translation() = p_W;
  const Eigen::Isometry3d X_BG = X_BW * X_WG;
  // push along the tip (-Y of G1; the free rotation turns about it, so it stays fixed), lift along W z
  const Eigen::Vector3d tip_B = X_BG.linear() * Eigen::Vector3d(0, -1, 0);
  const Eigen::Vector3d up_B = X_BW.linear() * Eigen::Vector3d::UnitZ();

  kin::IkOptions ik = robot_.ik;
  ik.free_axis_G = robot_.reach.free_axis_G;
  ik.free_angle_rad = robot_.reach.free_angle_rad;
  ik.timeout_s = 0;  // reproducible: bounded by iterations, never by the clock
  kin::PathOptions push_path = robot_.path;
  push_path.length_m = robot_.reach.push_length_m;
  kin::PathOptions lift_path = robot_.path;
  lift_path.length_m = robot_.reach.lift_height_m;

  EntryResult res;
  tried_.clear();
  const int n_first = std::min<int>(first_seeds, static_cast<int>(seeds.size()));
  std::size_t next_seed = static_cast<std::size_t>(n_first);
  const int tries = 1 + (path_retries_ >= 0 ? path_retries_ : robot_.reach.path_retries);
  for (int t = 0; t < tries && !(res.push && res.grasp); ++t) {
    // first try: the nearest seeds plus restarts; later tries: the next seed, or a random start
    kin::IkOptions opt = ik;
    std::span<const Eigen::VectorXd> s = seeds.subspan(0, static_cast<std::size_t>(n_first));
    opt.restarts = restarts;
    if (t > 0) {
      if (next_seed < seeds.size()) {
        s = seeds.subspan(next_seed++, 1);
        opt.restarts = 0;
      } else {
        s = {};
        opt.restarts = 1;
      }
    }
    kin::IkResult r = kin::solveIk(robot_.chain, data_, X_BG, s, opt, rng);
    if (r.status != kin::IkStatus::Solved) {
      if (t == 0) break;  // unreachable with the full budget: give up on this entry
      continue;
    }
    // a retry that converged to a posture already tried would fail the same way: skip it
    const bool seen = std::any_of(tried_.begin(), tried_.end(), [&](const Eigen::VectorXd& q) {
      return (q - r.q).cwiseAbs().maxCoeff() < kSamePostureRad;
    });
    if (seen) continue;
    tried_.push_back(r.q);
    kin::forwardKinematics(robot_.chain, data_, r.q);
    if (kin::inCollision(robot_.chain, data_, robot_.collision)) {
      // the arm touches the table: repair the posture in the null space of the tool pose first
      if (robot_.reach.repair_rounds <= 0) continue;
      kin::RepairOptions ro;
      ro.max_rounds = robot_.reach.repair_rounds;
      const kin::IkResult fixed = kin::repairCollision(robot_.chain, data_, robot_.collision, X_BG, r, ik, ro);
      if (fixed.status != kin::IkStatus::Solved) continue;
      r = fixed;
    }
    if (!res.reachable) {
      res.reachable = true;
      res.q = r.q;
    }
    // a path from s.q, else (reach.reverse_paths) the same path found from its far end
    auto pathOk = [&](const kin::IkResult& s, const Eigen::Vector3d& dir, const kin::PathOptions& po) {
      if (kin::checkCartesianPath(robot_.chain, robot_.collision, data_, s.q, dir, po, robot_.ik, rng) ==
          kin::PathStatus::Ok)
        return true;
      return robot_.reach.reverse_paths &&
             kin::checkCartesianPathFromEnd(robot_.chain, robot_.collision, data_, s.q, dir, po, robot_.ik, rng) ==
                 kin::PathStatus::Ok;
    };
    auto checkPaths = [&](const kin::IkResult& s) {
      if (!res.push && pathOk(s, tip_B, push_path)) {
        res.push = true;
        res.q = s.q;
      }
      if (!res.grasp && pathOk(s, up_B, lift_path)) {
        res.grasp = true;
        if (!res.push) res.q = s.q;
      }
    };
    checkPaths(r);
    if (!(res.push && res.grasp) && robot_.reach.center_rounds > 0) {
      // a path failed: the same solution moved away from the joint limits in the null space of
      // the tool pose often has room for it (before spending a retry on another solution)
      kin::IkResult c = kin::centerPosture(robot_.chain, data_, X_BG, r, ik, robot_.reach.center_rounds);
      if (c.status != kin::IkStatus::Solved) continue;
      kin::forwardKinematics(robot_.chain, data_, c.q);
      if (kin::inCollision(robot_.chain, data_, robot_.collision)) {
        if (robot_.reach.repair_rounds <= 0) continue;
        kin::RepairOptions ro;
        ro.max_rounds = robot_.reach.repair_rounds;
        c = kin::repairCollision(robot_.chain, data_, robot_.collision, X_BG, c, ik, ro);
        if (c.status != kin::IkStatus::Solved) continue;
      }
      checkPaths(c);
    }
  }
  return res;
}

std::vector<Eigen::VectorXd> ProbeSeeds::seedsFor(int ori, const Eigen::Vector3d& p_W) const {
  std::vector<std::pair<double, const Eigen::VectorXd*>> order;
  for (const auto& [probe, q] : solutions[static_cast<std::size_t>(ori)])
    order.emplace_back((points_W[static_cast<std::size_t>(probe)] - p_W).squaredNorm(), &q);
  std::stable_sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Eigen::VectorXd> out;
  for (const auto& o : order) out.push_back(*o.second);
  return out;
}

ProbeSeeds solveProbes(const kin::Robot& robot, const ReachMap& grid, int restarts, int threads) {
  ProbeSeeds ps;
  // probe cells: the four quadrant centres at a low and a high level, and the grid centre
  const int qx[2] = {grid.nx / 4, (3 * grid.nx) / 4}, qy[2] = {grid.ny / 4, (3 * grid.ny) / 4};
  const int qz[2] = {grid.nz / 4, (3 * grid.nz) / 4};
  std::set<int> cells;
  for (int z : qz)
    for (int y : qy)
      for (int x : qx) cells.insert(grid.cellIndex(x, y, z));
  cells.insert(grid.cellIndex(grid.nx / 2, grid.ny / 2, grid.nz / 2));
  for (int c : cells) ps.points_W.push_back(grid.cellCenter(c));
  ps.solutions.resize(static_cast<std::size_t>(grid.orientations));
  std::vector<std::unique_ptr<EntrySolver>> solvers;
  threads = std::max(1, std::min(resolveThreads(threads), grid.orientations));
  for (int t = 0; t < threads; ++t) solvers.push_back(std::make_unique<EntrySolver>(robot));
  parallelFor(grid.orientations, threads, [&](int worker, int o) {
    for (std::size_t p = 0; p < ps.points_W.size(); ++p) {
      const EntryResult r = solvers[worker]->solve(ps.points_W[p], o, robot.home_seeds,
                                                   static_cast<int>(robot.home_seeds.size()), restarts,
                                                   entrySeed(robot.reach.seed ^ 0x70726f6265ull, static_cast<int>(p), o));
      if (r.reachable) ps.solutions[static_cast<std::size_t>(o)].emplace_back(static_cast<int>(p), r.q);
    }
  });
  return ps;
}

std::vector<EntryResult> solveCell(EntrySolver& solver, const kin::Robot& robot, const ProbeSeeds& probes,
                                   const ReachMap& grid, int cell) {
  const Eigen::Vector3d p_W = grid.cellCenter(cell);
  std::vector<EntryResult> rs(static_cast<std::size_t>(grid.orientations));
  solver.setPathRetries(-1);
  // forward pass: nearest probe solution, the previous orientation's solution, the next probes
  std::optional<Eigen::VectorXd> previous;
  for (int o = 0; o < grid.orientations; ++o) {
    std::vector<Eigen::VectorXd> seeds = probes.seedsFor(o, p_W);
    if (previous) seeds.insert(seeds.begin() + std::min<std::ptrdiff_t>(1, static_cast<std::ptrdiff_t>(seeds.size())), *previous);
    if (seeds.empty()) seeds = robot.home_seeds;
    rs[static_cast<std::size_t>(o)] = solver.solve(p_W, o, seeds, robot.reach.first_seeds, robot.reach.restarts,
                                                   entrySeed(robot.reach.seed, cell, o));
    if (rs[static_cast<std::size_t>(o)].reachable) previous = rs[static_cast<std::size_t>(o)].q;
  }
  if (!robot.reach.orientation_pass || grid.orientations != core::kNumOrientations) return rs;
  // backward pass: an entry lacking a bit that a yaw neighbour (+-30 deg about W z) has is
  // re-solved from the neighbours' postures (the forward pass only saw the previous one)
  solver.setPathRetries(0);
  for (int o = grid.orientations - 1; o >= 0; --o) {
    EntryResult& r = rs[static_cast<std::size_t>(o)];
    if (r.push && r.grasp) continue;
    std::vector<Eigen::VectorXd> seeds;
    for (int step : {1, -1}) {
      const EntryResult& nb = rs[static_cast<std::size_t>(core::rotateYaw(o, step))];
      if (nb.reachable && ((nb.push && !r.push) || (nb.grasp && !r.grasp))) seeds.push_back(nb.q);
    }
    if (seeds.empty()) continue;
    // not even IK-solved next to a solved neighbour: a few random restarts as well
    const int more = r.reachable ? 0 : robot.reach.pass_restarts;
    const EntryResult again = solver.solve(p_W, o, seeds, static_cast<int>(seeds.size()), more,
                                           entrySeed(robot.reach.seed ^ 0x6261636bull, cell, o));
    if (again.reachable && (!r.reachable || (again.push && !r.push))) r.q = again.q;
    r.reachable = r.reachable || again.reachable;
    r.push = r.push || again.push;
    r.grasp = r.grasp || again.grasp;
  }
  solver.setPathRetries(-1);
  return rs;
}

ReachMap buildReachMap(const kin::Robot& robot, const core::TableConfig& table, const BuildOptions& options) {
  if (options.shard_n < 1 || options.shard_k < 0 || options.shard_k >= options.shard_n)
    throw std::invalid_argument("shard " + std::to_string(options.shard_k) + "/" +
                                std::to_string(options.shard_n) + ": expected 0 <= K < N");
  ReachMap map = emptyMapFor(table);
  map.provenance.robot = robot.name;
  map.provenance.urdf_hash = robot.urdf_hash;
  map.provenance.config_hash = robot.config_hash;
  map.provenance.fingerprint = robot.fingerprint;
  map.provenance.shard_k = options.shard_k;
  map.provenance.shard_n = options.shard_n;
  map.provenance.created_utime = options.created_utime ? options.created_utime : core::creationUtime();
  std::vector<int> cells;
  for (int c = 0; c < map.cells(); ++c)
    if (c % options.shard_n == options.shard_k) cells.push_back(c);

  const int threads = resolveThreads(options.threads);
  const ProbeSeeds probes = solveProbes(robot, map, robot.reach.probe_restarts, threads);
  std::vector<std::unique_ptr<EntrySolver>> solvers;
  for (int t = 0; t < std::max(1, std::min<int>(threads, static_cast<int>(cells.size()))); ++t)
    solvers.push_back(std::make_unique<EntrySolver>(robot));
  core::Progress progress("reach map", static_cast<std::int64_t>(cells.size()) * map.orientations,
                          options.progress);
  parallelFor(static_cast<int>(cells.size()), static_cast<int>(solvers.size()), [&](int worker, int i) {
    const int cell = cells[i];
    const std::vector<EntryResult> rs = solveCell(*solvers[worker], robot, probes, map, cell);
    for (int o = 0; o < map.orientations; ++o) {
      map.push[map.entry(cell, o)] = rs[static_cast<std::size_t>(o)].push ? 1 : 0;
      map.grasp[map.entry(cell, o)] = rs[static_cast<std::size_t>(o)].grasp ? 1 : 0;
    }
    progress.advance(map.orientations);
    map.done[static_cast<std::size_t>(cell)] = 1;
  });
  progress.finish();
  return map;
}

void validateMap(const ReachMap& m, const std::string& source) {
  auto bad = [&](const std::string& what) { throw std::invalid_argument(source + ": " + what); };
  if (m.nx <= 0 || m.ny <= 0 || m.nz <= 0 || m.nx > 10000 || m.ny > 10000 || m.nz > 10000)
    bad("bad grid " + std::to_string(m.nx) + "x" + std::to_string(m.ny) + "x" + std::to_string(m.nz));
  if (m.orientations != core::kNumOrientations) bad("expected 72 orientations, got " + std::to_string(m.orientations));
  if (!(m.cell_size_m > 0) || !std::isfinite(m.cell_size_m)) bad("bad cell size");
  if (!m.origin_W.allFinite()) bad("bad origin");
  const std::size_t n = static_cast<std::size_t>(m.cells()) * m.orientations;
  if (m.push.size() != n || m.grasp.size() != n || m.done.size() != static_cast<std::size_t>(m.cells()))
    bad("entry arrays do not match the grid");
  for (std::size_t i = 0; i < n; ++i)
    if (m.push[i] > 1 || m.grasp[i] > 1) bad("entries must be 0 or 1");
  for (auto d : m.done)
    if (d > 1) bad("done flags must be 0 or 1");
  if (m.provenance.shard_n < 1 || m.provenance.shard_k < 0 || m.provenance.shard_k >= m.provenance.shard_n)
    bad("bad shard " + std::to_string(m.provenance.shard_k) + "/" + std::to_string(m.provenance.shard_n));
}

ReachMap mergeMaps(const std::vector<ReachMap>& shards) {
  if (shards.empty()) throw std::invalid_argument("merge: no maps given");
  const ReachMap& a = shards.front();
  ReachMap out = ReachMap::empty(a.nx, a.ny, a.nz, a.cell_size_m, a.origin_W);
  out.provenance = a.provenance;
  out.provenance.shard_k = 0;
  out.provenance.shard_n = 1;
  for (std::size_t s = 0; s < shards.size(); ++s) {
    const ReachMap& m = shards[s];
    const std::string name = "merge: map " + std::to_string(s + 1);
    if (m.nx != a.nx || m.ny != a.ny || m.nz != a.nz || m.orientations != a.orientations ||
        m.cell_size_m != a.cell_size_m || m.origin_W != a.origin_W)
      throw std::invalid_argument(name + " has a different grid than map 1");
    if (m.provenance.robot != a.provenance.robot || m.provenance.urdf_hash != a.provenance.urdf_hash ||
        m.provenance.config_hash != a.provenance.config_hash || m.provenance.fingerprint != a.provenance.fingerprint)
      throw std::invalid_argument(name + " comes from a different robot/URDF/config than map 1");
    out.provenance.created_utime = std::max(out.provenance.created_utime, m.provenance.created_utime);
    for (int c = 0; c < m.cells(); ++c) {
      if (!m.done[static_cast<std::size_t>(c)]) continue;
      if (out.done[static_cast<std::size_t>(c)])
        throw std::invalid_argument(name + " computes cell " + std::to_string(c) + " again");
      out.done[static_cast<std::size_t>(c)] = 1;
      for (int o = 0; o < m.orientations; ++o) {
        out.push[out.entry(c, o)] = m.push[m.entry(c, o)];
        out.grasp[out.entry(c, o)] = m.grasp[m.entry(c, o)];
      }
    }
  }
  int missing = 0, first = -1;
  for (int c = 0; c < out.cells(); ++c)
    if (!out.done[static_cast<std::size_t>(c)]) {
      if (first < 0) first = c;
      ++missing;
    }
  if (missing)
    throw std::invalid_argument("merge: " + std::to_string(missing) + " cells are in no shard (first: cell " +
                                std::to_string(first) + "); give every shard K/N");
  return out;
}

std::vector<LevelStats> levelStats(const ReachMap& m) {
  std::vector<LevelStats> out(static_cast<std::size_t>(m.nz));
  for (int iz = 0; iz < m.nz; ++iz) {
    LevelStats& s = out[static_cast<std::size_t>(iz)];
    s.level = iz;
    s.z_m = m.origin_W.z() + (iz + 0.5) * m.cell_size_m;
    for (int iy = 0; iy < m.ny; ++iy)
      for (int ix = 0; ix < m.nx; ++ix) {
        const int c = m.cellIndex(ix, iy, iz);
        if (!m.done[static_cast<std::size_t>(c)]) continue;
        ++s.cells;
        const int p = m.pushCount(c);
        s.push += p;
        s.grasp += m.graspCount(c);
        s.push_cells += p > 0;
      }
  }
  return out;
}

std::vector<int> orientationPushCounts(const ReachMap& m) {
  std::vector<int> out(static_cast<std::size_t>(m.orientations), 0);
  for (int c = 0; c < m.cells(); ++c)
    for (int o = 0; o < m.orientations; ++o) out[static_cast<std::size_t>(o)] += m.push[m.entry(c, o)] != 0;
  return out;
}

std::vector<int> orientationGraspCounts(const ReachMap& m) {
  std::vector<int> out(static_cast<std::size_t>(m.orientations), 0);
  for (int c = 0; c < m.cells(); ++c)
    for (int o = 0; o < m.orientations; ++o) out[static_cast<std::size_t>(o)] += m.grasp[m.entry(c, o)] != 0;
  return out;
}

VerifyResult verifyMap(const ReachMap& map, const kin::Robot& robot, int samples, std::uint64_t seed,
                       int restarts, int path_retries, int threads, bool progress_on) {
  // sample computed entries without replacement, reproducibly
  std::vector<std::pair<int, int>> all;
  for (int c = 0; c < map.cells(); ++c)
    if (map.done[static_cast<std::size_t>(c)])
      for (int o = 0; o < map.orientations; ++o) all.emplace_back(c, o);
  std::mt19937_64 rng(seed);
  const int n = std::min<int>(samples, static_cast<int>(all.size()));
  for (int i = 0; i < n; ++i) {
    const int j = i + static_cast<int>(rng() % static_cast<std::uint64_t>(all.size() - i));
    std::swap(all[i], all[j]);
  }
  threads = resolveThreads(threads);
  // the thorough search is a superset of the builder's: first the builder's exact search of the
  // sampled entry's cell (its probes, passes and random streams), then for an entry it left
  // (partly) false, the thorough probe seeds (solved with `restarts` restarts), the home seeds and
  // the builder's postures, many random restarts and path retries
  const ProbeSeeds builder_probes = solveProbes(robot, map, robot.reach.probe_restarts, threads);
  const ProbeSeeds probes = solveProbes(robot, map, restarts, threads);
  std::map<int, std::vector<int>> by_cell;  // cell -> sample indices
  for (int i = 0; i < n; ++i) by_cell[all[static_cast<std::size_t>(i)].first].push_back(i);
  std::vector<std::pair<int, std::vector<int>>> groups(by_cell.begin(), by_cell.end());
  std::vector<std::unique_ptr<EntrySolver>> solvers;
  for (int t = 0; t < std::max(1, std::min(threads, static_cast<int>(groups.size()))); ++t)
    solvers.push_back(std::make_unique<EntrySolver>(robot));
  std::vector<int> verdict(static_cast<std::size_t>(n), 0);  // 0 agree, 1 map true/thorough false, 2 other way
  core::Progress progress("verify", n, progress_on);
  parallelFor(static_cast<int>(groups.size()), static_cast<int>(solvers.size()), [&](int worker, int g) {
    const int c = groups[static_cast<std::size_t>(g)].first;
    EntrySolver& solver = *solvers[worker];
    const std::vector<EntryResult> built = solveCell(solver, robot, builder_probes, map, c);
    const Eigen::Vector3d p_W = map.cellCenter(c);
    for (int i : groups[static_cast<std::size_t>(g)].second) {
      const int o = all[static_cast<std::size_t>(i)].second;
      EntryResult r = built[static_cast<std::size_t>(o)];
      if (!(r.push && r.grasp)) {
        std::vector<Eigen::VectorXd> seeds = probes.seedsFor(o, p_W);
        seeds.insert(seeds.end(), robot.home_seeds.begin(), robot.home_seeds.end());
        for (int step : {0, -1, 1}) {
          const EntryResult& nb = built[static_cast<std::size_t>(core::rotateYaw(o, step))];
          if (nb.reachable) seeds.push_back(nb.q);
        }
        solver.setPathRetries(path_retries + static_cast<int>(seeds.size()));
        const EntryResult t = solver.solve(p_W, o, seeds, std::min<int>(2, static_cast<int>(seeds.size())),
                                           restarts, entrySeed(seed + 1, c, o));
        r.push = r.push || t.push;
        r.grasp = r.grasp || t.grasp;
      }
      const bool mp = map.push[map.entry(c, o)] != 0, mg = map.grasp[map.entry(c, o)] != 0;
      if (mp == r.push && mg == r.grasp) verdict[static_cast<std::size_t>(i)] = 0;
      else if ((mp && !r.push) || (mg && !r.grasp)) verdict[static_cast<std::size_t>(i)] = 1;
      else verdict[static_cast<std::size_t>(i)] = 2;
      progress.advance();
    }
  });
  progress.finish();
  VerifyResult v;
  v.checked = n;
  for (int x : verdict) {
    v.agree += x == 0;
    v.map_true_thorough_false += x == 1;
    v.map_false_thorough_true += x == 2;
  }
  v.agreement = n ? static_cast<double>(v.agree) / n : 1.0;
  return v;
}

std::string checkMapRobot(const ReachMap& map, const core::Config& config, const std::string& source, bool allow) {
  if (map.provenance.robot == "ubiquitous") return "";
  const kin::Robot robot = kin::loadRobot(config.robot_file, config.table);  // also refuses a typo in robot.yaml
  const std::string bad = robotMismatch(map, robot.name, robot.fingerprint);
  if (bad.empty()) return "";
  if (!allow) throw std::invalid_argument(source + ": " + bad);
  return source + ": " + bad;
}

}  // namespace pushgrasp::reachability
