// pushgrasp-report: PNG figures of plans (paper fig. 9), reach maps (fig. 8, 10) and push-model
// rows (fig. 6), rendered off-screen (OSMesa) with Cairo text.

#include "arm.hpp"
#include "figures.hpp"
#include "learning_curve.hpp"
#include "policy_page.hpp"
#include "report_io.hpp"
#include "run_log.hpp"

#include "pushgrasp/core/util.hpp"
#include "pushgrasp/messaging/files.hpp"
#include "pushgrasp/render/image.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace pushgrasp;
namespace fs = std::filesystem;

struct Common {
  std::string config = core::defaultConfigPath().string();
  bool json = false;
  std::string out;
};

/// The object a plan moved: a class name ("SSL") or an object name from config/objects.yaml.
const core::ObjectSpec& findObject(const core::Config& cfg, const std::string& which) {
  for (const auto& o : cfg.objects)
    if (o.name == which || core::className(o.cls) == which) return o;
  std::string names;
  for (const auto& o : cfg.objects) names += (names.empty() ? "" : ", ") + o.name + "/" + core::className(o.cls);
  throw std::invalid_argument("--object '" + which + "': not in " + cfg.file.string() + " (" + names + ")");
}

void printFiles(const Common& c, const std::vector<fs::path>& files) {
  if (c.json) {
    nlohmann::json j;
    j["files"] = nlohmann::json::array();
    for (const auto& f : files) j["files"].push_back(f.string());
    std::cout << j.dump() << '\n';
  } else {
    for (const auto& f : files) std::cout << f.string() << '\n';
  }
}

std::pair<int, int> parsePair(const std::string& text, const char* what) {
  const std::vector<double> v = core::parseNumbers(text, what);
  if (v.size() != 2 || v[0] != static_cast<int>(v[0]) || v[1] != static_cast<int>(v[1]))
    throw std::invalid_argument(std::string(what) + " '" + text + "': expected two integers A,B");
  return {static_cast<int>(v[0]), static_cast<int>(v[1])};
}

std::string html(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

std::string cm(double m) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f cm", 100 * m);
  return buf;
}

report::PlanFigureOptions planOptions(const core::Config& cfg, const core::ObjectSpec& spec, int width,
                                      int height, bool no_tree) {
  report::PlanFigureOptions opt;
  opt.dims = spec.dims;
  opt.object_label = core::className(spec.cls) + (spec.name.empty() ? "" : " " + spec.name);
  opt.table = cfg.table;
  opt.view_width = width;
  opt.view_height = height;
  opt.draw_tree = !no_tree;
  return opt;
}

/// One page per plan of each task, and index.html linking them with the numbers.
std::vector<fs::path> runReport(const core::Config& cfg, const core::ObjectSpec& fallback,
                                const fs::path& log_file, const fs::path& out, int width, int height) {
  const report::RunLog log = report::readRunLog(log_file);
  if (log.tasks.empty())
    throw std::invalid_argument(log_file.string() + ": no tasks in the log (" + std::to_string(log.events) +
                                " events; expected PUSHGRASP_TASK, PUSHGRASP_PLAN, PUSHGRASP_EXEC_STATUS)");
  report::prepareOutDir(out);
  std::vector<fs::path> written;
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>pushgrasp run report</title>\n"
    << "<style>body{font-family:'DejaVu Sans',sans-serif;margin:2em;max-width:1500px}"
    << "table{border-collapse:collapse;margin:0.5em 0}td,th{border:1px solid #bbb;padding:3px 8px;text-align:left}"
    << "img{max-width:100%;border:1px solid #ddd;margin:0.5em 0}.reached{color:#1a7f1a}.failed{color:#b00}</style>"
    << "</head><body>\n<h1>Run report</h1>\n<p>log: <code>" << html(log_file.filename().string()) << "</code>, "
    << log.events << " events, " << log.tasks.size() << " task(s)"
    << (log.undecodable ? ", " + std::to_string(log.undecodable) + " undecodable messages skipped" : "")
    << "</p>\n";
  for (const auto& t : log.tasks) {
    const core::ObjectSpec& spec = t.has_object ? t.object : fallback;
    const std::string state = t.last_status ? t.last_status->state : "no status";
    h << "<h2>Task " << t.task_id << ": <span class=\"" << html(state) << "\">" << html(state) << "</span></h2>\n<table>\n";
    auto row = [&](const std::string& k, const std::string& v) {
      h << "<tr><th>" << html(k) << "</th><td>" << html(v) << "</td></tr>\n";
    };
    row("object", core::className(spec.cls) + " " + spec.name);
    if (t.has_object || t.has_task) {
      row("start", report::poseText(t.start));
      row("goal", report::poseText(t.goal));
    }
    if (!t.mode.empty()) row("mode", t.mode);
    if (!t.engine.empty()) row("engine", t.engine);
    row("plans (first + replans)", std::to_string(t.plans.size()));
    row("observed states", std::to_string(t.observed.size()));
    if (t.last_status) {
      const auto& s = *t.last_status;
      row("actions executed", std::to_string(s.actions_done));
      row("replans", std::to_string(s.replans));
      row("final pose (observed)", report::poseText(s.pose));
      row("final distance to goal", cm(s.distance_m));
      char p[32];
      std::snprintf(p, sizeof p, "%.3f", s.planned_probability);
      row("planned success probability", p);
      if (!s.message.empty()) row("message", s.message);
    }
    h << "</table>\n";
    for (std::size_t k = 0; k < t.plans.size(); ++k) {
      const planning::Plan& plan = t.plans[k];
      report::PlanFigureOptions opt = planOptions(cfg, spec, width, height, false);
      opt.observed = t.observed;
      opt.title = "Task " + std::to_string(t.task_id) + ", plan " + std::to_string(k + 1) + " of " +
                  std::to_string(t.plans.size()) + (k == 0 ? "" : " (replan)") + ": " + state;
      if (t.last_status) {
        const auto& s = *t.last_status;
        opt.extra_lines.push_back("executed: " + s.state + ", " + std::to_string(s.actions_done) + " actions, " +
                                  std::to_string(s.replans) + " replans, final error " + cm(s.distance_m));
        opt.extra_lines.push_back("observed final: " + report::poseText(s.pose));
      }
      const report::PlanFigure f = report::drawPlan(plan, opt);
      const std::string name = "task_" + std::to_string(t.task_id) + "_plan_" + std::to_string(k + 1) + ".png";
      written.push_back(report::writePng(out, name, render::encodePng(f.page)));
      h << "<h3>Plan " << (k + 1) << (k == 0 ? "" : " (replan)") << ": request " << plan.request_id << ", "
        << plan.actions.size() << " actions, cost " << plan.cost << ", success probability "
        << plan.success_probability << ", " << plan.time_ms << " ms</h3>\n"
        << "<a href=\"" << name << "\"><img src=\"" << name << "\" alt=\"" << name << "\"></a>\n";
    }
    if (t.plans.empty()) h << "<p>No plan was logged for this task.</p>\n";
  }
  h << "</body></html>\n";
  const fs::path index = out / "index.html";
  core::writeFileAtomic(index, h.str());
  written.push_back(index);
  return written;
}

}  // namespace

int main(int argc, char** argv) {
  return core::guardedMain([&]() -> int {
    CLI::App app{"pushgrasp-report: PNG figures of plans, reach maps and push models"};
    app.require_subcommand(1);
    Common common;
    app.add_option("--config", common.config, "top-level config (table and objects)")->capture_default_str();
    app.add_flag("--json", common.json, "print the files written as JSON");
    app.footer(
        "Examples:\n"
        "  pushgrasp-report plan --plan data/plan.pgplan --object SSL --out data/report\n"
        "  pushgrasp-report map data/icub.pgmap --out data/report\n"
        "  pushgrasp-report map data/icub.pgmap --compare data/ubiquitous.pgmap --cell 4,3 --out r\n"
        "  pushgrasp-report model data/models/SSL.pgmodel --row 36,0 --out data/report\n"
        "  pushgrasp-report run data/runs/demo.lcmlog --out data/report/demo\n"
        "  pushgrasp-report policy data/case1.pgpolicy --out data/report   # pushgrasp-plan policy --out\n"
        "Distances in the figures are in cm, orientations are table II indices with their\n"
        "fixed-XYZ angles. The same input always gives byte-identical PNGs.");

    // plan
    auto* plan_cmd = app.add_subcommand("plan", "a plan as in fig. 9: perspective and top view");
    std::string plan_file, plan_log, object = "SSL";
    std::int64_t request_id = -1;
    bool no_tree = false, arm = false;
    int arm_action = 0;
    std::uint64_t seed = 1;
    int width = 760, height = 600;
    auto* plan_opt = plan_cmd->add_option("--plan", plan_file, "plan file (.pgplan)");
    auto* log_opt = plan_cmd->add_option("--log", plan_log, "a captured run (.lcmlog): draws a plan from it");
    plan_opt->excludes(log_opt);
    plan_cmd->add_option("--request", request_id, "with --log: the plan answering this request (default: the last)")
        ->needs(log_opt);
    plan_cmd->add_option("--object", object,
                         "the object planned: class (SSL) or name from objects.yaml (a log's own request wins)")
        ->capture_default_str();
    plan_cmd->add_option("--width", width, "width of each view, px")->check(CLI::Range(200, 2000))->capture_default_str();
    plan_cmd->add_option("--height", height, "height of each view, px")->check(CLI::Range(200, 2000))->capture_default_str();
    plan_cmd->add_flag("--no-tree", no_tree, "do not draw the RRT's edges");
    plan_cmd->add_flag("--arm", arm, "draw the arm (IK of each action's gripper pose) with its tool frame");
    plan_cmd->add_option("--arm-action", arm_action, "with --arm: only at this action (1-based; 0 = every action)")
        ->check(CLI::NonNegativeNumber)->capture_default_str();
    plan_cmd->add_option("--seed", seed, "with --arm: seed of the IK restarts (same seed, same image)")->check(core::seedProblem)
        ->capture_default_str();
    plan_cmd->add_option("--out", common.out, "output folder")->required();
    plan_cmd->footer("Writes plan_<request>.png (page), plan_<request>_perspective.png and plan_<request>_top.png.\n"
                     "Example: pushgrasp-report plan --plan p.pgplan --out report\n"
                     "         pushgrasp-report plan --log run.lcmlog --request 4 --out report");

    // run
    auto* run_cmd = app.add_subcommand("run", "a captured run: one page per plan of each task + index.html");
    std::string run_file;
    run_cmd->add_option("LOG", run_file, "lcm-logger log of the run (.lcmlog)")->required();
    run_cmd->add_option("--out", common.out, "output folder")->required();
    run_cmd->add_option("--object", object, "object when the log has no task or request for it")->capture_default_str();
    run_cmd->footer("Writes task_<id>_plan_<k>.png and index.html (open it in a browser).\n"
                    "Example: pushgrasp-report run build/data/runs/demo.lcmlog --out build/data/reports/demo");

    // map
    auto* map_cmd = app.add_subcommand("map", "a reach map as in fig. 8 (and fig. 10 with --compare)");
    std::string map_file, compare_file, cell_text, labels_text;
    int level = 0;
    map_cmd->add_option("FILE", map_file, "reach map (.pgmap)")->required();
    map_cmd->add_option("--compare", compare_file, "a second map drawn beside the first");
    map_cmd->add_option("--level", level, "grid level iz (0 = lowest)")->capture_default_str();
    map_cmd->add_option("--cell", cell_text, "IX,IY: also draw this cell's orientations");
    map_cmd->add_option("--labels", labels_text, "A,B: panel labels (default: robot names)");
    map_cmd->add_option("--out", common.out, "output folder")->required();
    map_cmd->footer("Writes map.png, and map_cell_<ix>_<iy>.png with --cell.\n"
                    "Example: pushgrasp-report map icub.pgmap --compare ubiquitous.pgmap --out report");

    // model
    auto* model_cmd = app.add_subcommand("model", "one push-model row as in fig. 6");
    std::string model_file, row_text;
    model_cmd->add_option("FILE", model_file, "model file (.pgmodel)")->required();
    model_cmd->add_option("--row", row_text, "ORI,PART: orientation 0..71 and object part")->required();
    model_cmd->add_option("--out", common.out, "output folder")->required();
    model_cmd->footer("Writes model_<class>_ori<ORI>_part<PART>.png.\n"
                      "Example: pushgrasp-report model SSL.pgmodel --row 36,0 --out report");

    // learning
    auto* learning_cmd = app.add_subcommand("learning", "the learning curve of a pushgrasp-exec bench-learning --json result");
    std::string learning_file;
    learning_cmd->add_option("RESULT", learning_file, "bench-learning result (.json)")->required();
    learning_cmd->add_option("--out", common.out, "output folder")->required();
    learning_cmd->footer("Writes learning.png: success per window of tasks, with learning and without (the control).\n"
                         "Example: pushgrasp-exec bench-learning --engine ode --json > r.json\n"
                         "         pushgrasp-report learning r.json --out report");

    // policy
    auto* policy_cmd = app.add_subcommand("policy", "the optimal policy's success probability over the table, per "
                                                    "orientation class of the start (fig. 8's layout)");
    std::string policy_file;
    policy_cmd->add_option("FILE", policy_file, "policy file (.pgpolicy of pushgrasp-plan policy --out)")->required();
    policy_cmd->add_option("--out", common.out, "output folder")->required();
    policy_cmd->footer("Writes policy.png (per class of start orientations: the mean over its 12 yaws at each table\n"
                       "point) and policy_best.png (the best yaw); the goal's point is outlined in red.\n"
                       "Example: pushgrasp-plan policy --goal 0.10,0.20,0:-90:0 --out case1.pgpolicy\n"
                       "         pushgrasp-report policy case1.pgpolicy --out report");

    try {
      app.parse(argc, argv);
    } catch (const CLI::CallForHelp&) {
      std::cout << app.help();
      return 0;
    } catch (const CLI::ParseError& e) {
      if (e.get_exit_code() == 0) return app.exit(e);
      throw std::invalid_argument(e.what());
    }

    std::vector<fs::path> written;
    const fs::path out = common.out;
    if (*plan_cmd) {
      if (plan_file.empty() && plan_log.empty()) throw std::invalid_argument("plan: give --plan FILE or --log FILE");
      const core::Config cfg = core::loadConfig(common.config);
      core::ObjectSpec spec = findObject(cfg, object);
      planning::Plan plan;
      if (!plan_file.empty()) {
        plan = report::readPlan(plan_file);
      } else {
        const report::RunLog log = report::readRunLog(plan_log);
        if (log.plans.empty()) throw std::invalid_argument(plan_log + ": no PUSHGRASP_PLAN message in the log");
        if (request_id < 0) {
          plan = log.plans.back();
        } else {
          std::string ids;
          bool found = false;
          for (const auto& p : log.plans) {
            ids += (ids.empty() ? "" : ", ") + std::to_string(p.request_id);
            if (p.request_id == request_id) {
              plan = p;
              found = true;
            }
          }
          if (!found)
            throw std::invalid_argument("--request " + std::to_string(request_id) + ": no such plan in " + plan_log +
                                        " (requests: " + ids + ")");
        }
        const auto it = log.request_objects.find(plan.request_id);
        if (it != log.request_objects.end()) spec = it->second;
      }
      report::PlanFigureOptions opt = planOptions(cfg, spec, width, height, no_tree);
      if (arm) {
        const kinematics::Robot robot = kinematics::loadRobot(cfg.robot_file, cfg.table);
        const report::ArmDrawing a = report::armAtActions(robot, plan, spec.dims, arm_action - 1, seed);
        opt.arm_at_action = a.arms;
        opt.tool_frames_W = a.tools_W;
        std::string drawn;
        for (int i : a.actions) drawn += (drawn.empty() ? "" : ",") + std::to_string(i + 1);
        opt.extra_lines.push_back("arm (" + robot.name + ") at action(s) " + (drawn.empty() ? "none" : drawn) +
                                  (a.unsolved ? ", " + std::to_string(a.unsolved) + " without IK solution" : "") +
                                  "; tool frame G1: x thumb (red), y arm (green), z (blue)");
      }
      report::prepareOutDir(out);
      const report::PlanFigure f = report::drawPlan(plan, opt);
      const std::string base = "plan_" + std::to_string(plan.request_id);
      written.push_back(report::writePng(out, base + ".png", render::encodePng(f.page)));
      written.push_back(report::writePng(out, base + "_perspective.png", render::encodePng(f.perspective)));
      written.push_back(report::writePng(out, base + "_top.png", render::encodePng(f.top_down)));
    } else if (*map_cmd) {
      report::MapFigureOptions opt;
      opt.level = level;
      if (!cell_text.empty()) opt.cell = parsePair(cell_text, "--cell");
      const reachability::ReachMap map = report::readReachMap(map_file);
      std::optional<reachability::ReachMap> other;
      if (!compare_file.empty()) other = report::readReachMap(compare_file);
      opt.label = map.provenance.robot.empty() ? fs::path(map_file).stem().string() : map.provenance.robot;
      if (other)
        opt.compare_label = other->provenance.robot.empty() ? fs::path(compare_file).stem().string()
                                                            : other->provenance.robot;
      if (!labels_text.empty()) {
        const auto comma = labels_text.find(',');
        opt.label = labels_text.substr(0, comma);
        if (comma != std::string::npos) opt.compare_label = labels_text.substr(comma + 1);
      }
      report::prepareOutDir(out);
      const report::MapFigure f = report::drawMap(map, other ? &*other : nullptr, opt);
      written.push_back(report::writePng(out, "map.png", render::encodePng(f.counts.image)));
      if (f.cell_detail)
        written.push_back(report::writePng(
            out, "map_cell_" + std::to_string(opt.cell->first) + "_" + std::to_string(opt.cell->second) + ".png",
            render::encodePng(f.cell_detail->image)));
    } else if (*run_cmd) {
      const core::Config cfg = core::loadConfig(common.config);
      written = runReport(cfg, findObject(cfg, object), run_file, out, width, height);
    } else if (*learning_cmd) {
      nlohmann::json result;
      try {
        result = nlohmann::json::parse(core::readFile(learning_file));
      } catch (const nlohmann::json::exception& e) {
        throw std::invalid_argument(learning_file + ": not JSON (" + std::string(e.what()) + ")");
      }
      const render::Image im = report::drawLearningCurve(result, learning_file);
      report::prepareOutDir(out);
      written.push_back(report::writePng(out, "learning.png", render::encodePng(im)));
    } else if (*policy_cmd) {
      const planning::Policy pol = messaging::loadPolicy(policy_file);
      const render::HeatMapFigure mean = report::drawPolicy(pol, report::YawSummary::Mean);
      const render::HeatMapFigure best = report::drawPolicy(pol, report::YawSummary::Best);
      report::prepareOutDir(out);
      written.push_back(report::writePng(out, "policy.png", render::encodePng(mean.image)));
      written.push_back(report::writePng(out, "policy_best.png", render::encodePng(best.image)));
    } else if (*model_cmd) {
      const auto [ori, part] = parsePair(row_text, "--row");
      const learning::PushModel model = report::readPushModel(model_file);
      const render::Image im = report::drawPushRow(model, ori, part);  // checks the row first
      report::prepareOutDir(out);
      written.push_back(report::writePng(out,
                                         "model_" + core::className(model.objectClass()) + "_ori" +
                                             std::to_string(ori) + "_part" + std::to_string(part) + ".png",
                                         render::encodePng(im)));
    }
    printFiles(common, written);
    return 0;
  });
}
