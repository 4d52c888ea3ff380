// pushgrasp-reach: builds and inspects the pushability and graspability maps of the robot
// (paper section II-A, III-A1, V-B), and checks its kinematics by hand (fk, ik, benchmarks).
#include "bench.hpp"
#include "map_io.hpp"
#include "robot_info.hpp"

#include "pushgrasp/app/cli.hpp"
#include "pushgrasp/core/config.hpp"
#include "pushgrasp/core/orientation.hpp"
#include "pushgrasp/core/util.hpp"
#include "pushgrasp/kinematics/robot.hpp"
#include "pushgrasp/reachability/builder.hpp"

#if PUSHGRASP_HAVE_MESSAGING
#include "pushgrasp/messaging/bus.hpp"
#include "pushgrasp/messaging/channels.hpp"
#include "pushgrasp/messaging/convert.hpp"
#endif

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <optional>
#include <thread>

namespace fs = std::filesystem;
using namespace pushgrasp;
using nlohmann::json;

namespace {

int map_cells(const nlohmann::json& row) { return row["cells"].get<int>(); }

constexpr double kPaperSeconds = 5 * 3600 + 7 * 60;  // section V-B: 5 h 7 min with MoveIt!
constexpr double kDeg = M_PI / 180.0;

struct Loaded {
  core::Config config;
  kinematics::Robot robot;
};

Loaded loadAll(const app::GlobalOptions& g) {
  Loaded l{core::loadConfig(g.configPath()), {}};
  l.robot = kinematics::loadRobot(l.config.robot_file, l.config.table);
  if (g.seed) l.robot.reach.seed = *g.seed;
  return l;
}

std::vector<double> numbersOf(const std::string& text, const std::string& what, std::size_t count) {
  const auto v = core::parseNumbers(text, what);
  if (count && v.size() != count)
    throw std::invalid_argument(what + ": expected " + std::to_string(count) + " numbers, got " +
                                std::to_string(v.size()) + " in '" + text + "'");
  return v;
}

std::string timeText(std::int64_t utime) {
  if (utime <= 0) return "unknown";
  const std::time_t t = static_cast<std::time_t>(utime / 1000000);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&t));
  return buf;
}

fs::path shardPath(const fs::path& out, const core::Shard& s) {
  if (s.n == 1) return out;
  fs::path p = out;
  p.replace_filename(out.stem().string() + ".shard" + std::to_string(s.k) + "of" + std::to_string(s.n) +
                     out.extension().string());
  return p;
}

long countOnes(const std::vector<std::uint8_t>& v) {
  long n = 0;
  for (auto b : v) n += b != 0;
  return n;
}

json mapSummary(const reachability::ReachMap& m) {
  long done = countOnes(m.done);
  return {{"cells", m.cells()}, {"cells_done", done}, {"orientations", m.orientations},
          {"push", countOnes(m.push)}, {"grasp", countOnes(m.grasp)}};
}

void publishMap(const reachability::ReachMap& map, const std::string& url) {
#if PUSHGRASP_HAVE_MESSAGING
  messaging::Bus bus(url);
  bus.publish(messaging::kChannelReachMap, messaging::toMsg(map));
#else
  (void)map;
  (void)url;
  throw std::invalid_argument("--publish: this build has no libs/messaging (LCM); write a file and publish it later");
#endif
}

}  // namespace

int main(int argc, char** argv) {
  return core::guardedMain([&]() -> int {
    CLI::App app{"pushgrasp-reach: pushability and graspability maps of the robot arm (paper sections "
                 "II-A, III-A1, V-B), and by-hand checks of its kinematics."};
    app::GlobalOptions g;
    app::addGlobalOptions(app, g);
    app.require_subcommand(1);
    app.footer(
        "Examples:\n"
        "  pushgrasp-reach build                      # default map -> <data_dir>/iCubLisboa01.pgmap (<robot name>.pgmap), all cores\n"
        "  pushgrasp-reach build --shard 0/2 --out m.pgmap   # half the cells -> m.shard0of2.pgmap\n"
        "  pushgrasp-reach build --shard 1/2 --out m.pgmap   # the other half -> m.shard1of2.pgmap\n"
        "  pushgrasp-reach merge --out m.pgmap m.shard0of2.pgmap m.shard1of2.pgmap\n"
        "  pushgrasp-reach build --ubiquitous --out all.pgmap   # the all-true map of fig. 10(b)\n"
        "  pushgrasp-reach info build/data/iCubLisboa01.pgmap\n"
        "  pushgrasp-reach robot                      # chain, collision shapes and their source, self-collision pairs\n"
        "  pushgrasp-reach fk --joints 0,0,0,-0.5,0.5,0,1,0,0,0 --json\n"
        "  pushgrasp-reach ik --position -0.35,0.21,0.05 --rpy 1.34,-1.28,-1.56 --json   # the fk example's tool pose\n"
        "  pushgrasp-reach bench-ik --samples 10000 ; pushgrasp-reach bench-build --json\n"
        "  pushgrasp-reach --json --config config/pushgrasp.yaml info build/data/iCubLisboa01.pgmap   # globals on either side\n"
        "Global options (--config, --json, --quiet/--no-progress, --lcm-url, --seed) go before or after the\n"
        "subcommand. --seed: the map's base seed (default: reach.seed of robot.yaml; another seed makes another\n"
        "map, its config hash says so), the IK restarts of ik and bench-ik (default 1), verify's sample (default 7).\n"
        "--lcm-url: where build --publish sends the map. --quiet: no progress bar (build, verify).\n"
        "Exit codes: 0 done, 1 task failed (IK not solved, verify below 99.5 %), 2 bad input.");

    int threads = 0;  // 0: every core
    const auto addThreads = [&threads](CLI::App* sub) {
      sub->add_option("--threads", threads, "worker threads, 1..1024 (default: all cores; the result does not depend on it)")
          ->check(core::threadsProblem);
    };

    // build
    auto* build = app.add_subcommand("build", "build the push and grasp map (or one shard) and write it");
    std::string out, shard_text = "0/1";
    bool publish = false, ubiquitous = false;
    build->add_option("--out", out, "output .pgmap (default: map_file of the config; shards get .shardKofN)");
    addThreads(build);
    build->add_option("--shard", shard_text, "K/N: compute only cells with cell % N == K (0 <= K < N)");
    build->add_flag("--publish", publish, "also publish the map on PUSHGRASP_REACH_MAP (to --lcm-url)");
    build->add_flag("--ubiquitous", ubiquitous, "write the all-true map of an ubiquitous manipulator (fig. 10(b))");
    build->footer("Example: pushgrasp-reach build --threads 2 --out build/data/iCubLisboa01.pgmap");

    // merge
    auto* merge = app.add_subcommand("merge", "join shard files into one map (identical to a one-machine build)");
    std::vector<std::string> inputs;
    merge->add_option("--out", out, "merged .pgmap")->required();
    merge->add_option("shards", inputs, "shard files")->required();
    merge->footer("Example: pushgrasp-reach merge --out m.pgmap m.shard0of2.pgmap m.shard1of2.pgmap");

    // info
    auto* info = app.add_subcommand("info", "print a map's grid, counts per level and orientation, provenance");
    std::string map_file;
    info->add_option("file", map_file, "a .pgmap")->required();
    info->footer("Example: pushgrasp-reach info build/data/iCubLisboa01.pgmap --json");

    // fk
    auto* fk = app.add_subcommand("fk", "forward kinematics of the chain in its base frame (root_link)");
    std::string joints_text, frame;
    bool degrees = false;
    fk->add_option("--joints", joints_text, "q1,...,qn in chain order (rad, or deg with --deg)")->required();
    fk->add_option("--frame", frame, "any link of the chain (default: the tool frame G1)");
    fk->add_flag("--deg", degrees, "joints in degrees");
    fk->footer("Example: pushgrasp-reach fk --joints 0,0,0,-30,30,0,60,0,0,0 --deg --frame r_elbow_1 --json\n"
               "Output: {\"frame\", \"position\": [x,y,z] m, \"quaternion\": [w,x,y,z]} in the base frame.");

    // ik
    auto* ik = app.add_subcommand("ik", "inverse kinematics of the tool frame for one pose");
    std::string position_text, rpy_text, seed_text;
    bool in_world = false;
    double free_deg = 0;
    ik->add_option("--position", position_text, "x,y,z of the tool in m (base frame, or W with --world)")->required();
    ik->add_option("--rpy", rpy_text, "fixed-XYZ angles r,p,y of the tool (rad, or deg with --deg)")->required();
    ik->add_flag("--deg", degrees, "angles in degrees");
    ik->add_flag("--world", in_world, "the pose is in the table frame W instead of the chain base");
    ik->add_option("--free-deg", free_deg, "free rotation about the tool's push axis, +- degrees (0..180)")
        ->check(CLI::Range(0.0, 180.0))->capture_default_str();
    ik->add_option("--initial", seed_text, "initial joints q1,...,qn (rad; default: mid limits)");
    ik->footer("Example: pushgrasp-reach ik --world --position 0.1,0.15,0.05 --rpy 90,0,90 --deg --json\n"
               "Output: {\"status\", \"joints\", \"position_error_m\", \"orientation_error_rad\", ...}; exit 1 when not solved.");

    // bench-ik
    auto* bik = app.add_subcommand("bench-ik", "IK speed and success: ours next to KDL's LMA and NR_JL");
    int samples = 10000;
    double timeout_ms = 5;
    bik->add_option("--samples", samples, "random reachable poses (1..10000000)")
        ->check(CLI::Range(1, 10000000))->capture_default_str();
    bik->add_option("--timeout-ms", timeout_ms, "per-solve budget, ms (0.01..60000)")
        ->check(CLI::Range(0.01, 60000.0))->capture_default_str();
    bik->footer("Example: pushgrasp-reach bench-ik --samples 10000 --json\n"
                "Each solver gets its own best protocol: the mid-limits seed, then random restarts until its\n"
                "own convergence test passes within the joint limits or the budget (--timeout-ms) is spent.\n"
                "Targets: >= 99.9 % success, mean <= 0.1 ms (tolerance 1e-5).");

    // bench-build
    auto* bbuild = app.add_subcommand("bench-build", "time the default 600-cell x 72 push+grasp build");
    addThreads(bbuild);
    std::string reference, bench_shard = "0/1";
    bbuild->add_option("--reference", reference, "also build this robot section (a robot.yaml) beside the configured one");
    bbuild->add_option("--shard", bench_shard, "K/N: time only the cells with cell % N == K (what one of N cluster "
                                               "tasks builds; the speedup is against that part of the paper's time)")
        ->capture_default_str();
    bbuild->footer("Example: pushgrasp-reach bench-build --reference config/robots/icub_hand_capsules.yaml --json\n"
                   "         pushgrasp-reach bench-build --shard 0/6 --json   # one sixth of the cells, in seconds\n"
                   "Rows: the configured robot; the same without self-collision (its push/grasp minus the first\n"
                   "row's = entries rejected by self-collision); the reference. Paper: 18,420 s; target <= 5 s on 2 cores.");

    // verify
    auto* verify = app.add_subcommand("verify", "re-solve a random sample of entries thoroughly, print agreement");
    int restarts = 40, path_retries = 10;
    int verify_samples = 1000;
    verify->add_option("file", map_file, "a .pgmap")->required();
    verify->add_option("--samples", verify_samples, "entries to re-check (1..10000000)")
        ->check(CLI::Range(1, 10000000))->capture_default_str();
    verify->add_option("--restarts", restarts, "IK restarts of the thorough solver (0..100000)")
        ->check(CLI::Range(0, 100000))->capture_default_str();
    verify->add_option("--path-retries", path_retries, "further IK solutions tried when a path fails (0..100000)")
        ->check(CLI::Range(0, 100000))->capture_default_str();
    addThreads(verify);
    verify->footer("Example: pushgrasp-reach verify build/data/iCubLisboa01.pgmap --samples 2000 --json (target >= 99.5 %)");

    // robot
    auto* robot_cmd = app.add_subcommand("robot", "print the chain, collision shapes per link, self-collision pairs, tool frame");
    robot_cmd->footer("Example: pushgrasp-reach robot --json | python3 -m json.tool\n"
                      "Shows where each shape came from (urdf_primitive, urdf_mesh with its file, extra) and the\n"
                      "capsules fitted around it; the self-collision pairs with their reason (adjacent, never,\n"
                      "always, srdf: not checked; checked).");

    if (const auto code = app::parseCommandLine(app, argc, argv)) return *code;

    if (*build) {
      const core::Shard shard = app::fromFlag("--shard", shard_text, [](const std::string& t) { return core::parseShard(t); });
      const core::Config cfg = core::loadConfig(g.configPath());
      reachability::ReachMap map;
      const auto t0 = std::chrono::steady_clock::now();
      if (ubiquitous) {
        const core::TableConfig& t = cfg.table;
        map = reachability::ReachMap::ubiquitous(t.nx(), t.ny(), t.nz(), t.cell_size_m, Eigen::Vector3d::Zero());
        map.provenance.config_hash = core::hashHex("ubiquitous");
        map.provenance.created_utime = core::creationUtime();
      } else {
        kinematics::Robot robot = kinematics::loadRobot(cfg.robot_file, cfg.table);
        if (g.seed && *g.seed != robot.reach.seed) {
          // a seed other than robot.yaml's makes another map: its config hash says so, and merge
          // refuses to join shards built with different seeds
          robot.reach.seed = *g.seed;
          robot.config_hash = core::hashHex(robot.config_hash + "\nreach.seed " + std::to_string(*g.seed));
        }
        reachability::BuildOptions opt;
        opt.threads = threads;
        opt.shard_k = shard.k;
        opt.shard_n = shard.n;
        opt.progress = !g.quiet && !g.json;
        map = reachability::buildReachMap(robot, cfg.table, opt);
      }
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const fs::path file = shardPath(out.empty() ? cfg.map_file : fs::path(out), shard);
      reach_app::saveReachMap(file, map);
      if (publish) publishMap(map, g.lcmUrl());
      json j = mapSummary(map);
      j["file"] = file.string();
      j["seconds"] = seconds;
      j["shard"] = std::to_string(shard.k) + "/" + std::to_string(shard.n);
      if (g.json) {
        std::cout << j.dump() << "\n";
      } else {
        std::printf("wrote %s: %ld of %d cells, %ld pushable and %ld graspable entries, %.2f s\n",
                    file.string().c_str(), static_cast<long>(j["cells_done"]), map.cells(),
                    static_cast<long>(j["push"]), static_cast<long>(j["grasp"]), seconds);
      }
      return 0;
    }

    if (*merge) {
      std::vector<reachability::ReachMap> shards;
      for (const auto& f : inputs) shards.push_back(reach_app::loadReachMap(f));
      const reachability::ReachMap map = reachability::mergeMaps(shards);
      reach_app::saveReachMap(out, map);
      json j = mapSummary(map);
      j["file"] = out;
      j["shards"] = inputs.size();
      if (g.json) std::cout << j.dump() << "\n";
      else std::printf("wrote %s from %zu shards: %ld pushable and %ld graspable entries\n", out.c_str(),
                       inputs.size(), static_cast<long>(j["push"]), static_cast<long>(j["grasp"]));
      return 0;
    }

    if (*info) {
      const reachability::ReachMap map = reach_app::loadReachMap(map_file);
      const auto levels = reachability::levelStats(map);
      const auto po = reachability::orientationPushCounts(map), go = reachability::orientationGraspCounts(map);
      json j = mapSummary(map);
      j["file"] = map_file;
      j["grid"] = {map.nx, map.ny, map.nz};
      j["cell_size_m"] = map.cell_size_m;
      j["origin_W"] = {map.origin_W.x(), map.origin_W.y(), map.origin_W.z()};
      j["provenance"] = {{"robot", map.provenance.robot}, {"urdf_hash", map.provenance.urdf_hash},
                         {"config_hash", map.provenance.config_hash},
                         {"fingerprint", map.provenance.fingerprint},
                         {"created_utime", map.provenance.created_utime},
                         {"created", timeText(map.provenance.created_utime)},
                         {"shard", std::to_string(map.provenance.shard_k) + "/" + std::to_string(map.provenance.shard_n)}};
      json lv = json::array();
      for (const auto& s : levels)
        lv.push_back({{"level", s.level}, {"z_m", s.z_m}, {"cells", s.cells}, {"push", s.push},
                      {"grasp", s.grasp}, {"push_cells", s.push_cells}});
      j["levels"] = lv;
      j["orientation_push"] = po;
      j["orientation_grasp"] = go;
      if (g.json) {
        std::cout << j.dump() << "\n";
        return 0;
      }
      std::printf("%s\n  grid %d x %d x %d cells of %.3f m from (%.3f, %.3f, %.3f), %d orientations, %ld/%d cells computed\n",
                  map_file.c_str(), map.nx, map.ny, map.nz, map.cell_size_m, map.origin_W.x(), map.origin_W.y(),
                  map.origin_W.z(), map.orientations, static_cast<long>(j["cells_done"]), map.cells());
      std::printf("  robot %s (fingerprint %s), URDF %s, config %s, created %s, shard %d/%d\n",
                  map.provenance.robot.c_str(), map.provenance.fingerprint.empty() ? "none" : map.provenance.fingerprint.c_str(),
                  map.provenance.urdf_hash.c_str(), map.provenance.config_hash.c_str(),
                  timeText(map.provenance.created_utime).c_str(), map.provenance.shard_k, map.provenance.shard_n);
      std::printf("  level  z [m]  cells  push entries  grasp entries  cells with a push\n");
      for (const auto& s : levels)
        std::printf("  %5d  %5.3f  %5d  %12ld  %13ld  %17d\n", s.level, s.z_m, s.cells, s.push, s.grasp, s.push_cells);
      std::printf("  pushable cells per orientation (0..71):\n   ");
      for (int o = 0; o < map.orientations; ++o) std::printf("%4d%s", po[o], o % 12 == 11 ? "\n   " : "");
      std::printf("graspable cells per orientation (0..71):\n   ");
      for (int o = 0; o < map.orientations; ++o) std::printf("%4d%s", go[o], o % 12 == 11 ? "\n   " : "");
      std::printf("\n");
      return 0;
    }

    if (*robot_cmd) {
      const Loaded l = loadAll(g);
      if (g.json) std::cout << reach_app::robotJson(l.robot).dump() << "\n";
      else std::cout << reach_app::robotText(l.robot);
      return 0;
    }

    if (*fk) {
      const Loaded l = loadAll(g);
      const kinematics::ChainModel& m = l.robot.chain;
      auto q = numbersOf(joints_text, "--joints", static_cast<std::size_t>(m.dof()));
      Eigen::VectorXd qv(m.dof());
      for (int i = 0; i < m.dof(); ++i) qv[i] = q[i] * (degrees ? kDeg : 1.0);
      kinematics::ChainData d(m);
      kinematics::forwardKinematics(m, d, qv);
      Eigen::Isometry3d X = d.X_B_G;
      std::string name = "tool";
      if (!frame.empty()) {
        const int li = m.linkIndex(frame);
        if (li < 0) {
          std::string names;
          for (const auto& lk : m.links) names += " " + lk.name;
          throw std::invalid_argument("--frame: '" + frame + "' is not a link of the chain (links:" + names + ")");
        }
        X = kinematics::linkPose(m, d, li);
        name = frame;
      }
      const Eigen::Quaterniond qt(X.linear());
      const Eigen::Vector3d p = X.translation();
      if (g.json) {
        std::cout << json{{"frame", name}, {"base", m.base_link}, {"position", {p.x(), p.y(), p.z()}},
                          {"quaternion", {qt.w(), qt.x(), qt.y(), qt.z()}}}.dump() << "\n";
      } else {
        std::printf("%s in %s: position [%.6f, %.6f, %.6f] m, quaternion [w %.6f, x %.6f, y %.6f, z %.6f]\n",
                    name.c_str(), m.base_link.c_str(), p.x(), p.y(), p.z(), qt.w(), qt.x(), qt.y(), qt.z());
      }
      return 0;
    }

    if (*ik) {
      Loaded l = loadAll(g);
      const kinematics::ChainModel& m = l.robot.chain;
      const auto p = numbersOf(position_text, "--position", 3);
      const auto r = numbersOf(rpy_text, "--rpy", 3);
      const double s = degrees ? kDeg : 1.0;
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
      X.linear() = core::fixedXYZ({r[0] * s, r[1] * s, r[2] * s});
      if (in_world) X = l.robot.X_W_B.inverse() * X;
      std::vector<Eigen::VectorXd> seeds = l.robot.home_seeds;
      if (!seed_text.empty()) {
        const auto q0 = numbersOf(seed_text, "--initial", static_cast<std::size_t>(m.dof()));
        seeds.insert(seeds.begin(), Eigen::Map<const Eigen::VectorXd>(q0.data(), m.dof()));
      }
      kinematics::IkOptions opt = l.robot.ik;
      opt.free_angle_rad = free_deg * kDeg;
      opt.free_axis_G = l.robot.reach.free_axis_G;
      kinematics::ChainData d(m);
      std::mt19937_64 rng(g.seedOr(1));
      const auto t0 = std::chrono::steady_clock::now();
      const kinematics::IkResult res = kinematics::solveIk(m, d, X, seeds, opt, rng);
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      bool collision = false;
      if (res.status == kinematics::IkStatus::Solved) {
        kinematics::forwardKinematics(m, d, res.q);
        collision = kinematics::firstCollision(m, d, l.robot.collision) >= 0;
      }
      std::vector<double> qj(res.q.data(), res.q.data() + res.q.size());
      if (g.json) {
        std::cout << json{{"status", kinematics::statusName(res.status)}, {"joints", qj},
                          {"joint_names", m.jointNames()}, {"position_error_m", res.position_error_m},
                          {"orientation_error_rad", res.orientation_error_rad},
                          {"free_angle_rad", res.free_angle_rad}, {"table_collision", collision},
                          {"attempts", res.attempts}, {"iterations", res.iterations}, {"ms", ms}}.dump()
                  << "\n";
      } else {
        std::printf("%s after %d attempts (%.3f ms): position error %.3g m, orientation error %.3g rad%s\n",
                    kinematics::statusName(res.status).c_str(), res.attempts, ms, res.position_error_m,
                    res.orientation_error_rad, collision ? ", arm touches the table" : "");
        for (int i = 0; i < m.dof(); ++i)
          std::printf("  %-18s % .6f rad (% 8.3f deg)\n", m.joints[i].name.c_str(), res.q[i], res.q[i] / kDeg);
      }
      return res.status == kinematics::IkStatus::Solved ? 0 : 1;
    }

    if (*bik) {
      const Loaded l = loadAll(g);
      const auto stats = reach_app::benchIk(l.robot, samples, g.seedOr(1), timeout_ms * 1e-3, true);
      if (g.json) {
        json s = json::array();
        for (const auto& st : stats)
          s.push_back({{"name", st.name}, {"success_rate", st.success_rate()}, {"mean_ms", st.mean_ms},
                       {"median_ms", st.median_ms}, {"fk_checked_rate", samples ? double(st.fk_checked) / samples : 0.0},
                       {"protocol", st.protocol}});
        std::cout << json{{"samples", samples}, {"dof", l.robot.chain.dof()}, {"solvers", s}}.dump() << "\n";
      } else {
        std::printf("IK of %d random reachable poses of %s (%d joints), tolerance 1e-5, budget %.1f ms per pose\n"
                    "(times: CPU time of the solving thread)\n",
                    samples, l.robot.name.c_str(), l.robot.chain.dof(), timeout_ms);
        std::printf("  %-10s  %9s  %10s  %9s  %9s\n", "solver", "success", "FK-checked", "mean ms", "median ms");
        for (const auto& st : stats)
          std::printf("  %-10s  %8.3f%%  %9.3f%%  %9.4f  %9.4f\n", st.name.c_str(), 100 * st.success_rate(),
                      samples ? 100.0 * st.fk_checked / samples : 0.0, st.mean_ms, st.median_ms);
        std::printf("protocols:\n");
        for (const auto& st : stats) std::printf("  %-10s  %s\n", st.name.c_str(), st.protocol.c_str());
      }
      return 0;
    }

    if (*bbuild) {
      const Loaded l = loadAll(g);
      reachability::BuildOptions opt;
      opt.threads = threads;
      opt.progress = false;
      const core::Shard shard =
          app::fromFlag("--shard", bench_shard, [](const std::string& t) { return core::parseShard(t); });
      opt.shard_k = shard.k;
      opt.shard_n = shard.n;
      const int used = threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
      // one row per robot model, built one after the other in this run
      struct Row {
        std::string name;
        kinematics::Robot robot;
      };
      std::vector<Row> rows;
      rows.push_back({"configured", l.robot});
      if (l.robot.collision.self_collision) {
        kinematics::Robot no_self = l.robot;
        no_self.collision.self_collision = false;
        rows.push_back({"no_self_collision", no_self});
      }
      if (!reference.empty()) {
        kinematics::Robot ref = kinematics::loadRobot(reference, l.config.table);
        if (g.seed) ref.reach.seed = *g.seed;
        rows.push_back({"reference", ref});
      }
      json out = json::array();
      for (const Row& row : rows) {
        const auto t0 = std::chrono::steady_clock::now();
        const std::clock_t c0 = std::clock();
        const reachability::ReachMap map = reachability::buildReachMap(row.robot, l.config.table, opt);
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        // CPU time of all threads: on a shared machine it shows what an idle one would take
        const double cpu_seconds = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
        // the paper's time for the same part of the grid (its build covered every cell)
        const long done = countOnes(map.done);
        const double paper = kPaperSeconds * static_cast<double>(done) / map.cells();
        out.push_back({{"model", row.name}, {"cells", map.cells()}, {"cells_done", done},
                       {"shard", std::to_string(shard.k) + "/" + std::to_string(shard.n)},
                       {"orientations", map.orientations}, {"seconds", seconds}, {"cpu_seconds", cpu_seconds},
                       {"paper_seconds", paper}, {"speedup", paper / seconds}, {"threads", used}, {"push", countOnes(map.push)},
                       {"grasp", countOnes(map.grasp)}, {"shapes", row.robot.collision.shapes.size()},
                       {"capsules", row.robot.collision.capsules.size()},
                       {"self_collision", row.robot.collision.self_collision}});
      }
      json first = out[0];
      if (rows.size() > 1 && rows[1].name == "no_self_collision") {
        first["self_collision_rejected_push"] = out[1]["push"].get<long>() - out[0]["push"].get<long>();
        first["self_collision_rejected_grasp"] = out[1]["grasp"].get<long>() - out[0]["grasp"].get<long>();
      }
      if (g.json) {
        first["rows"] = out;
        std::cout << first.dump() << "\n";
      } else {
        std::printf("built %ld of %d cells (shard %s) x %d orientations (push + grasp) on %d threads; paper: %.0f s\n",
                    out[0]["cells_done"].get<long>(), map_cells(out[0]), out[0]["shard"].get<std::string>().c_str(),
                    out[0]["orientations"].get<int>(), used, out[0]["paper_seconds"].get<double>());
        std::printf("  %-18s  %8s  %8s  %6s  %6s  %6s  %8s\n", "model", "wall s", "CPU s", "push", "grasp", "shapes", "capsules");
        for (const auto& r : out)
          std::printf("  %-18s  %8.2f  %8.2f  %6ld  %6ld  %6zu  %8zu\n", r["model"].get<std::string>().c_str(),
                      r["seconds"].get<double>(), r["cpu_seconds"].get<double>(), r["push"].get<long>(),
                      r["grasp"].get<long>(), r["shapes"].get<std::size_t>(), r["capsules"].get<std::size_t>());
        if (first.contains("self_collision_rejected_push"))
          std::printf("  entries rejected by self-collision: %ld push, %ld grasp\n",
                      first["self_collision_rejected_push"].get<long>(), first["self_collision_rejected_grasp"].get<long>());
      }
      return 0;
    }

    if (*verify) {
      const Loaded l = loadAll(g);
      const reachability::ReachMap map = reach_app::loadReachMap(map_file);
      if (map.provenance.robot == "ubiquitous")
        throw std::invalid_argument(map_file + ": an ubiquitous map has no robot to verify against");
      if (map.provenance.urdf_hash != l.robot.urdf_hash)
        throw std::invalid_argument(map_file + ": built from another URDF (hash " + map.provenance.urdf_hash +
                                    ", config has " + l.robot.urdf_hash + ")");
      const auto v = reachability::verifyMap(map, l.robot, verify_samples, g.seedOr(7), restarts, path_retries,
                                                threads, !g.json && !g.quiet);
      if (g.json) {
        std::cout << json{{"checked", v.checked}, {"agreement", v.agreement}, {"agree", v.agree},
                          {"map_true_thorough_false", v.map_true_thorough_false},
                          {"map_false_thorough_true", v.map_false_thorough_true}}.dump() << "\n";
      } else {
        std::printf("checked %d entries with %d restarts: agreement %.2f%% (map claims rejected: %d, missed: %d)\n",
                    v.checked, restarts, 100 * v.agreement, v.map_true_thorough_false, v.map_false_thorough_true);
      }
      return v.agreement >= 0.995 ? 0 : 1;
    }
    return 2;
  });
}
