#pragma once
// What a planning call needs, loaded from files (or built in): config, planner parameters, the
// reach map and the object's models. File I/O sits behind these functions so it can move to
// libs/messaging (the .pgmap / .pgmodel readers) without touching the rest of the app.

#include "pushgrasp/core/config.hpp"
#include "pushgrasp/learning/models.hpp"
#include "pushgrasp/planning/params.hpp"
#include "pushgrasp/planning/planner.hpp"
#include "pushgrasp/planning/service.hpp"
#include "pushgrasp/reachability/reach_map.hpp"

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace pushgrasp::app {

/// Reads a reach map file. Throws std::invalid_argument: "no map at PATH (make it with:
/// pushgrasp-reach build)" when missing, or the reader's message.
reachability::ReachMap loadMapFile(const std::filesystem::path& file);
/// Reads the push (and, when present, grasp) model of a class from a .pgmodel file.
learning::PushModel loadPushModelFile(const std::filesystem::path& file, const std::string& cls);
std::optional<learning::GraspModel> loadGraspModelFile(const std::filesystem::path& file);
/// Writes a plan file (.pgplan). Throws when the writer is not available.
void savePlanFile(const std::filesystem::path& file, const planning::Plan& plan);

/// The ubiquitous map over the configured table (paper fig. 10(b)).
reachability::ReachMap ubiquitousMap(const core::TableConfig& table);

/// Where the map and models come from.
struct Sources {
  std::filesystem::path config_file;
  std::string map;            // file, or "" for the config's map_file
  bool ubiquitous = false;    // use the ubiquitous map instead of a file
  std::string model;          // file, or "" for <model_dir>/<CLASS>.pgmodel
  bool kinematic = false;     // use learning::kinematicPushModel instead of a file
  std::string object = "SSL"; // class name (config objects), unless dims given
  std::vector<double> dims;   // 3 sides, m (any order)
  std::vector<std::string> set;  // planner parameter overrides "name=value"
  bool allow_map_mismatch = false;  // use a map built for another robot (with a warning)
};

/// Everything loaded; reused by every solve (and by a future serve loop, which can swap the map
/// or the models and rebuild the planner).
struct Resources {
  core::Config config;
  planning::PlannerParams params;
  std::vector<planning::Obstacle> obstacles;  // from config/planner.yaml
  core::ObjectDims dims;
  std::string map_name;    // "ubiquitous", or the map file
  std::string model_name;  // "kinematic", or the model file
  std::shared_ptr<reachability::ReachMap> map;
  std::shared_ptr<learning::PushModel> push;
  std::shared_ptr<learning::GraspModel> grasp;  // none when the file has no grasp section
  /// The planning service over these resources, as pushgrasp-plan serve would run it.
  planning::PlanningService service() const;
};

Resources loadResources(const Sources& sources);

}  // namespace pushgrasp::app
