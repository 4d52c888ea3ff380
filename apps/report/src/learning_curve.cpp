#include "learning_curve.hpp"

#include "pushgrasp/render/charts.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

namespace pushgrasp::report {
namespace {

struct Window {
  int first = 0, tasks = 0;
  double rate = 0, tv = 0;
};

std::vector<Window> readWindows(const nlohmann::json& j, const std::string& where, const std::string& name) {
  if (!j.is_array() || j.empty()) throw std::invalid_argument(name + ": " + where + ": expected a non-empty array of windows");
  std::vector<Window> out;
  for (std::size_t k = 0; k < j.size(); ++k) {
    const nlohmann::json& w = j[k];
    const std::string at = where + "[" + std::to_string(k) + "]";
    for (const char* key : {"first_task", "tasks", "success_rate", "tv_to_world"})
      if (!w.is_object() || !w.contains(key) || !w[key].is_number())
        throw std::invalid_argument(name + ": " + at + "." + key + ": missing or not a number");
    Window x{w["first_task"].get<int>(), w["tasks"].get<int>(), w["success_rate"].get<double>(), w["tv_to_world"].get<double>()};
    if (x.tasks < 1 || x.first < 0) throw std::invalid_argument(name + ": " + at + ": bad task range");
    if (!(x.rate >= 0 && x.rate <= 1)) throw std::invalid_argument(name + ": " + at + ".success_rate: outside 0..1");
    if (!std::isfinite(x.tv)) throw std::invalid_argument(name + ": " + at + ".tv_to_world: not finite");
    out.push_back(x);
  }
  return out;
}

}  // namespace

render::Image drawLearningCurve(const nlohmann::json& result, const std::string& name) {
  if (!result.is_object() || !result.contains("windows"))
    throw std::invalid_argument(name + ": windows: missing (not a pushgrasp-exec bench-learning --json result)");
  const std::vector<Window> learn = readWindows(result["windows"], "windows", name);
  std::vector<Window> control;
  if (result.contains("control") && result["control"].is_object() && result["control"].contains("windows")) {
    control = readWindows(result["control"]["windows"], "control.windows", name);
    if (control.size() != learn.size())
      throw std::invalid_argument(name + ": control.windows: " + std::to_string(control.size()) + " windows, windows has " +
                                  std::to_string(learn.size()));
  }
  render::BarChart chart;
  const std::string engine = result.value("engine", std::string("?"));
  const std::string prior = result.value("prior_engine", std::string("?"));
  chart.title = "Learning from experience: " + prior + " prior executed in " + engine + " (" +
                result.value("world", std::string("?")) + " world)";
  chart.y_label = "tasks reached";
  chart.x_label = "tasks (window)";
  chart.ymax = 1.0;
  for (std::size_t k = 0; k < learn.size(); ++k) {
    char group[32];
    std::snprintf(group, sizeof group, "%d-%d", learn[k].first + 1, learn[k].first + learn[k].tasks);
    chart.bars.push_back({"learn", learn[k].rate, render::Color::rgb8(60, 110, 190), group});
    if (!control.empty()) chart.bars.push_back({"ctrl", control[k].rate, render::Color::rgb8(150, 150, 150), group});
  }
  char line[160];
  std::snprintf(line, sizeof line, "blue: learning, grey: control (the prior alone)");
  chart.notes.push_back(line);
  std::snprintf(line, sizeof line, "TV to the world's model: %.3f -> %.3f", learn.front().tv, learn.back().tv);
  if (result.contains("final") && result["final"].is_object() && result["final"].contains("prior_tv_to_world") &&
      result["final"]["prior_tv_to_world"].is_number())
    std::snprintf(line, sizeof line, "TV to the world's model: %.3f (prior) -> %.3f",
                  result["final"]["prior_tv_to_world"].get<double>(), learn.back().tv);
  chart.notes.push_back(line);
  if (result.contains("experience") && result["experience"].is_object()) {
    std::snprintf(line, sizeof line, "an executed push weighs %g trials, a grasp %g",
                  result["experience"].value("push_weight", 0.0), result["experience"].value("grasp_weight", 0.0));
    chart.notes.push_back(line);
  }
  return render::drawBarChart(chart);
}

}  // namespace pushgrasp::report
