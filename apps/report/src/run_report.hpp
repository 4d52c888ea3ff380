#pragma once
// The pages of a run (one PNG per plan of each task) and its index.html, from a RunLog read
// from a file (pushgrasp-report run) or built from live traffic (pushgrasp-report watch).

#include "figures.hpp"
#include "run_log.hpp"

#include "pushgrasp/core/config.hpp"
#include "pushgrasp/kinematics/robot.hpp"

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace pushgrasp::report {

/// The figure options of a plan page for `spec` on the config's table.
PlanFigureOptions planOptions(const core::Config& cfg, const core::ObjectSpec& spec, int width, int height,
                              bool no_tree);

/// Writes a run's pages into one folder. A plan page draws the arm (the configured robot's
/// collision capsules) at each action whose contact motion the log shows done, in the posture
/// the driver measured then (PUSHGRASP_ARM_STATE; runs with `--world lcm`). Each task's pages are rendered when renderTask is
/// called for it; writeIndex writes index.html over every task rendered so far. Every file is
/// written atomically, so a browser reloading the folder never sees half a page.
class RunReportWriter {
 public:
  /// `source` names the run in the index (a log file's name, or "live on URL"); `fallback` is the
  /// object of a task whose log holds neither its task nor a request. Makes `out` (throws
  /// std::invalid_argument "--out DIR: reason" when it cannot be written).
  RunReportWriter(const core::Config& cfg, const core::ObjectSpec& fallback, std::filesystem::path out,
                  std::string source, int width = 760, int height = 600);

  /// Renders every plan page of `task` (again: its status shows on each page). Returns the files written.
  std::vector<std::filesystem::path> renderTask(const LoggedTask& task);
  /// Writes index.html for the tasks of `log` (pages as last rendered). Returns its path.
  std::filesystem::path writeIndex(const RunLog& log);

 private:
  const core::Config& cfg_;
  core::ObjectSpec fallback_;
  std::filesystem::path out_;
  std::string source_;
  int width_, height_;
  std::map<std::int64_t, std::string> sections_;  // task id -> its part of index.html
  // the configured robot, loaded for the first task whose log holds measured arm postures
  std::shared_ptr<const kinematics::Robot> robot_;
  std::string robot_error_;  // why it could not be loaded (said on the pages instead of the arm)

  /// The arm drawing of one plan's measured postures, and the line saying what was drawn.
  std::string drawPostures(const std::vector<ArmPosture>& postures, PlanFigureOptions& opt);
};

/// pushgrasp-report run: every task of the log rendered, then the index. Throws
/// std::invalid_argument when the log holds no task.
std::vector<std::filesystem::path> writeRunReport(const core::Config& cfg, const core::ObjectSpec& fallback,
                                                  const std::filesystem::path& log_file,
                                                  const std::filesystem::path& out, int width, int height);

}  // namespace pushgrasp::report
