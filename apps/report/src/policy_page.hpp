#pragma once
// `pushgrasp-report policy`: the optimal policy's success probability over the table (a
// .pgpolicy of pushgrasp-plan policy --out), one heat map per orientation class of the start
// (the six table II reference axes, 12 yaws each), laid out as the reach maps of fig. 8.

#include "pushgrasp/planning/policy.hpp"
#include "pushgrasp/render/charts.hpp"

#include <array>
#include <string>

namespace pushgrasp::report {

/// How the 12 yaws of a class are summarised at a table point.
enum class YawSummary { Mean = 0, Best = 1 };

/// Per orientation class (ori / 12): the mean (or best) value over its yaws at each lattice
/// point, values in 0..1; the goal's point is outlined in its class's panel. Throws
/// std::invalid_argument for an inconsistent policy (planning::Policy::validate).
std::array<render::HeatMap, 6> policyHeatMaps(const planning::Policy& policy, YawSummary summary);

/// The six panels on one page (three per row) under a title with the goal, mode and optimum
/// figures.
render::HeatMapFigure drawPolicy(const planning::Policy& policy, YawSummary summary);

}  // namespace pushgrasp::report
