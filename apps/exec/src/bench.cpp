#include "bench.hpp"

#include "pushgrasp/execution/bench_tasks.hpp"
#include "pushgrasp/execution/policy_source.hpp"

#include "pushgrasp/core/orientation.hpp"
#include "pushgrasp/planning/params.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <stdexcept>

namespace pushgrasp::exec_app {
using execution::TaskResult;
using execution::TaskSpec;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr int kShardFormat = 4;  // 4: the random tasks keep their footprints on the table

json paramsJson(const BenchParams& p) {
  json j = {{"runs", p.runs}, {"random_tasks", p.random_tasks}, {"worlds", p.worlds}, {"modes", p.modes},
            {"rules", p.rules}, {"replanning", p.replanning}, {"seed", p.seed}, {"engine", p.engine},
            {"object_dims_m", {p.object_dims.x, p.object_dims.y, p.object_dims.z}},
            {"table_m", {p.table.size_x_m, p.table.size_y_m}}, {"inputs", p.inputs}};
  if (p.planners != std::vector<std::string>{"rrt"}) j["planners"] = p.planners;  // older shard files: rrt only
  return j;
}

BenchParams paramsFrom(const json& j) {
  BenchParams p;
  p.runs = j.at("runs").get<int>();
  p.random_tasks = j.at("random_tasks").get<int>();
  p.worlds = j.at("worlds").get<std::vector<std::string>>();
  p.modes = j.at("modes").get<std::vector<std::string>>();
  p.rules = j.at("rules").get<std::vector<std::string>>();
  p.replanning = j.at("replanning").get<std::vector<bool>>();
  p.seed = j.at("seed").get<std::uint64_t>();
  p.engine = j.at("engine").get<std::string>();
  const auto dims = j.at("object_dims_m").get<std::vector<double>>();
  const auto table = j.at("table_m").get<std::vector<double>>();
  if (dims.size() != 3 || table.size() != 2) throw std::invalid_argument("object_dims_m is not [x, y, z] or table_m not [x, y]");
  p.object_dims = {dims[0], dims[1], dims[2]};
  p.table.size_x_m = table[0];
  p.table.size_y_m = table[1];
  p.inputs = j.at("inputs");
  if (j.contains("planners")) p.planners = j.at("planners").get<std::vector<std::string>>();
  return p;
}

std::string shardText(const core::Shard& s) { return std::to_string(s.k) + "/" + std::to_string(s.n); }

// "a,b" -> {"a", "b"}, each checked by `check`, none twice
template <class T, class F>
std::vector<T> parseList(const std::string& text, const char* what, F check) {
  std::vector<T> out;
  std::vector<std::string> seen;
  for (std::size_t b = 0; b <= text.size();) {
    const std::size_t e = std::min(text.find(',', b), text.size());
    const std::string item = text.substr(b, e - b);
    if (std::find(seen.begin(), seen.end(), item) != seen.end())
      throw std::invalid_argument(std::string(what) + " '" + item + "' is given twice");
    seen.push_back(item);
    out.push_back(check(item));
    b = e + 1;
  }
  return out;
}

}  // namespace

std::vector<std::string> parseModes(const std::string& text) {
  std::vector<std::string> modes;
  for (std::size_t b = 0; b <= text.size();) {
    const std::size_t e = std::min(text.find(',', b), text.size());
    modes.push_back(text.substr(b, e - b));
    planning::parseMode(modes.back());  // validates
    b = e + 1;
  }
  return modes;
}

std::vector<std::string> parseBenchWorlds(const std::string& text) {
  return parseList<std::string>(text, "world", [](const std::string& w) {
    if (w != "point" && w != "arm")
      throw std::invalid_argument("bench world '" + w + "': expected point or arm (the bench runs its worlds in this process)");
    return w;
  });
}

std::vector<std::string> parseRules(const std::string& text) {
  return parseList<std::string>(text, "rule", [](const std::string& r) {
    if (r != "paper" && r != "ours") throw std::invalid_argument("rule '" + r + "': expected paper or ours");
    return r;
  });
}

std::vector<bool> parseReplanning(const std::string& text) {
  return parseList<bool>(text, "replanning", [](const std::string& r) {
    if (r != "yes" && r != "no") throw std::invalid_argument("replanning '" + r + "': expected yes or no");
    return r == "yes";
  });
}

std::vector<std::string> parsePlanners(const std::string& text) {
  std::vector<std::string> out;
  for (const execution::PlannerKind k : execution::parsePlannerList(text)) out.push_back(execution::plannerKindName(k));
  return out;
}

std::vector<BenchTask> benchTasks(const BenchParams& p) {
  if (p.runs < 1) throw std::invalid_argument("bench: runs must be at least 1, got " + std::to_string(p.runs));
  if (p.random_tasks < 0)
    throw std::invalid_argument("bench: random tasks must be 0 or more, got " + std::to_string(p.random_tasks));
  if (p.modes.empty()) throw std::invalid_argument("bench: no planner mode given");
  if (p.worlds.empty() || p.rules.empty() || p.replanning.empty())
    throw std::invalid_argument("bench: no world, rule or replanning setting given");
  for (const std::string& m : p.modes) planning::parseMode(m);
  if (p.planners.empty()) throw std::invalid_argument("bench: no planner given");
  std::string planners;
  for (const std::string& name : p.planners) planners += (planners.empty() ? "" : ",") + name;
  parsePlanners(planners);  // validates: known, none twice

  // table IV's two cases, and random tasks from the seed (the rule in execution/bench_tasks.hpp)
  using Case = execution::BenchCase;
  const std::vector<Case> table4 = execution::table4Cases();
  const std::vector<Case> random = execution::randomLyingBoxTasks(p.random_tasks, p.seed, p.object_dims, p.table);

  std::vector<BenchTask> tasks;
  const std::string random_name = "random" + std::to_string(p.random_tasks);
  for (const std::string& world : p.worlds)
  for (const std::string& set : {std::string("table4"), random_name}) {
    const std::vector<Case>& cases = set == "table4" ? table4 : random;
    const int per_case = set == "table4" ? p.runs : 1;
    for (const std::string& planner : p.planners)
      for (const std::string& mode : p.modes) {
        // the RRT with each rule, replanning and open loop (as chosen); the policy once (no rule, per state)
        std::vector<std::pair<std::string, bool>> variants;
        if (planner == "rrt") {
          for (const std::string& rule : p.rules)
            for (const bool replanning : p.replanning) variants.emplace_back(rule, replanning);
        } else {
          variants.emplace_back("-", true);
        }
        for (const auto& [rule, replanning] : variants)
          for (std::size_t ci = 0; ci < cases.size(); ++ci)
            for (int k = 0; k < per_case; ++k) {
              BenchTask t;
              t.world = world;
              t.set = set;
              t.planner = planner;
              t.mode = mode;
              t.rule = rule;
              t.replanning = replanning;
              t.start = cases[ci].start;
              t.goal = cases[ci].goal;
              t.task_id = static_cast<std::int64_t>(ci * 1000 + k + 1);
              t.seed = p.seed + 104729u * (ci * 1000 + k);  // the same noise for every planner
              tasks.push_back(t);
            }
      }
  }
  return tasks;
}

std::vector<BenchRecord> runBenchShard(const std::vector<BenchTask>& tasks, const core::Shard& shard,
                                       const core::ObjectSpec& object, physics::Engine engine,
                                       const ExecSettings& settings, const std::map<std::string, BenchWorld>& worlds,
                                       PlanSource& rrt, PlanSource* policy, bool failures, bool progress) {
  std::vector<std::size_t> mine;
  for (std::size_t i = 0; i < tasks.size(); ++i)
    if (static_cast<int>(i % static_cast<std::size_t>(shard.n)) == shard.k) mine.push_back(i);
  core::Progress bar(shard.n > 1 ? "bench shard " + shardText(shard) : "bench", static_cast<std::int64_t>(mine.size()),
                     progress);
  std::vector<BenchRecord> records;
  records.reserve(mine.size());
  for (const std::size_t i : mine) {
    const BenchTask& b = tasks[i];
    TaskSpec t;
    t.task_id = b.task_id;
    t.seed = b.seed;
    t.object = object;
    t.start = b.start;
    t.goal = b.goal;
    t.rule = b.rule;  // "-" for the policy, which reads no rule
    t.mode = b.mode;
    t.replanning = b.replanning;
    t.engine = engine;
    if (b.planner == "policy" && !policy) throw std::invalid_argument("bench: the policy's tasks need a policy source");
    const auto w = worlds.find(b.world);
    if (w == worlds.end() || !w->second.world) throw std::invalid_argument("bench: no " + b.world + " world given");
    const TaskResult r = execution::runTask(t, settings, *w->second.world, b.planner == "policy" ? *policy : rrt, {},
                                            nullptr, w->second.motions);
    if (!r.reached && failures)
      std::fprintf(stderr, "%s %s %s %s %s %s task %lld (%.3f, %.3f, %d) -> (%.3f, %.3f, %d): %s\n", b.world.c_str(), b.set.c_str(),
                   b.planner.c_str(), b.mode.c_str(), b.rule.c_str(),
                   b.planner == "policy" ? "per-state" : b.replanning ? "replan" : "open-loop",
                   static_cast<long long>(t.task_id), t.start.x, t.start.y, t.start.ori, t.goal.x, t.goal.y,
                   t.goal.ori, r.message.c_str());
    if (!r.reached && failures) {
      // the same task alone, to trace it: its seed and exact poses (the line above rounds them)
      const std::string how = b.planner == "policy" ? " --planner policy"
                              : " --rule " + b.rule + (b.replanning ? "" : " --no-replan");
      const auto pose = [](const core::ObjectPose& q) {  // shortest text that reads back the same doubles
        char x[32], y[32];
        *std::to_chars(x, x + sizeof x - 1, q.x).ptr = '\0';
        *std::to_chars(y, y + sizeof y - 1, q.y).ptr = '\0';
        return std::string(x) + "," + y + "," + std::to_string(q.ori);
      };
      std::fprintf(stderr, "  rerun: pushgrasp-exec --world %s --engine %s --seed %llu run --start %s --goal %s --mode %s%s "
                           "--local  (with the bench's --config, --map, --model)\n",
                   b.world.c_str(), physics::engineName(engine).c_str(), static_cast<unsigned long long>(t.seed),
                   pose(t.start).c_str(), pose(t.goal).c_str(), b.mode.c_str(), how.c_str());
    }
    records.push_back({static_cast<std::int64_t>(i), r.reached, r.actions, r.replans, r.planned_probability, r.arm_contact,
                       r.table_contact, r.tracking_error_sum_m, r.tracked_actions, r.sim_time_s, r.wall_time_s,
                       r.refused_actions, r.cpu_time_s});
    bar.advance();
  }
  bar.finish();
  return records;
}

json benchResult(const BenchParams& params, const std::vector<BenchTask>& tasks,
                 const std::vector<BenchRecord>& records) {
  if (records.size() != tasks.size())
    throw std::invalid_argument("bench: " + std::to_string(records.size()) + " records for " +
                                std::to_string(tasks.size()) + " tasks");
  std::vector<const BenchRecord*> by_index(tasks.size(), nullptr);
  for (const BenchRecord& r : records) {
    if (r.index < 0 || r.index >= static_cast<std::int64_t>(tasks.size()) || by_index[r.index])
      throw std::invalid_argument("bench: task " + std::to_string(r.index) + " is missing, repeated or out of range");
    by_index[r.index] = &r;
  }
  // rows in list order; sums in list order, as one process makes them
  json results = json::array(), timing = json::array();
  for (std::size_t b = 0; b < tasks.size();) {
    std::size_t e = b;
    const auto same = [&](const BenchTask& x, const BenchTask& y) {
      return x.world == y.world && x.set == y.set && x.planner == y.planner && x.mode == y.mode && x.rule == y.rule &&
             x.replanning == y.replanning;
    };
    while (e < tasks.size() && same(tasks[e], tasks[b])) ++e;
    int total = 0, reached = 0, arm_contacts = 0, table_contacts = 0, tracked = 0, refused = 0;
    double actions = 0, replans = 0, planned = 0, tracking = 0, sim_s = 0, wall_s = 0, cpu_s = 0;
    for (std::size_t i = b; i < e; ++i) {
      const BenchRecord& r = *by_index[i];
      ++total;
      reached += r.reached;
      actions += r.actions;
      replans += r.replans;
      planned += r.planned_probability;
      arm_contacts += r.arm_contact;
      table_contacts += r.table_contact;
      refused += r.refused_actions;
      tracking += r.tracking_error_sum_m;
      tracked += r.tracked_actions;
      sim_s += r.sim_time_s;
      wall_s += r.wall_time_s;
      cpu_s += r.cpu_time_s;
    }
    const double rate = total ? static_cast<double>(reached) / total : 0;
    const BenchTask& t = tasks[b];
    results.push_back({{"world", t.world}, {"engine", params.engine}, {"tasks", t.set}, {"planner", t.planner},
                       {"mode", t.mode}, {"rule", t.rule}, {"replanning", t.replanning}, {"runs", total},
                       {"reached", reached}, {"success_rate", rate}, {"mean_actions", actions / total},
                       {"mean_replans", replans / total}, {"mean_planned_probability", planned / total},
                       {"arm_contacts", arm_contacts}, {"table_contacts", table_contacts},
                       {"mean_tracking_error_m", tracked ? tracking / tracked : 0.0}, {"refused_actions", refused}});
    timing.push_back({{"world", t.world}, {"tasks", t.set}, {"planner", t.planner}, {"mode", t.mode}, {"rule", t.rule},
                      {"replanning", t.replanning}, {"sim_time_s", sim_s}, {"wall_time_s", wall_s},
                      {"real_time_factor", wall_s > 0 ? sim_s / wall_s : 0.0}, {"cpu_time_s", cpu_s},
                      {"real_time_factor_cpu", cpu_s > 0 ? sim_s / cpu_s : 0.0}});
    b = e;
  }
  return {{"results", results}, {"provenance", paramsJson(params)}, {"timing", timing}};
}

std::string benchTable(const json& result) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "%-9s %-7s %-6s %-6s %-10s %5s %8s %8s %12s %12s %10s %-6s %-7s %6s %8s %9s %7s %6s\n",
                "tasks", "planner", "mode", "rule", "replanning", "runs", "reached", "rate", "mean_actions",
                "mean_replans", "planned_p", "world", "engine", "arm_c", "table_c", "track_mm", "x_real", "x_cpu");
  out += line;
  const json& timing = result.at("timing");
  std::size_t row = 0;
  for (const json& r : result.at("results")) {
    const double rtf = row < timing.size() ? timing[row].at("real_time_factor").get<double>() : 0.0;
    const double rtf_cpu = row < timing.size() ? timing[row].value("real_time_factor_cpu", 0.0) : 0.0;
    ++row;
    const std::string planner = r.value("planner", std::string("rrt"));
    std::snprintf(line, sizeof line, "%-9s %-7s %-6s %-6s %-10s %5d %8d %7.1f%% %12.2f %12.2f %10.3f %-6s %-7s %6d %8d %9.2f %7.1f %6.1f\n",
                  r.at("tasks").get<std::string>().c_str(), planner.c_str(), r.at("mode").get<std::string>().c_str(),
                  r.at("rule").get<std::string>().c_str(),
                  planner == "policy" ? "per-state" : r.at("replanning").get<bool>() ? "yes" : "no",
                  r.at("runs").get<int>(), r.at("reached").get<int>(), 100 * r.at("success_rate").get<double>(),
                  r.at("mean_actions").get<double>(), r.at("mean_replans").get<double>(),
                  r.at("mean_planned_probability").get<double>(), r.at("world").get<std::string>().c_str(),
                  r.at("engine").get<std::string>().c_str(), r.at("arm_contacts").get<int>(),
                  r.at("table_contacts").get<int>(), 1e3 * r.at("mean_tracking_error_m").get<double>(), rtf, rtf_cpu);
    out += line;
  }
  return out;
}

json benchShardJson(const BenchParams& params, const core::Shard& shard, const std::vector<BenchRecord>& records) {
  json recs = json::array();
  json times = json::array();
  for (const BenchRecord& r : records) {
    recs.push_back({r.index, r.reached, r.actions, r.replans, r.planned_probability, r.arm_contact, r.table_contact,
                    r.tracking_error_sum_m, r.tracked_actions, r.refused_actions});
    times.push_back({r.index, r.sim_time_s, r.wall_time_s, r.cpu_time_s});
  }
  return {{"pushgrasp_bench_shard", kShardFormat}, {"shard", shardText(shard)}, {"params", paramsJson(params)},
          {"records", recs}, {"timing", times}};
}

json mergeBenchShards(const std::vector<fs::path>& files) {
  if (files.empty()) throw std::invalid_argument("merge: give the shard files");
  std::optional<BenchParams> params;
  json params_json;
  std::string first;
  int n = 0;
  std::map<int, std::string> seen;  // shard k -> its file
  std::vector<BenchRecord> records;
  std::vector<BenchTask> tasks;
  for (const fs::path& f : files) {
    const std::string name = f.string();
    json j;
    try {
      j = json::parse(core::readFile(f));
    } catch (const json::exception&) {
      throw std::invalid_argument(name + ": not JSON (truncated or corrupt)");
    }
    core::Shard s;
    BenchParams p;
    std::vector<BenchRecord> mine;
    try {
      if (!j.is_object() || j.value("pushgrasp_bench_shard", 0) != kShardFormat)
        throw std::invalid_argument("not a bench shard file (pushgrasp-exec bench --shard K/N --out FILE)");
      s = core::parseShard(j.at("shard").get<std::string>());
      p = paramsFrom(j.at("params"));
      const json& times = j.at("timing");
      if (!times.is_array() || times.size() != j.at("records").size())
        throw std::invalid_argument(std::to_string(j.at("records").size()) + " records but " +
                                    std::to_string(times.is_array() ? times.size() : 0) + " timing entries");
      std::size_t ri = 0;
      for (const json& r : j.at("records")) {
        if (!r.is_array() || r.size() != 10)
          throw std::invalid_argument("a record is not [index, reached, actions, replans, p, arm_contact, table_contact, "
                                      "tracking_error_sum_m, tracked_actions, refused_actions]");
        BenchRecord b{r[0].get<std::int64_t>(), r[1].get<bool>(), r[2].get<int>(), r[3].get<int>(), r[4].get<double>(),
                      r[5].get<bool>(), r[6].get<bool>(), r[7].get<double>(), r[8].get<int>()};
        b.refused_actions = r[9].get<int>();
        const json& tm = times[ri++];
        if (!tm.is_array() || tm.size() != 4 || tm[0].get<std::int64_t>() != b.index)
          throw std::invalid_argument("timing entry of task " + std::to_string(b.index) +
                                      " is not [index, sim_time_s, wall_time_s, cpu_time_s]");
        b.sim_time_s = tm[1].get<double>();
        b.wall_time_s = tm[2].get<double>();
        b.cpu_time_s = tm[3].get<double>();
        if (b.index < 0 || b.index % s.n != s.k)
          throw std::invalid_argument("record of task " + std::to_string(b.index) + " does not belong to shard " +
                                      shardText(s));
        mine.push_back(b);
      }
    } catch (const json::exception& e) {
      throw std::invalid_argument(name + ": " + e.what());
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(name + ": " + e.what());
    }
    if (!params) {
      params = p;
      params_json = j.at("params");
      first = name;
      n = s.n;
      tasks = benchTasks(p);
    } else if (j.at("params") != params_json) {
      throw std::invalid_argument(name + ": another benchmark than " + first +
                                  " (its seed, runs, worlds, modes, planners, rules, replanning, engine, config, map or model differ)");
    } else if (s.n != n) {
      throw std::invalid_argument(name + ": shard " + shardText(s) + " of " + std::to_string(s.n) + " shards, " +
                                  first + " is one of " + std::to_string(n));
    }
    if (seen.count(s.k)) throw std::invalid_argument(name + ": shard " + shardText(s) + " is also in " + seen[s.k]);
    seen[s.k] = name;
    std::size_t expected = 0;
    for (std::size_t i = static_cast<std::size_t>(s.k); i < tasks.size(); i += static_cast<std::size_t>(s.n)) ++expected;
    if (mine.size() != expected)
      throw std::invalid_argument(name + ": " + std::to_string(mine.size()) + " records, shard " + shardText(s) + " has " +
                                  std::to_string(expected) + " tasks");
    records.insert(records.end(), mine.begin(), mine.end());
  }
  if (static_cast<int>(seen.size()) != n) {
    std::string missing;
    for (int k = 0; k < n; ++k)
      if (!seen.count(k)) missing += (missing.empty() ? "" : ", ") + std::to_string(k) + "/" + std::to_string(n);
    throw std::invalid_argument("merge: shard " + missing + " missing");
  }
  try {
    return benchResult(*params, tasks, records);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(first + ": " + e.what());
  }
}

fs::path benchShardPath(const fs::path& out, const core::Shard& s) {
  if (s.n == 1) return out;
  fs::path p = out;
  p.replace_filename(out.stem().string() + ".shard" + std::to_string(s.k) + "of" + std::to_string(s.n) +
                     out.extension().string());
  return p;
}

std::string configFolderHash(const fs::path& config_file) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(config_file.parent_path()))
    if (e.is_regular_file() && (e.path().extension() == ".yaml" || e.path().extension() == ".yml"))
      files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::string all;
  for (const fs::path& f : files) all += f.filename().string() + "\n" + core::readFile(f) + "\n";
  return core::hashHex(all);
}

}  // namespace pushgrasp::exec_app
