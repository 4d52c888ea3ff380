// Plans the paper's case 1 (table IV) with pushgrasp's installed libraries: the installed
// config, an ubiquitous reach map and the kinematic push model of the SSL box, then writes the
// plan as a .pgplan through libs/messaging. Exit 0 when the plan is solved.
#include "pushgrasp/core/config.hpp"
#include "pushgrasp/core/util.hpp"
#include "pushgrasp/learning/kinematic.hpp"
#include "pushgrasp/messaging/files.hpp"
#include "pushgrasp/planning/planner.hpp"
#include "pushgrasp/reachability/reach_map.hpp"

#include <cstdio>
#include <exception>

using namespace pushgrasp;

int main(int argc, char** argv) {
  try {
    const core::Config config = core::loadConfig(CONSUMER_CONFIG_FILE);
    const core::ObjectSpec& ssl = config.object(core::ObjectClass::SSL);
    const core::TableConfig& t = config.table;
    const auto map = reachability::ReachMap::ubiquitous(t.nx(), t.ny(), t.nz(), t.cell_size_m, Eigen::Vector3d::Zero());
    const auto model = learning::kinematicPushModel(ssl.dims, t.D_m);
    planning::Problem problem;
    problem.table = t;
    problem.push_model = &model;
    problem.map = &map;
    planning::Planner planner(problem, planning::loadPlannerParams(config.planner_file));
    const auto plan = planner.solve(core::parsePose("0.20,0.10,180:0:60"), core::parsePose("0.10,0.20,0:-90:0"),
                                    planning::PlanMode::Push, 1);
    if (argc > 1) messaging::savePlan(argv[1], plan);
    std::printf("case 1: %s, %zu actions, %d targets\n", plan.status == planning::PlanStatus::Solved ? "solved" : "not solved",
                plan.actions.size(), plan.targets);
    return plan.status == planning::PlanStatus::Solved ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}
