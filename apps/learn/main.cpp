// pushgrasp-learn: learns push and grasp transition models of the object classes from simulated
// trials in Bullet or ODE (paper sections III-A2, III-A3, V-A), and inspects, compares and merges
// model files.

#include "pushgrasp/learning/compare.hpp"
#include "model_store.hpp"
#include "serve.hpp"
#include "pushgrasp/app/cli.hpp"
#include "pushgrasp/execution/world_model.hpp"
#include "pushgrasp/execution/worlds.hpp"
#include "pushgrasp/messaging/bus.hpp"

#include "pushgrasp/core/config.hpp"
#include "pushgrasp/core/orientation.hpp"
#include "pushgrasp/core/util.hpp"
#include "pushgrasp/physics/runner.hpp"
#include "pushgrasp/physics/settings.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace pg = pushgrasp;
using nlohmann::json;

namespace {

struct Common {
  std::string config;
  std::uint64_t seed = 1;
  bool json = false;
  bool quiet = false;
};

struct LearnArgs {
  std::string cls, dims, engine, out, shard = "0/1", world;  // world: empty (the learner's trials), point or arm
  double yaw_spread_deg = -1;  // with world: < 0: 15 (anywhere in the orientation's yaw bin)
  int trials = 0, threads = 1;
};

void addLearn(CLI::App* c, LearnArgs& a) {
  c->add_option("--class", a.cls, "object class SSS..LLL (the example object of config/objects.yaml)");
  c->add_option("--dims", a.dims, "object box sides in metres, e.g. 0.03,0.03,0.10 (mass, friction: its class' object)");
  c->add_option("--trials", a.trials, "trials per row (default: from config/learner.yaml)")->check(CLI::PositiveNumber);
  c->add_option("--threads", a.threads, "worker threads (the result does not depend on it)")->check(pg::core::threadsProblem);
  c->add_option("--shard", a.shard, "K/N: run only trials i with i mod N == K (join the parts with merge)");
  c->add_option("--out", a.out, "output model file (default: <model_dir>/<CLASS>.pgmodel; an existing file of the object keeps its other "
                "section; with --shard: <CLASS>-<engine>-push|grasp-<K>of<N>.pgmodel)");
}

struct Loaded {
  pg::core::Config cfg;
  pg::physics::LearnerConfig learner;
};

Loaded loadAll(const Common& common) {
  Loaded l;
  l.cfg = pg::core::loadConfig(common.config.empty() ? pg::core::defaultConfigPath() : std::filesystem::path(common.config));
  l.learner = pg::physics::loadLearnerConfig(l.cfg.learner_file);
  return l;
}

pg::core::ObjectSpec resolveObject(const Loaded& l, const LearnArgs& a) {
  if (a.cls.empty() == a.dims.empty()) throw std::invalid_argument("give exactly one of --class NAME and --dims X,Y,Z");
  if (!a.cls.empty()) return l.cfg.object(pg::app::fromFlag("--class", a.cls, pg::core::classFromName));
  const auto v = pg::core::parseNumbers(a.dims, "--dims");
  if (v.size() != 3) throw std::invalid_argument("--dims: expected three sides X,Y,Z in metres, got '" + a.dims + "'");
  pg::core::ObjectSpec s = l.cfg.object(pg::core::classify(pg::core::canonicalDims(v[0], v[1], v[2]), l.cfg.table.D_m));
  s.dims = pg::core::canonicalDims(v[0], v[1], v[2]);
  s.name = "custom";
  return s;
}

pg::physics::RunOptions runOptions(const Common& common, const LearnArgs& a) {
  pg::physics::RunOptions o;
  o.seed = common.seed;
  o.threads = a.threads;
  o.shard = pg::app::fromFlag("--shard", a.shard, [](const std::string& t) { return pg::core::parseShard(t); });
  o.trials = a.trials;
  return o;
}

std::int64_t nowUtime() { return pg::core::creationUtime(); }

std::string engineOf(const Loaded& l, const LearnArgs& a) { return a.engine.empty() ? l.learner.engine : a.engine; }

json statsJson(const pg::physics::RunStats& s) {
  return {{"trials", s.trials}, {"counted", s.counted}, {"toppled", s.toppled}, {"fell_off", s.fell_off},
          {"unsettled", s.unsettled}, {"successes", s.successes}, {"infeasible", s.infeasible},
          {"seconds", s.seconds}, {"trials_per_s", s.seconds > 0 ? double(s.trials) / s.seconds : 0.0}};
}

// The one rule for model files: <model_dir>/<CLASS>.pgmodel holds a class's push and grasp
// models (what pushgrasp-plan, -exec and -learn serve look for). A shard's partial file is
// <CLASS>-<engine>-<push|grasp>-<K>of<N>.pgmodel beside it, until merge joins the shards.
std::filesystem::path defaultOut(const Loaded& l, const pg::core::ObjectSpec& obj, const std::string& engine,
                                 const std::string& kind, const pg::core::Shard& shard) {
  if (shard.n == 1) return pg::core::modelFile(l.cfg, obj.cls);
  return l.cfg.model_dir / (pg::core::className(obj.cls) + "-" + engine + "-" + kind + "-" + std::to_string(shard.k) +
                            "of" + std::to_string(shard.n) + ".pgmodel");
}

bool sameDims(const pg::core::ObjectDims& a, const pg::core::ObjectDims& b) {
  return a.x == b.x && a.y == b.y && a.z == b.z;
}

pg::learning::PushModel runPush(const Loaded& l, const pg::core::ObjectSpec& obj, pg::physics::Engine engine,
                                pg::physics::RunOptions opt, bool quiet, pg::physics::RunStats& stats) {
  pg::core::Progress progress("push " + pg::core::className(obj.cls) + " " + pg::physics::engineName(engine),
                              pg::physics::pushTrialCount(obj, l.cfg.table, l.learner, opt), !quiet);
  opt.progress = [&](std::int64_t n) { progress.advance(n); };
  auto model = pg::physics::learnPushModel(obj, l.cfg.table, l.learner, engine, opt, &stats);
  progress.finish();
  model.provenance.created_utime = nowUtime();
  return model;
}

pg::learning::GraspModel runGrasp(const Loaded& l, const pg::core::ObjectSpec& obj, pg::physics::Engine engine,
                                  pg::physics::RunOptions opt, bool quiet, pg::physics::RunStats& stats) {
  pg::core::Progress progress("grasp " + pg::core::className(obj.cls) + " " + pg::physics::engineName(engine),
                              pg::physics::graspTrialCount(obj, l.cfg.table, l.learner, opt), !quiet);
  opt.progress = [&](std::int64_t n) { progress.advance(n); };
  auto model = pg::physics::learnGraspModel(obj, l.cfg.table, l.learner, engine, opt, &stats);
  progress.finish();
  model.provenance.created_utime = nowUtime();
  return model;
}

// push --world point|arm: the executor's own pushes in that world (execution::learnPushModelInWorld)
int learnInWorld(const Common& common, const Loaded& l, const LearnArgs& a, const pg::core::ObjectSpec& obj,
                 pg::physics::Engine engine, const std::filesystem::path& out, const pg::learning::GraspModel* kept_grasp) {
  namespace ex = pg::execution;
  const ex::WorldKind kind = ex::worldFromName(a.world);
  const ex::ExecSettings settings = ex::execSettingsOf(l.cfg);
  ex::WorldSetup ws = ex::makeWorld(kind, l.cfg, l.learner, settings);
  {
    // a world with an arm builds its physics on the first reset: an engine it does not run in is refused now
    ex::TaskSpec t;
    t.object = obj;
    t.engine = engine;
    t.start = {0.5 * l.cfg.table.size_x_m, 0.5 * l.cfg.table.size_y_m, 0};
    std::string why;
    if (ws.world->reset(t, why) != ex::WorldStatus::Done)
      throw std::invalid_argument("--world " + a.world + " --engine " + pg::physics::engineName(engine) + ": " + why);
  }
  const int trials = a.trials > 0 ? a.trials : l.learner.push.trials_per_part;
  // each push starts anywhere in its orientation's yaw bin by default (as bench-learning's world model)
  const double spread_deg = a.yaw_spread_deg >= 0 ? a.yaw_spread_deg : 15.0;
  const double spread = spread_deg * M_PI / 180;
  pg::core::Progress progress("push " + pg::core::className(obj.cls) + " " + pg::physics::engineName(engine) + " " + a.world +
                                  " world (executor pushes)",
                              ex::worldModelPushCount(obj, l.cfg.table, trials), !common.quiet && !common.json);
  ex::WorldModelStats st;
  auto model = ex::learnPushModelInWorld(*ws.world, obj, l.cfg.table, settings, engine, trials, spread,
                                         l.learner.prior.push_alpha, common.seed, [&] { progress.advance(); }, &st,
                                         ws.motions.get());
  progress.finish();
  model.provenance.created_utime = nowUtime();
  pg::learn::store::saveModels(out, &model, kept_grasp);
  const double per_s = st.seconds > 0 ? st.pushes / st.seconds : 0.0;
  json j = {{"class", pg::core::className(obj.cls)}, {"engine", pg::physics::engineName(engine)}, {"world", a.world},
            {"trials", st.pushes}, {"counted", st.counted}, {"fell_off", st.fell_off}, {"refused", st.refused},
            {"world_refused", st.world_refused}, {"yaw_spread_deg", spread_deg}, {"seconds", st.seconds},
            {"trials_per_s", per_s},
            {"sim_seconds", st.sim_time_s}, {"real_time_factor", st.seconds > 0 ? st.sim_time_s / st.seconds : 0.0},
            {"out", out.string()}, {"kept", kept_grasp ? "grasp" : ""}};
  if (common.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("%s push model of %s (%s) in the %s world: %ld pushes (%ld counted) in %.1f s, %.2f pushes/s "
                "(%.0f s simulated, %.1fx real time) -> %s\n",
                pg::physics::engineName(engine).c_str(), obj.name.c_str(), pg::core::className(obj.cls).c_str(),
                a.world.c_str(), st.pushes, st.counted, st.seconds, per_s, st.sim_time_s,
                st.seconds > 0 ? st.sim_time_s / st.seconds : 0.0, out.string().c_str());
    std::printf("  fell off %ld, no feasible arm motion %ld, refused by the world %ld\n", st.fell_off, st.refused,
                st.world_refused);
    if (kept_grasp) std::printf("  kept the file's grasp section\n");
  }
  return 0;
}

int cmdLearn(const Common& common, const LearnArgs& a, bool push) {
  const Loaded l = loadAll(common);
  const auto obj = resolveObject(l, a);
  const std::string engine_name = engineOf(l, a);
  const auto engine = pg::physics::engineFromName(engine_name);
  const auto opt = runOptions(common, a);
  if (a.world.empty() && a.yaw_spread_deg >= 0)
    throw std::invalid_argument("--yaw-spread: only with --world (the learner's own trials start at the bin's yaw)");
  if (!a.world.empty() && opt.shard.n > 1)
    throw std::invalid_argument("--shard " + a.shard + ": --world learns in one world, push after push (no shards)");
  const auto out = a.out.empty() ? defaultOut(l, obj, engine_name, push ? "push" : "grasp", opt.shard)
                                 : std::filesystem::path(a.out);
  // an existing file of this object keeps its other section (push learns the push section of
  // <CLASS>.pgmodel, grasp the grasp section); a file of another object is replaced whole
  std::optional<pg::learning::PushModel> kept_push;
  std::optional<pg::learning::GraspModel> kept_grasp;
  std::error_code ec;
  if (opt.shard.n == 1 && std::filesystem::exists(out, ec)) {
    const pg::messaging::ModelSections has = pg::learn::store::modelSections(out);
    if (push && has.grasp) {
      auto g = pg::learn::store::loadGraspModel(out);
      if (sameDims(g.dims(), obj.dims)) kept_grasp = std::move(g);
    } else if (!push && has.push) {
      auto p = pg::learn::store::loadPushModel(out);
      if (sameDims(p.dims(), obj.dims)) kept_push = std::move(p);
    }
  }
  pg::physics::RunStats stats;
  if (push && !a.world.empty()) return learnInWorld(common, l, a, obj, engine, out, kept_grasp ? &*kept_grasp : nullptr);
  if (push) {
    const auto model = runPush(l, obj, engine, opt, common.quiet, stats);
    pg::learn::store::saveModels(out, &model, kept_grasp ? &*kept_grasp : nullptr);
  } else {
    const auto model = runGrasp(l, obj, engine, opt, common.quiet, stats);
    pg::learn::store::saveModels(out, kept_push ? &*kept_push : nullptr, &model);
  }
  json j = statsJson(stats);
  j["class"] = pg::core::className(obj.cls);
  j["engine"] = engine_name;
  j["out"] = out.string();
  j["kept"] = kept_grasp ? "grasp" : kept_push ? "push" : "";
  if (common.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("%s %s model of %s (%s): %lld trials (%lld counted) in %.2f s, %.0f trials/s -> %s\n",
                engine_name.c_str(), push ? "push" : "grasp", obj.name.c_str(), pg::core::className(obj.cls).c_str(),
                static_cast<long long>(stats.trials), static_cast<long long>(stats.counted), stats.seconds,
                j["trials_per_s"].get<double>(), out.string().c_str());
    if (kept_grasp || kept_push) std::printf("  kept the file's %s section\n", kept_grasp ? "grasp" : "push");
    if (push)
      std::printf("  toppled %lld, fell off %lld, unsettled %lld\n", static_cast<long long>(stats.toppled),
                  static_cast<long long>(stats.fell_off), static_cast<long long>(stats.unsettled));
    else
      std::printf("  successes %lld, infeasible %lld\n", static_cast<long long>(stats.successes),
                  static_cast<long long>(stats.infeasible));
  }
  return 0;
}

int cmdAll(const Common& common, const LearnArgs& a, const std::string& out_dir,
           const std::vector<std::string>& only) {
  const Loaded l = loadAll(common);
  const std::string engine_name = engineOf(l, a);
  const auto engine = pg::physics::engineFromName(engine_name);
  const auto opt = runOptions(common, a);
  const std::filesystem::path dir = out_dir.empty() ? l.cfg.model_dir : std::filesystem::path(out_dir);
  json rows = json::array();
  for (const std::string& c : only) (void)pg::app::fromFlag("--class", c, pg::core::classFromName);  // validates
  for (const auto& obj : l.cfg.objects) {
    if (!only.empty() && std::find(only.begin(), only.end(), pg::core::className(obj.cls)) == only.end()) continue;
    pg::physics::RunStats ps, gs;
    const auto push = runPush(l, obj, engine, opt, common.quiet, ps);
    const auto grasp = runGrasp(l, obj, engine, opt, common.quiet, gs);
    std::string name = pg::core::className(obj.cls);
    if (opt.shard.n > 1) name += "-" + std::to_string(opt.shard.k) + "of" + std::to_string(opt.shard.n);
    const auto file = dir / (name + ".pgmodel");
    pg::learn::store::saveModels(file, &push, &grasp);
    rows.push_back({{"class", pg::core::className(obj.cls)}, {"push", statsJson(ps)}, {"grasp", statsJson(gs)},
                    {"out", file.string()}});
    if (!common.json)
      std::printf("%s: push %lld trials %.2f s, grasp %lld trials %.2f s -> %s\n", pg::core::className(obj.cls).c_str(),
                  static_cast<long long>(ps.trials), ps.seconds, static_cast<long long>(gs.trials), gs.seconds,
                  file.string().c_str());
  }
  if (common.json) std::cout << json{{"engine", engine_name}, {"classes", rows}}.dump(2) << "\n";
  return 0;
}

// "ORI,PART"
std::pair<int, int> parseRow(const std::string& text) {
  const auto comma = text.find(',');
  if (comma == std::string::npos) throw std::invalid_argument("--row: expected ORI,PART, got '" + text + "'");
  const int ori = pg::core::parseOrientation(text.substr(0, comma));
  const auto v = pg::core::parseNumbers(text.substr(comma + 1), "--row part");
  if (v.size() != 1 || v[0] != std::floor(v[0]) || v[0] < 0)
    throw std::invalid_argument("--row: part must be a non-negative integer, got '" + text + "'");
  return {ori, int(v[0])};
}

json provenanceJson(const pg::learning::ModelProvenance& p) {
  return {{"engine", p.engine}, {"config_hash", p.config_hash}, {"seed", p.seed},
          {"created_utime", p.created_utime}, {"shard", std::to_string(p.shard_k) + "/" + std::to_string(p.shard_n)}};
}

int cmdInfo(const Common& common, const std::string& file, const std::string& row, int top) {
  const auto sections = pg::learn::store::modelSections(file);
  json j = {{"file", file}};
  std::ostringstream text;
  std::optional<pg::learning::PushModel> push;
  if (sections.push) {
    push = pg::learn::store::loadPushModel(file);
    const auto& m = *push;
    int rows = 0, observed = 0;
    double trials = 0;
    for (int c = 0; c < pg::learning::kCanonical; ++c)
      for (int p = 0; p < m.parts(); ++p) {
        if (m.pushable(12 * c, p)) ++rows;
        if (m.trials(12 * c, p) > 0) ++observed;
        trials += m.trials(12 * c, p);
      }
    const auto d = m.dims();
    j["push"] = {{"class", pg::core::className(m.objectClass())}, {"dims_m", {d.x, d.y, d.z}}, {"parts", m.parts()},
                 {"pushable_rows", rows}, {"observed_rows", observed}, {"trials", trials},
                 {"prior_alpha", m.priorAlpha()}, {"provenance", provenanceJson(m.provenance)}};
    text << "push model: class " << pg::core::className(m.objectClass()) << ", dims " << d.x << " x " << d.y << " x "
         << d.z << " m, " << m.parts() << " parts\n  rows: " << observed << " observed of " << rows
         << " pushable (canonical), " << trials << " trials, prior alpha " << m.priorAlpha() << "\n  provenance: engine "
         << m.provenance.engine << ", seed " << m.provenance.seed << ", config " << m.provenance.config_hash << ", shard "
         << m.provenance.shard_k << "/" << m.provenance.shard_n << "\n";
  }
  if (sections.grasp) {
    const auto g = pg::learn::store::loadGraspModel(file);
    double trials = 0, succ = 0;
    for (int c = 0; c < pg::learning::kCanonical; ++c)
      for (int p = 0; p < g.parts(); ++p)
        for (int r = 0; r < 4; ++r) {
          trials += g.trials(12 * c, p, r);
          succ += g.successes(c, p, r);
        }
    j["grasp"] = {{"parts", g.parts()}, {"trials", trials}, {"successes", succ},
                  {"provenance", provenanceJson(g.provenance)}};
    text << "grasp model: " << g.parts() << " parts, " << trials << " trials, " << succ << " successes, engine "
         << g.provenance.engine << "\n";
  }
  if (!row.empty()) {
    if (!push) throw std::invalid_argument(file + ": has no push model for --row");
    const auto [ori, part] = parseRow(row);
    if (part >= push->parts())
      throw std::invalid_argument("--row: part " + std::to_string(part) + " out of range 0.." + std::to_string(push->parts() - 1));
    const int c = pg::core::canonicalOf(ori) / 12;
    struct Entry {
      int cell, o;
      double n, p;
    };
    std::vector<Entry> entries;
    for (int o = 0; o < pg::learning::kOutcomes; ++o) {
      const double n = push->count(c, part, o);
      const int cell = o / pg::core::kNumOrientations, oo = o % pg::core::kNumOrientations;
      if (n > 0) entries.push_back({cell, oo, n, push->probability(ori, part, cell, oo)});
    }
    std::stable_sort(entries.begin(), entries.end(), [](const Entry& x, const Entry& y) { return x.n > y.n; });
    const double L = push->trials(ori, part);
    json outs = json::array();
    text << "row ori " << ori << ", part " << part << (push->pushable(ori, part) ? "" : " (not pushable)") << ": " << L
         << " trials, entropy " << push->entropy(ori, part) << " nats\n";
    char line[160];
    std::snprintf(line, sizeof line, "  %4s %4s %9s %6s %8s %8s\n", "cell", "ori", "world_ori", "count", "freq", "p");
    text << line;
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const auto& e = entries[i];
      const int world = pg::core::rotateYaw(e.o, pg::core::yawStep(ori));
      outs.push_back({{"cell", e.cell}, {"ori", e.o}, {"world_ori", world}, {"count", e.n}, {"p", e.p}});
      if (int(i) < top) {
        std::snprintf(line, sizeof line, "  %4d %4d %9d %6.0f %8.3f %8.3f\n", e.cell, e.o, world, e.n, L > 0 ? e.n / L : 0.0, e.p);
        text << line;
      }
    }
    j["row"] = {{"ori", ori}, {"part", part}, {"trials", L}, {"entropy", push->entropy(ori, part)}, {"outcomes", outs}};
  }
  if (common.json) std::cout << j.dump(2) << "\n";
  else std::cout << text.str();
  return 0;
}

json comparisonJson(const pg::learning::Comparison& c) {
  json rows = json::array();
  for (const auto& r : c.rows)
    rows.push_back({{"ori", r.ori}, {"part", r.part}, {"tv", r.tv}, {"modal_agree", r.modal_agree},
                    {"modal_a", {{"cell", r.modal_a / 72}, {"ori", r.modal_a % 72}}},
                    {"modal_b", {{"cell", r.modal_b / 72}, {"ori", r.modal_b % 72}}},
                    {"trials_a", r.trials_a}, {"trials_b", r.trials_b}});
  return {{"rows", rows}, {"modal_agreement", c.modal_agreement}, {"mean_tv", c.mean_tv}};
}

// compare MODEL EXPERIENCE.lcmlog: the executed outcomes counted per row against the model
int cmdCompareExperience(const Common& common, const std::string& model_file, const std::string& log_file) {
  const auto model = pg::learn::store::loadPushModel(model_file);
  std::optional<pg::learning::GraspModel> grasp;
  if (pg::learn::store::modelSections(model_file).grasp) grasp = pg::learn::store::loadGraspModel(model_file);
  const std::vector<pg::learning::Experience> outcomes = pg::learn::readExperienceLog(log_file);
  pg::learning::ExperienceComparison c;
  try {
    c = pg::learning::compareWithExperience(model, grasp ? &*grasp : nullptr, outcomes, common.seed);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(log_file + ": " + e.what() + " (model " + model_file + ", class " +
                                pg::core::className(model.objectClass()) + ")");
  }
  if (common.json) {
    json j = comparisonJson(c.push);
    for (std::size_t i = 0; i < c.push.rows.size(); ++i) {
      j["rows"][i]["outcomes"] = c.push.rows[i].trials_b;
      j["rows"][i]["sampling_tv"] = c.row_sampling_tv[i];
    }
    json g = json::array();
    for (const auto& r : c.grasp)
      g.push_back({{"ori", r.ori}, {"part", r.part}, {"roll", r.roll}, {"outcomes", r.outcomes},
                   {"observed", r.observed}, {"model", r.model}});
    j["model"] = model_file;
    j["experience"] = log_file;
    j["push_outcomes"] = c.push_outcomes;
    j["grasp_outcomes"] = c.grasp_outcomes;
    j["push_rows_unobserved"] = c.push_rows_unobserved;
    j["weighted_tv"] = c.weighted_tv;
    j["sampling_tv"] = c.sampling_tv;
    j["grasp_rows"] = g;
    j["grasp_error"] = c.grasp_error < 0 ? json() : json(c.grasp_error);
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf("%-5s %-5s %8s %7s %9s %-6s\n", "ori", "part", "outcomes", "tv", "tv_floor", "modal");
  for (std::size_t i = 0; i < c.push.rows.size(); ++i) {
    const auto& r = c.push.rows[i];
    std::printf("%-5d %-5d %8.0f %7.3f %9.3f %s\n", r.ori, r.part, r.trials_b, r.tv, c.row_sampling_tv[i],
                r.modal_agree ? "agree" : "differ");
  }
  std::printf("%ld push outcomes in %zu rows (%d more in rows the model never saw): modal agreement %.3f, mean TV %.3f, "
              "weighted by outcomes %.3f (%.3f if they were drawn from the model)\n",
              c.push_outcomes, c.push.rows.size(), c.push_rows_unobserved, c.push.modal_agreement, c.push.mean_tv,
              c.weighted_tv, c.sampling_tv);
  if (c.grasp_error >= 0)
    std::printf("%ld grasp outcomes in %zu rows: mean |observed - model| %.3f\n", c.grasp_outcomes, c.grasp.size(),
                c.grasp_error);
  else if (c.grasp_outcomes > 0)
    std::printf("%ld grasp outcomes (the model has no grasp section)\n", c.grasp_outcomes);
  return 0;
}

int cmdCompare(const Common& common, const std::string& a, const std::string& b) {
  if (!pg::learn::isModelFile(b)) return cmdCompareExperience(common, a, b);
  const auto ma = pg::learn::store::loadPushModel(a), mb = pg::learn::store::loadPushModel(b);
  const auto c = pg::learning::comparePushModels(ma, mb);
  if (common.json) {
    std::cout << comparisonJson(c).dump(2) << "\n";
  } else {
    std::printf("%-5s %-5s %-7s %-6s\n", "ori", "part", "tv", "modal");
    for (const auto& r : c.rows)
      std::printf("%-5d %-5d %-7.3f %s\n", r.ori, r.part, r.tv, r.modal_agree ? "agree" : "differ");
    std::printf("rows %zu, modal agreement %.3f, mean TV %.3f\n", c.rows.size(), c.modal_agreement, c.mean_tv);
  }
  return 0;
}

// Shards (shard_n > 1) join only the other shards of their own run: the same engine, config and
// seed, each K once and none missing. Whole models (0/1) may be pooled with each other.
void checkShards(const std::vector<std::pair<std::string, pg::learning::ModelProvenance>>& inputs,
                 const std::string& section) {
  if (inputs.empty()) return;
  const auto& [first, p0] = inputs.front();
  std::vector<std::string> seen(static_cast<std::size_t>(std::max(1, p0.shard_n)));
  const auto text = [](const pg::learning::ModelProvenance& p) {
    return std::to_string(p.shard_k) + "/" + std::to_string(p.shard_n);
  };
  for (const auto& [file, p] : inputs) {
    if ((p.shard_n > 1) != (p0.shard_n > 1))
      throw std::invalid_argument("merge: " + file + " and " + first + ": shards and whole " + section +
                                  " models do not mix");
    if (p0.shard_n == 1) continue;
    if (p.shard_n != p0.shard_n || p.engine != p0.engine || p.config_hash != p0.config_hash || p.seed != p0.seed)
      throw std::invalid_argument("merge: " + file + " (" + section + " shard " + text(p) + ", " + p.engine + ", seed " +
                                  std::to_string(p.seed) + ", config " + p.config_hash + ") is not a shard of the run of " +
                                  first + " (" + text(p0) + ", " + p0.engine + ", seed " + std::to_string(p0.seed) +
                                  ", config " + p0.config_hash + ")");
    auto& slot = seen[static_cast<std::size_t>(p.shard_k)];
    if (!slot.empty()) throw std::invalid_argument("merge: " + section + " shard " + text(p) + " is in " + slot + " and " + file);
    slot = file;
  }
  for (std::size_t k = 0; k < seen.size() && p0.shard_n > 1; ++k)
    if (seen[k].empty())
      throw std::invalid_argument("merge: " + section + " shard " + std::to_string(k) + "/" + std::to_string(p0.shard_n) +
                                  " is missing");
}

int cmdMerge(const Common& common, const std::string& out, const std::vector<std::string>& inputs) {
  if (inputs.empty()) throw std::invalid_argument("merge: give the input files");
  std::optional<pg::learning::PushModel> push;
  std::optional<pg::learning::GraspModel> grasp;
  std::vector<std::pair<std::string, pg::learning::ModelProvenance>> push_in, grasp_in;
  // every input counted once: not the same file twice, not two copies of one model
  std::vector<std::pair<std::string, pg::learning::ModelProvenance>> seen;
  for (const auto& f : inputs) {
    const auto s = pg::learn::store::modelSections(f);
    const pg::learning::ModelProvenance prov =
        s.push ? pg::learn::store::loadPushModel(f).provenance : pg::learn::store::loadGraspModel(f).provenance;
    for (const auto& [g, p] : seen) {
      std::error_code ec;
      if (std::filesystem::equivalent(f, g, ec))
        throw std::invalid_argument("merge: " + f + " is given twice (its counts would be added to themselves)");
      if (p.engine == prov.engine && p.seed == prov.seed && p.config_hash == prov.config_hash &&
          p.shard_k == prov.shard_k && p.shard_n == prov.shard_n && p.created_utime == prov.created_utime)
        throw std::invalid_argument("merge: " + f + " and " + g + " are the same model (same engine, seed, config, shard and time)");
    }
    seen.emplace_back(f, prov);
    if (s.push) {
      auto m = pg::learn::store::loadPushModel(f);
      push_in.emplace_back(f, m.provenance);
      if (push) push->merge(m);
      else push = std::move(m);
    }
    if (s.grasp) {
      auto m = pg::learn::store::loadGraspModel(f);
      grasp_in.emplace_back(f, m.provenance);
      if (grasp) grasp->merge(m);
      else grasp = std::move(m);
    }
  }
  checkShards(push_in, "push");
  checkShards(grasp_in, "grasp");
  if (push) push->provenance.shard_k = 0, push->provenance.shard_n = 1;
  if (grasp) grasp->provenance.shard_k = 0, grasp->provenance.shard_n = 1;
  pg::learn::store::saveModels(out, push ? &*push : nullptr, grasp ? &*grasp : nullptr);
  if (common.json) std::cout << json{{"out", out}, {"inputs", inputs.size()}, {"push", bool(push)}, {"grasp", bool(grasp)}}.dump(2) << "\n";
  else std::printf("merged %zu files -> %s\n", inputs.size(), out.c_str());
  return 0;
}

int cmdBench(const Common& common, int threads, int trials, bool all_classes) {
  const Loaded l = loadAll(common);
  const auto& ssl = l.cfg.object(pg::core::ObjectClass::SSL);
  pg::physics::RunOptions opt;
  opt.seed = common.seed;
  opt.threads = threads;
  opt.trials = trials;
  json engines = json::array();
  std::vector<pg::learning::PushModel> models;
  for (const auto engine : {pg::physics::Engine::Bullet, pg::physics::Engine::Ode}) {
    pg::physics::RunStats st;
    models.push_back(runPush(l, ssl, engine, opt, common.quiet, st));
    json e = {{"name", pg::physics::engineName(engine)}, {"trials_per_s", double(st.trials) / st.seconds},
              {"ssl_push_seconds", st.seconds}, {"ssl_trials", st.trials}};
    if (all_classes) {
      double seconds = 0;
      std::int64_t n = 0;
      for (const auto& obj : l.cfg.objects) {
        pg::physics::RunStats s;
        runPush(l, obj, engine, opt, common.quiet, s);
        seconds += s.seconds;
        n += s.trials;
      }
      e["all_classes_seconds"] = seconds;
      e["all_classes_trials"] = n;
    } else {
      e["all_classes_seconds"] = nullptr;
    }
    engines.push_back(e);
  }
  const auto c = pg::learning::comparePushModels(models[0], models[1]);
  json j = {{"engines", engines}, {"modal_agreement", c.modal_agreement}, {"mean_tv", c.mean_tv},
            {"threads", threads}, {"rows", c.rows.size()}};
  if (common.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("%-8s %12s %16s %20s\n", "engine", "trials/s", "SSL push [s]", "all classes [s]");
    for (const auto& e : engines) {
      std::string all = e["all_classes_seconds"].is_null() ? "-" : std::to_string(e["all_classes_seconds"].get<double>());
      std::printf("%-8s %12.0f %16.2f %20s\n", e["name"].get<std::string>().c_str(), e["trials_per_s"].get<double>(),
                  e["ssl_push_seconds"].get<double>(), all.c_str());
    }
    std::printf("Bullet vs ODE on SSL: %zu rows, modal agreement %.3f, mean TV %.3f (threads %d; targets: SSL <= 5 s, >= 500 trials/s)\n",
                c.rows.size(), c.modal_agreement, c.mean_tv, threads);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return pg::core::guardedMain([&]() -> int {
    CLI::App app{"pushgrasp-learn: learn push and grasp transition models of the object classes from Bullet or ODE "
                 "simulations (paper sections III-A2, III-A3, V-A)"};
    pg::app::GlobalOptions g;
    pg::app::addGlobalOptions(app, g, "physics engine: bullet | ode (default: learner.engine)");
    app.require_subcommand(1);
    app.footer(
        "Examples:\n"
        "  pushgrasp-learn push --class SSL --engine bullet --threads 2   # the push section of <model_dir>/SSL.pgmodel\n"
        "  pushgrasp-learn push --dims 0.03,0.03,0.10 --engine ode --trials 100 --out ssl-ode.pgmodel\n"
        "  pushgrasp-learn grasp --class SSL --engine bullet               # ... and its grasp section\n"
        "  pushgrasp-learn all --engine bullet --threads 2                # every class: <model_dir>/<CLASS>.pgmodel\n"
        "  pushgrasp-learn push --class SSL --shard 0/2 --out a.pgmodel   # on one machine ...\n"
        "  pushgrasp-learn push --class SSL --shard 1/2 --out b.pgmodel   # ... and another\n"
        "  pushgrasp-learn merge --out ssl.pgmodel a.pgmodel b.pgmodel\n"
        "  pushgrasp-learn info ssl.pgmodel --row 36,0                    # the row of the paper's fig. 6\n"
        "  pushgrasp-learn compare build/data/models/SSL.pgmodel ssl-ode.pgmodel --json   # Bullet vs ODE\n"
        "  pushgrasp-learn bench --json\n"
        "--seed: same seed, same model, bit for bit (default 1).");
    Common common;
    LearnArgs la;

    auto* push = app.add_subcommand("push", "learn the push model of one class (six canonical orientations x pushable parts)");
    addLearn(push, la);
    push->add_option("--world", la.world,
                     "learn with the executor's own pushes in this world instead of the learner's trials: arm (the "
                     "robot of config/robot.yaml from its URDF, pushing with its hand through the executor's motions) "
                     "or point (the executor's pushes with the free pusher)")
        ->check(CLI::IsMember({"point", "arm"}));
    push->add_option("--yaw-spread", la.yaw_spread_deg,
                     "with --world: each push starts with the box turned by a uniform yaw within +-this many degrees of "
                     "its row's orientation (default 15: anywhere in the 30 deg bin, where the executor meets the box "
                     "after a push; 0: exactly at the bin's yaw)")
        ->check(CLI::Range(0.0, 15.0));
    push->footer("Examples:\n"
                 "  pushgrasp-learn push --class SSL --engine ode --threads 2 --out ssl-ode.pgmodel\n"
                 "  pushgrasp-learn push --class SSL --world arm --trials 1 --out ssl-arm.pgmodel   # the arm's own hand\n"
                 "With --world: the object at the table's centre in each canonical orientation, pushed as the executor\n"
                 "pushes (facet centre of the seen box, straight in, the first table III roll with feasible arm motions),\n"
                 "the outcome between two noisy observations; one world, push after push (--threads has no effect).");

    auto* grasp = app.add_subcommand("grasp", "learn the grasp model of one class (orientations x parts x 4 rolls)");
    addLearn(grasp, la);
    grasp->footer("Example: pushgrasp-learn grasp --class SSL --engine bullet --trials 20 --out ssl-grasp-20.pgmodel");

    std::string out_dir;
    auto* all = app.add_subcommand("all", "learn push and grasp models of all ten classes of config/objects.yaml");
    all->add_option("--trials", la.trials, "trials per row")->check(CLI::PositiveNumber);
    all->add_option("--threads", la.threads, "worker threads")->check(pg::core::threadsProblem);
    all->add_option("--shard", la.shard, "K/N: this machine's part of every class");
    all->add_option("--out-dir", out_dir, "folder for <CLASS>.pgmodel (default: <model_dir>)");
    std::vector<std::string> all_only;
    all->add_option("--class", all_only, "only these classes (repeat the option)");
    all->footer("Example: pushgrasp-learn all --engine ode --threads 2 --class SSL --class MMM --out-dir models/");

    std::string info_file, info_row;
    int top = 20;
    auto* info = app.add_subcommand("info", "describe a model file; --row ORI,PART prints one push row as a table");
    info->add_option("file", info_file, "model file")->required();
    info->add_option("--row", info_row, "ORI,PART: push row (ORI 0..71 or alpha:beta:gamma in degrees)");
    info->add_option("--top", top, "rows of the table to print")->check(CLI::PositiveNumber);
    info->footer("Example: pushgrasp-learn info build/data/models/SSL.pgmodel --row 36,0");

    std::string ca, cb;
    auto* compare = app.add_subcommand("compare", "two models (Bullet vs ODE), or a model against an executor's experience: "
                                                  "per-row total variation and modal agreement");
    compare->add_option("a", ca, "first model file")->required();
    compare->add_option("b", cb, "second model file, or an experience log (LCM log of PUSHGRASP_ACTION_OUTCOME)")->required();
    compare->footer("Examples:\n"
                    "  pushgrasp-learn compare build/data/models/SSL.pgmodel models/SSL.pgmodel --json   # all's example: ODE\n"
                    "  pushgrasp-learn compare build/data/models/SSL.pgmodel build/data/runs/experience.lcmlog\n"
                    "                          # the outcomes the last run executed, counted per row, against the model\n"
                    "JSON: {\"rows\": [{ori, part, tv, modal_agree, ...}], \"modal_agreement\", \"mean_tv\"}; against an\n"
                    "experience also rows[].outcomes and sampling_tv, weighted_tv (rows weighted by their outcomes),\n"
                    "sampling_tv (the same counts drawn from the model itself: the TV a right model still shows with\n"
                    "few outcomes per row; --seed), grasp_rows [{ori, part, roll, outcomes, observed, model}], grasp_error.\n"
                    "A damaged log, a corrupt outcome, or an outcome of another object than the model's: error, exit 2.");

    std::string merge_out;
    std::vector<std::string> merge_in;
    auto* merge = app.add_subcommand("merge", "join shard files (counts add up to the one-machine model); shards must be "
                                              "all N of one run (engine, config, seed), whole models may be pooled");
    merge->add_option("--out", merge_out, "merged model file")->required();
    merge->add_option("inputs", merge_in, "shard model files")->required();
    merge->footer("Example: pushgrasp-learn merge --out ssl.pgmodel a.pgmodel b.pgmodel   # push --shard K/2 --out a|b.pgmodel");

    int bench_threads = 2, bench_trials = 0;
    bool bench_no_all = false;
    auto* bench = app.add_subcommand("bench", "speed of both engines: trials/s, SSL push model time, all classes, agreement");
    bench->add_option("--threads", bench_threads, "threads (default 2)")->check(pg::core::threadsProblem);
    bench->add_option("--trials", bench_trials, "trials per row (default: config)")->check(CLI::PositiveNumber);
    bench->add_flag("--no-all", bench_no_all, "skip timing all ten classes");
    bench->footer("Example: pushgrasp-learn bench --json\n"
                  "JSON: {\"engines\": [{name, trials_per_s, ssl_push_seconds, all_classes_seconds}], "
                  "\"modal_agreement\", \"mean_tv\"}\nTargets: SSL push model <= 5 s per engine on 2 cores; >= 500 push trials/s");

    std::vector<std::string> serve_models;
    std::string serve_out_dir;
    auto* serve = app.add_subcommand("serve", "learn from experience: PUSHGRASP_ACTION_OUTCOME updates the models, "
                                              "each update is saved and published on PUSHGRASP_MODEL");
    serve->add_option("--model", serve_models, "model files to serve (default: every <model_dir>/<CLASS>.pgmodel)");
    serve->add_option("--out-dir", serve_out_dir, "save updated models here (default: in place)");
    serve->footer("Example: pushgrasp-learn serve --model build/data/models/SSL.pgmodel --out-dir build/data/live\n"
                  "An executed outcome weighs learner.experience.push_weight / grasp_weight trials (config/learner.yaml).");

    std::string exp_file, exp_model, exp_out;
    auto* experience = app.add_subcommand("experience", "rebuild a model from a base model and an executor's experience file");
    experience->add_option("file", exp_file, "experience file (LCM log of PUSHGRASP_ACTION_OUTCOME)")->required();
    experience->add_option("--model", exp_model, "base model file")->required();
    experience->add_option("--out", exp_out, "output model file")->required();
    experience->footer("Example: pushgrasp-learn experience build/data/runs/experience.lcmlog --model build/data/models/SSL.pgmodel "
                       "--out SSL-exp.pgmodel   # tools/demo's last run");

    if (const auto code = pg::app::parseCommandLine(app, argc, argv)) return *code;
    common.config = g.config;
    common.seed = g.seedOr(1);
    common.json = g.json;
    common.quiet = g.quiet;
    la.engine = g.engine;
    if (!la.engine.empty()) pg::app::fromFlag("--engine", la.engine, pg::physics::engineFromName);
    const std::string serve_url = g.lcmUrl();
    if (*push) return cmdLearn(common, la, true);
    if (*grasp) return cmdLearn(common, la, false);
    if (*all) return cmdAll(common, la, out_dir, all_only);
    if (*info) return cmdInfo(common, info_file, info_row, top);
    if (*compare) return cmdCompare(common, ca, cb);
    if (*merge) return cmdMerge(common, merge_out, merge_in);
    if (*bench) return cmdBench(common, bench_threads, bench_trials, !bench_no_all);
    if (*serve) {
      std::vector<std::filesystem::path> files(serve_models.begin(), serve_models.end());
      if (files.empty()) {
        const pg::core::Config cfg = pg::core::loadConfig(common.config.empty() ? pg::core::defaultConfigPath() : std::filesystem::path(common.config));
        for (const auto& obj : cfg.objects) {
          const auto f = pg::core::modelFile(cfg, obj.cls);
          if (std::filesystem::exists(f)) files.push_back(f);
        }
      }
      return pg::learn::serveModels(files, serve_out_dir, serve_url, loadAll(common).learner.experience);
    }
    if (*experience) return pg::learn::rebuildFromExperience(exp_file, exp_model, exp_out, loadAll(common).learner.experience);
    return 2;
  });
}
