#include "resources.hpp"

#include "pushgrasp/app/cli.hpp"

#include "pushgrasp/core/util.hpp"
#include "pushgrasp/learning/kinematic.hpp"

#ifdef PUSHGRASP_HAVE_MESSAGING
#include "pushgrasp/messaging/files.hpp"
#endif

#include <cstdio>
#include <stdexcept>

namespace pushgrasp::app {

#ifndef PUSHGRASP_HAVE_MESSAGING
namespace {
[[noreturn]] void noReader(const std::filesystem::path& file, const char* what) {
  throw std::invalid_argument(std::string("cannot read ") + what + " " + file.string() +
                              ": this build has no .pgmap/.pgmodel reader (libs/messaging); "
                              "use --ubiquitous / --kinematic-model");
}
}  // namespace
#endif

reachability::ReachMap loadMapFile(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file))
    throw std::invalid_argument(core::missingMapMessage(file));
#ifdef PUSHGRASP_HAVE_MESSAGING
  return messaging::loadReachMap(file);
#else
  noReader(file, "map");
#endif
}

learning::PushModel loadPushModelFile(const std::filesystem::path& file, const std::string& cls) {
  if (!std::filesystem::exists(file))
    throw std::invalid_argument(core::missingModelMessage(file, core::classFromName(cls)));
#ifdef PUSHGRASP_HAVE_MESSAGING
  return messaging::loadPushModel(file);
#else
  noReader(file, "model");
#endif
}

std::optional<learning::GraspModel> loadGraspModelFile(const std::filesystem::path& file) {
#ifdef PUSHGRASP_HAVE_MESSAGING
  try {
    return messaging::loadGraspModel(file);
  } catch (const std::invalid_argument&) {
    return std::nullopt;  // the file holds no grasp section
  }
#else
  (void)file;
  return std::nullopt;
#endif
}

void savePlanFile(const std::filesystem::path& file, const planning::Plan& plan) {
#ifdef PUSHGRASP_HAVE_MESSAGING
  messaging::savePlan(file, plan);
#else
  (void)plan;
  throw std::invalid_argument("cannot write " + file.string() +
                              ": this build has no .pgplan writer (libs/messaging); use --json");
#endif
}

reachability::ReachMap ubiquitousMap(const core::TableConfig& t) {
  return reachability::ReachMap::ubiquitous(t.nx(), t.ny(), t.nz(), t.cell_size_m,
                                            Eigen::Vector3d::Zero());
}

planning::PlanningService Resources::service() const {
  planning::PlanningService s(config.table, planning::PlannerConfig{params, obstacles});
  s.setMap(map);
  s.setModels(*push, grasp ? std::optional<learning::GraspModel>(*grasp) : std::nullopt);
  return s;
}

Resources loadResources(const Sources& s) {
  Resources r;
  r.config = core::loadConfig(s.config_file);
  planning::PlannerConfig planner_config = planning::loadPlannerConfig(r.config.planner_file);
  r.params = planner_config.params;
  r.obstacles = std::move(planner_config.obstacles);
  for (const auto& kv : s.set) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos)
      throw std::invalid_argument("--set: expected name=value, got '" + kv + "'");
    try {
      r.params.set(kv.substr(0, eq), kv.substr(eq + 1));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(flagError("--set", kv, e.what()));
    }
  }
  // the object
  std::string cls = s.object;
  if (!s.dims.empty()) {
    if (s.dims.size() != 3)
      throw std::invalid_argument("--dims: expected 3 sides in metres, got " +
                                  std::to_string(s.dims.size()));
    r.dims = core::canonicalDims(s.dims[0], s.dims[1], s.dims[2]);
    cls = core::className(core::classify(r.dims, r.config.table.D_m));
  } else {
    r.dims = r.config.object(fromFlag("--object", cls, core::classFromName)).dims;
  }
  // the map
  if (s.ubiquitous) {
    r.map = std::make_shared<reachability::ReachMap>(ubiquitousMap(r.config.table));
    r.map_name = "ubiquitous";
  } else {
    const std::filesystem::path file = s.map.empty() ? r.config.map_file : std::filesystem::path(s.map);
    r.map = std::make_shared<reachability::ReachMap>(loadMapFile(file));
    if (const std::string bad = reachability::gridMismatch(*r.map, r.config.table); !bad.empty())
      throw std::invalid_argument(file.string() + ": " + bad);
    if (const std::string w = reachability::checkMapRobot(*r.map, r.config, file.string(), s.allow_map_mismatch); !w.empty())
      std::fprintf(stderr, "warning: %s (used anyway: --allow-map-mismatch)\n", w.c_str());
    r.map_name = file.string();
  }
  // the models
  if (s.kinematic) {
    r.push = std::make_shared<learning::PushModel>(
        learning::kinematicPushModel(r.dims, r.config.table.D_m));
    r.grasp = std::make_shared<learning::GraspModel>(r.dims, r.config.table.D_m, 1.0, 1.0);
    r.model_name = "kinematic";
  } else {
    const std::filesystem::path file =
        s.model.empty() ? core::modelFile(r.config, core::classFromName(cls)) : std::filesystem::path(s.model);
    r.push = std::make_shared<learning::PushModel>(loadPushModelFile(file, cls));
    // no grasp section: no grasp model (grasp and mixed modes say so), as the service has none
    if (auto g = loadGraspModelFile(file)) r.grasp = std::make_shared<learning::GraspModel>(std::move(*g));
    r.model_name = file.string();
    r.dims = r.push->dims();
  }
  return r;
}

}  // namespace pushgrasp::app
