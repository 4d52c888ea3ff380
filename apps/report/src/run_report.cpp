#include "run_report.hpp"

#include "arm.hpp"
#include "report_io.hpp"

#include "pushgrasp/core/util.hpp"
#include "pushgrasp/render/image.hpp"

#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace pushgrasp::report {

namespace fs = std::filesystem;

namespace {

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

}  // namespace

PlanFigureOptions planOptions(const core::Config& cfg, const core::ObjectSpec& spec, int width, int height,
                              bool no_tree) {
  PlanFigureOptions opt;
  opt.dims = spec.dims;
  opt.object_label = core::className(spec.cls) + (spec.name.empty() ? "" : " " + spec.name);
  opt.table = cfg.table;
  opt.view_width = width;
  opt.view_height = height;
  opt.draw_tree = !no_tree;
  return opt;
}

RunReportWriter::RunReportWriter(const core::Config& cfg, const core::ObjectSpec& fallback, fs::path out,
                                 std::string source, int width, int height)
    : cfg_(cfg), fallback_(fallback), out_(std::move(out)), source_(std::move(source)), width_(width), height_(height) {
  prepareOutDir(out_);
}

std::vector<fs::path> RunReportWriter::renderTask(const LoggedTask& t) {
  std::vector<fs::path> written;
  const core::ObjectSpec& spec = t.has_object ? t.object : fallback_;
  const std::string state = t.last_status ? t.last_status->state : "no status";
  std::ostringstream h;
  h << "<h2>Task " << t.task_id << ": <span class=\"" << html(state) << "\">" << html(state) << "</span></h2>\n<table>\n";
  auto row = [&](const std::string& k, const std::string& v) {
    h << "<tr><th>" << html(k) << "</th><td>" << html(v) << "</td></tr>\n";
  };
  row("object", core::className(spec.cls) + " " + spec.name);
  if (t.has_object || t.has_task) {
    row("start", poseText(t.start));
    row("goal", poseText(t.goal));
  }
  if (!t.mode.empty()) row("mode", t.mode);
  if (!t.engine.empty()) row("engine", t.engine);
  row("plans (first + replans)", std::to_string(t.plans.size()));
  row("observed states", std::to_string(t.observed.size()));
  if (t.last_status) {
    const auto& s = *t.last_status;
    row("actions executed", std::to_string(s.actions_done));
    row("replans", std::to_string(s.replans));
    row("final pose (observed)", poseText(s.pose));
    row("final distance to goal", cm(s.distance_m));
    char p[32];
    std::snprintf(p, sizeof p, "%.3f", s.planned_probability);
    row("planned success probability", p);
    if (!s.message.empty()) row("message", s.message);
  }
  h << "</table>\n";
  for (std::size_t k = 0; k < t.plans.size(); ++k) {
    const planning::Plan& plan = t.plans[k];
    PlanFigureOptions opt = planOptions(cfg_, spec, width_, height_, false);
    opt.observed = t.observed;
    opt.title = "Task " + std::to_string(t.task_id) + ", plan " + std::to_string(k + 1) + " of " +
                std::to_string(t.plans.size()) + (k == 0 ? "" : " (replan)") + ": " + state;
    if (t.last_status) {
      const auto& s = *t.last_status;
      opt.extra_lines.push_back("executed: " + s.state + ", " + std::to_string(s.actions_done) + " actions, " +
                                std::to_string(s.replans) + " replans, final error " + cm(s.distance_m));
      opt.extra_lines.push_back("observed final: " + poseText(s.pose));
    }
    if (k < t.arm_postures.size() && !t.arm_postures[k].empty())
      opt.extra_lines.push_back(drawPostures(t.arm_postures[k], opt));
    const PlanFigure f = drawPlan(plan, opt);
    const std::string name = "task_" + std::to_string(t.task_id) + "_plan_" + std::to_string(k + 1) + ".png";
    written.push_back(writePng(out_, name, render::encodePng(f.page)));
    h << "<h3>Plan " << (k + 1) << (k == 0 ? "" : " (replan)") << ": request " << plan.request_id << ", "
      << plan.actions.size() << " actions, cost " << plan.cost << ", success probability "
      << plan.success_probability << ", " << plan.time_ms << " ms</h3>\n"
      << "<a href=\"" << name << "\"><img src=\"" << name << "\" alt=\"" << name << "\"></a>\n";
  }
  if (t.plans.empty()) h << "<p>No plan was logged for this task.</p>\n";
  sections_[t.task_id] = h.str();
  return written;
}

std::string RunReportWriter::drawPostures(const std::vector<ArmPosture>& postures, PlanFigureOptions& opt) {
  if (!robot_ && robot_error_.empty()) {
    try {
      robot_ = std::make_shared<const kinematics::Robot>(kinematics::loadRobot(cfg_.robot_file, cfg_.table));
    } catch (const std::exception& e) {
      robot_error_ = e.what();
    }
  }
  if (!robot_) return "arm postures logged, not drawn: " + robot_error_;
  kinematics::ChainData data(robot_->chain);
  std::string drawn, skipped;
  for (const ArmPosture& p : postures) {
    Eigen::VectorXd q;
    const std::string n = std::to_string(p.action + 1);
    if ((!p.robot.empty() && p.robot != robot_->name) || !chainPosture(robot_->chain, p.joint_names, p.position, q)) {
      skipped += (skipped.empty() ? "" : ",") + n;  // another robot's joints, or not all of this chain's
      continue;
    }
    Eigen::Isometry3d tool_W;
    opt.arm_at_action.push_back(armCapsules(*robot_, data, q, &tool_W));
    opt.tool_frames_W.push_back(tool_W);
    drawn += (drawn.empty() ? "" : ",") + n;
  }
  return "arm (" + robot_->name + ") as measured (ARM_STATE) at the end of the contact of action(s) " +
         (drawn.empty() ? "none" : drawn) + (skipped.empty() ? "" : "; not " + robot_->name + "'s joints: " + skipped);
}

fs::path RunReportWriter::writeIndex(const RunLog& log) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>pushgrasp run report</title>\n"
    << "<style>body{font-family:'DejaVu Sans',sans-serif;margin:2em;max-width:1500px}"
    << "table{border-collapse:collapse;margin:0.5em 0}td,th{border:1px solid #bbb;padding:3px 8px;text-align:left}"
    << "img{max-width:100%;border:1px solid #ddd;margin:0.5em 0}.reached{color:#1a7f1a}.failed{color:#b00}</style>"
    << "</head><body>\n<h1>Run report</h1>\n<p>" << html(source_) << ", " << log.events << " events, "
    << log.tasks.size() << " task(s)"
    << (log.undecodable ? ", " + std::to_string(log.undecodable) + " undecodable messages skipped" : "")
    << "</p>\n";
  for (const auto& t : log.tasks) {
    const auto it = sections_.find(t.task_id);
    if (it != sections_.end()) h << it->second;
  }
  h << "</body></html>\n";
  const fs::path index = out_ / "index.html";
  core::writeFileAtomic(index, h.str());
  return index;
}

std::vector<fs::path> writeRunReport(const core::Config& cfg, const core::ObjectSpec& fallback, const fs::path& log_file,
                                     const fs::path& out, int width, int height) {
  const RunLog log = readRunLog(log_file);
  if (log.tasks.empty())
    throw std::invalid_argument(log_file.string() + ": no tasks in the log (" + std::to_string(log.events) +
                                " events; expected PUSHGRASP_TASK, PUSHGRASP_PLAN, PUSHGRASP_EXEC_STATUS)");
  RunReportWriter writer(cfg, fallback, out, "log: " + log_file.filename().string(), width, height);
  std::vector<fs::path> written;
  for (const auto& t : log.tasks) {
    const auto files = writer.renderTask(t);
    written.insert(written.end(), files.begin(), files.end());
  }
  written.push_back(writer.writeIndex(log));
  return written;
}

}  // namespace pushgrasp::report
