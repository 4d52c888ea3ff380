// pushgrasp-report: PNG figures of plans (paper fig. 9), reach maps (fig. 8, 10) and push-model
// rows (fig. 6), rendered off-screen (OSMesa) with Cairo text.

#include "arm.hpp"
#include "figures.hpp"
#include "learning_curve.hpp"
#include "policy_page.hpp"
#include "report_io.hpp"
#include "robot_view.hpp"
#include "run_log.hpp"
#include "run_report.hpp"
#include "watch.hpp"

#include "pushgrasp/app/cli.hpp"
#include "pushgrasp/core/util.hpp"
#include "pushgrasp/messaging/files.hpp"
#include "pushgrasp/messaging/bus.hpp"
#include "pushgrasp/render/image.hpp"
#include "pushgrasp/render/renderer.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace pushgrasp;
namespace fs = std::filesystem;


/// The object a plan moved: a class name ("SSL") or an object name from config/objects.yaml.
const core::ObjectSpec& findObject(const core::Config& cfg, const std::string& which) {
  for (const auto& o : cfg.objects)
    if (o.name == which || core::className(o.cls) == which) return o;
  std::string names;
  for (const auto& o : cfg.objects) names += (names.empty() ? "" : ", ") + o.name + "/" + core::className(o.cls);
  throw std::invalid_argument("--object '" + which + "': not in " + cfg.file.string() + " (" + names + ")");
}

void printFiles(bool json, const std::vector<fs::path>& files) {
  if (json) {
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

}  // namespace

int main(int argc, char** argv) {
  return core::guardedMain([&]() -> int {
    CLI::App app{"pushgrasp-report: PNG figures of plans, reach maps, push models, optimal policies, the robot "
                 "and whole runs (from files, a captured log, or a live run)"};
    app::GlobalOptions g;
    app::addGlobalOptions(app, g);
    app.require_subcommand(1);
    std::string out_dir;
    app.footer(
        "A subcommand that reads a file takes it as its argument (plan FILE, or plan --log RUN.lcmlog; run LOG;\n"
        "map FILE; model FILE; learning RESULT; policy FILE), writes into --out DIR and prints the files\n"
        "written (--json: {\"files\": [...]}).\n"
        "Global options (--config, --json, --quiet/--no-progress, --lcm-url, --seed) go before or after the\n"
        "subcommand. --config: the table, objects and robot drawn; --lcm-url: where watch listens; --seed:\n"
        "the IK restarts of plan --arm and robot --at (default 1, same seed, same image); --quiet: watch logs\n"
        "warnings only.\n\n"
        "Examples:\n"
        "  pushgrasp-report plan case1.pgplan --object SSL --out report   # pushgrasp-plan solve --out\n"
        "  pushgrasp-report map build/data/iCubLisboa01.pgmap --out report\n"
        "  pushgrasp-report map build/data/iCubLisboa01.pgmap --compare all.pgmap --cell 4,3 --out report\n"
        "                                 # all.pgmap: pushgrasp-reach build --ubiquitous --out all.pgmap\n"
        "  pushgrasp-report model build/data/models/SSL.pgmodel --row 36,0 --out report\n"
        "  pushgrasp-report run build/data/runs/demo.lcmlog --out report/demo   # tools/demo's last run\n"
        "  pushgrasp-report policy build/data/case2.pgpolicy --out report   # pushgrasp-plan policy --out\n"
        "  pushgrasp-report watch --out report/live --tasks 1 --timeout 300   # a live run's pages as its plans arrive\n"
        "  pushgrasp-report --json map build/data/iCubLisboa01.pgmap --out report   # globals on either side\n"
        "Distances in the figures are in cm, orientations are table II indices with their\n"
        "fixed-XYZ angles. The same input always gives byte-identical PNGs.");

    // plan
    auto* plan_cmd = app.add_subcommand("plan", "a plan as in fig. 9: perspective and top view");
    std::string plan_file, plan_log, object = "SSL";
    std::int64_t request_id = -1;
    bool no_tree = false, arm = false;
    int arm_action = 0;
    int width = 760, height = 600;
    auto* plan_opt = plan_cmd->add_option("FILE", plan_file, "plan file (.pgplan of pushgrasp-plan solve --out)");
    auto* log_opt = plan_cmd->add_option("--log", plan_log, "instead of FILE: a captured run (.lcmlog); draws a plan from it");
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
    plan_cmd->add_option("--out", out_dir, "output folder")->required();
    plan_cmd->footer("Writes plan_<request>.png (page), plan_<request>_perspective.png and plan_<request>_top.png.\n"
                     "With --arm, --seed (global) seeds the IK restarts (default 1).\n"
                     "Example: pushgrasp-report plan case1.pgplan --out report\n"
                     "         pushgrasp-report plan case1.pgplan --arm --arm-action 1 --seed 2 --out report\n"
                     "         pushgrasp-report plan --log build/data/runs/demo.lcmlog --request 1000 --out report   # task 1's first plan");

    // run
    auto* run_cmd = app.add_subcommand("run", "a captured run: one page per plan of each task + index.html");
    std::string run_file;
    run_cmd->add_option("LOG", run_file, "lcm-logger log of the run (.lcmlog)")->required();
    run_cmd->add_option("--out", out_dir, "output folder")->required();
    run_cmd->add_option("--object", object, "object when the log has no task or request for it")->capture_default_str();
    run_cmd->footer("Writes task_<id>_plan_<k>.png and index.html (open it in a browser).\n"
                    "Example: pushgrasp-report run build/data/runs/demo.lcmlog --out build/data/reports/demo");

    // watch
    auto* watch_cmd = app.add_subcommand("watch", "a live run: its pages rendered as the plans arrive");
    int watch_tasks = 0;
    double watch_timeout = 0;
    watch_cmd->add_option("--out", out_dir, "output folder")->required();
    watch_cmd->add_option("--tasks", watch_tasks, "stop after this many tasks ended (0: until SIGINT/SIGTERM)")
        ->check(CLI::Range(0, 1000000))->capture_default_str();
    watch_cmd->add_option("--timeout", watch_timeout, "stop after this many seconds (0: no limit)")
        ->check(CLI::Range(0.0, 1e7))->capture_default_str();
    watch_cmd->add_option("--object", object, "object when the traffic has no task or request for it")->capture_default_str();
    watch_cmd->footer("Listens to PUSHGRASP_TASK, _PLAN_REQUEST, _PLAN, _OBJECT_STATE and _EXEC_STATUS and writes the\n"
                      "pages of `run` (task_<id>_plan_<k>.png, index.html) as each plan arrives and as each task\n"
                      "ends, every file written atomically. Heartbeat: pushgrasp-report. Exit 1 when --timeout\n"
                      "passes before --tasks tasks ended.\n"
                      "Example: pushgrasp-report watch --out build/data/reports/live --tasks 1 --timeout 300\n"
                      "         (then send a task: tools/python/pushgrasp_client.py task ...)");

    // map
    auto* map_cmd = app.add_subcommand("map", "a reach map as in fig. 8 (and fig. 10 with --compare)");
    std::string map_file, compare_file, cell_text, labels_text;
    int level = 0;
    map_cmd->add_option("FILE", map_file, "reach map (.pgmap)")->required();
    map_cmd->add_option("--compare", compare_file, "a second map drawn beside the first");
    map_cmd->add_option("--level", level, "grid level iz (0 = lowest)")->check(CLI::Range(0, 1000))->capture_default_str();
    map_cmd->add_option("--cell", cell_text, "IX,IY: also draw this cell's orientations");
    map_cmd->add_option("--labels", labels_text, "A,B: panel labels (default: robot names)");
    map_cmd->add_option("--out", out_dir, "output folder")->required();
    map_cmd->footer("Writes map.png, and map_cell_<ix>_<iy>.png with --cell.\n"
                    "Example: pushgrasp-report map build/data/iCubLisboa01.pgmap --compare all.pgmap --out report");

    // robot
    auto* robot_cmd = app.add_subcommand("robot", "the robot's collision model over the table at a posture (PNG)");
    std::string joints_text, at_text;
    int robot_width = 900, robot_height = 700;
    auto* joints_opt = robot_cmd->add_option("--joints", joints_text,
                                             "J1,...,Jn: the posture, degrees, one per chain joint in chain order "
                                             "(pushgrasp-reach robot lists them); default: the first IK seed");
    auto* at_opt = robot_cmd->add_option("--at", at_text,
                                         "X,Y,Z,ORI: the posture IK finds for the tool at (X, Y, Z) m in the table "
                                         "frame with table II orientation ORI (0..71)");
    joints_opt->excludes(at_opt);
    robot_cmd->add_option("--width", robot_width, "image width, px")->check(CLI::Range(200, 2000))->capture_default_str();
    robot_cmd->add_option("--height", robot_height, "image height, px")->check(CLI::Range(200, 2000))->capture_default_str();
    robot_cmd->add_option("--out", out_dir, "output folder")->required();
    robot_cmd->footer("Writes robot.png: the shapes the reach maps check (URDF meshes grey, URDF boxes/cylinders/\n"
                      "spheres blue, collision.extra capsules orange, gripper shapes darker, anything touching the\n"
                      "table or a checked link pair red) and the tool frame G1 (x red, y green, z blue).\n"
                      "With --at, --seed (global) seeds the IK restarts (default 1).\n"
                      "Examples:\n"
                      "  pushgrasp-report robot --out build/data/reports/robot\n"
                      "  pushgrasp-report robot --at 0.15,0.10,0.05,18 --out r\n"
                      "  pushgrasp-report robot --joints 0,0,0,-30,30,0,45,0,0,0 --out r");

    // model
    auto* model_cmd = app.add_subcommand("model", "one push-model row as in fig. 6");
    std::string model_file, row_text;
    model_cmd->add_option("FILE", model_file, "model file (.pgmodel)")->required();
    model_cmd->add_option("--row", row_text, "ORI,PART: orientation 0..71 and object part")->required();
    model_cmd->add_option("--out", out_dir, "output folder")->required();
    model_cmd->footer("Writes model_<class>_ori<ORI>_part<PART>.png.\n"
                      "Example: pushgrasp-report model build/data/models/SSL.pgmodel --row 36,0 --out report");

    // learning
    auto* learning_cmd = app.add_subcommand("learning", "the learning curve of a pushgrasp-exec bench-learning --json result");
    std::string learning_file;
    learning_cmd->add_option("RESULT", learning_file, "bench-learning result (.json)")->required();
    learning_cmd->add_option("--out", out_dir, "output folder")->required();
    learning_cmd->footer("Writes learning.png: success per window of tasks, with learning and without (the control).\n"
                         "Example: pushgrasp-exec bench-learning --engine ode --json > r.json\n"
                         "         pushgrasp-report learning r.json --out report");

    // policy
    auto* policy_cmd = app.add_subcommand("policy", "the optimal policy's success probability over the table, per "
                                                    "orientation class of the start (fig. 8's layout)");
    std::string policy_file;
    policy_cmd->add_option("FILE", policy_file, "policy file (.pgpolicy of pushgrasp-plan policy --out)")->required();
    policy_cmd->add_option("--out", out_dir, "output folder")->required();
    policy_cmd->footer("Writes policy.png (per class of start orientations: the mean over its 12 yaws at each table\n"
                       "point) and policy_best.png (the best yaw); the goal's point is outlined in red.\n"
                       "Example: pushgrasp-plan policy --goal 0.10,0.20,0:-90:0 --out case1.pgpolicy\n"
                       "         pushgrasp-report policy case1.pgpolicy --out report");

    if (const auto code = app::parseCommandLine(app, argc, argv)) return *code;
    const std::uint64_t seed = g.seedOr(1);

    std::vector<fs::path> written;
    const fs::path out = out_dir;
    if (*plan_cmd) {
      if (plan_file.empty() && plan_log.empty()) throw std::invalid_argument("plan: give a plan FILE or --log RUN.lcmlog");
      const core::Config cfg = core::loadConfig(g.configPath());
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
      report::PlanFigureOptions opt = report::planOptions(cfg, spec, width, height, no_tree);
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
      const core::Config cfg = core::loadConfig(g.configPath());
      written = report::writeRunReport(cfg, findObject(cfg, object), run_file, out, width, height);
    } else if (*watch_cmd) {
      const core::Config cfg = core::loadConfig(g.configPath());
      const report::WatchResult w =
          report::watchRun(cfg, findObject(cfg, object), out, g.lcmUrl(), watch_tasks, watch_timeout, width, height, g.quiet);
      printFiles(g.json, w.files);
      return w.tasks_ended >= watch_tasks ? 0 : 1;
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
    } else if (*robot_cmd) {
      const core::Config cfg = core::loadConfig(g.configPath());
      const kinematics::Robot robot = kinematics::loadRobot(cfg.robot_file, cfg.table);
      std::vector<double> joints;
      if (!joints_text.empty()) joints = core::parseNumbers(joints_text, "--joints");
      std::optional<std::array<double, 4>> at;
      if (!at_text.empty()) {
        const std::vector<double> v = core::parseNumbers(at_text, "--at");
        if (v.size() != 4) throw std::invalid_argument("--at: expected X,Y,Z,ORI, got '" + at_text + "'");
        at = std::array<double, 4>{v[0], v[1], v[2], v[3]};
      }
      const Eigen::VectorXd q = report::robotPosture(robot, joints, at, seed);
      const report::RobotDrawing d = report::drawRobot(robot, q, cfg.table);
      render::RenderOptions ro;
      ro.width = robot_width;
      ro.height = robot_height;
      const render::Image im = render::renderScene(d.scene, d.camera, ro);
      report::prepareOutDir(out);
      written.push_back(report::writePng(out, "robot.png", render::encodePng(im)));
      if (!g.json) {
        std::string posture, touching;
        for (Eigen::Index i = 0; i < q.size(); ++i) {
          char b[32];
          std::snprintf(b, sizeof b, "%s%.1f", i ? "," : "", q[i] * 180.0 / M_PI);
          posture += b;
        }
        for (const auto& t : d.touching) touching += (touching.empty() ? "" : ", ") + t;
        std::cout << robot.name << " at joints " << posture << " deg: " << d.shapes << " shapes, "
                  << (touching.empty() ? "nothing touches" : "touching: " + touching) << '\n';
      }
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
    printFiles(g.json, written);
    return 0;
  });
}
