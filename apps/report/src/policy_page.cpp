#include "policy_page.hpp"

#include "figures.hpp"

#include <algorithm>
#include <cstdio>

namespace pushgrasp::report {

std::array<render::HeatMap, 6> policyHeatMaps(const planning::Policy& pol, YawSummary summary) {
  pol.validate();
  std::array<render::HeatMap, 6> panels;
  const int goal_state = pol.nearest(pol.goal);
  for (int c = 0; c < 6; ++c) {
    render::HeatMap& h = panels[static_cast<std::size_t>(c)];
    h.title = "start ori " + std::to_string(12 * c) + "-" + std::to_string(12 * c + 11) + ": " +
              orientationText(12 * c) + " + yaw";
    h.cols = pol.nx;
    h.rows = pol.ny;
    h.vmin = 0;
    h.vmax = 1;
    // lattice point i is the centre of cell i
    h.cell_size_m = pol.cell_m;
    h.origin_W = Eigen::Vector2d(-0.5 * pol.cell_m, -0.5 * pol.cell_m);
    h.value_label = summary == YawSummary::Mean ? "success probability, mean over yaws"
                                                : "success probability, best yaw";
    h.cell_px = std::clamp(400 / std::max(pol.nx, pol.ny), 6, 48);
    h.annotate = h.cell_px >= 30;
    h.values.reserve(static_cast<std::size_t>(pol.nx * pol.ny));
    for (int j = 0; j < pol.ny; ++j)
      for (int i = 0; i < pol.nx; ++i) {
        double sum = 0, best = 0;
        for (int k = 0; k < 12; ++k) {
          const double v = pol.value[static_cast<std::size_t>(pol.index(i, j, 12 * c + k))];
          sum += v;
          best = std::max(best, v);
        }
        h.values.push_back(summary == YawSummary::Mean ? sum / 12 : best);
      }
    if (goal_state >= 0 && goal_state / (pol.nx * pol.ny) / 12 == c)
      h.marked.emplace_back(goal_state % pol.nx, (goal_state / pol.nx) % pol.ny);
  }
  return panels;
}

render::HeatMapFigure drawPolicy(const planning::Policy& pol, YawSummary summary) {
  const std::array<render::HeatMap, 6> panels = policyHeatMaps(pol, summary);
  char title[400];
  std::snprintf(title, sizeof title,
                "Optimum from every start, goal (%.1f, %.1f) cm ori %d, %s, %s (%.1f cm, %s)", 100 * pol.goal.x,
                100 * pol.goal.y, pol.goal.ori, planning::modeName(pol.mode).c_str(),
                summary == YawSummary::Mean ? "mean of 12 yaws" : "best of 12 yaws", 100 * pol.cell_m,
                planning::unobservedName(pol.unobserved).c_str());
  return render::drawHeatMaps({panels.begin(), panels.end()}, title, 3);
}

}  // namespace pushgrasp::report
