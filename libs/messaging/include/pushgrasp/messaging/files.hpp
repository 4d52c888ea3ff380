#pragma once
// Maps, models and plans on disk: LCM event logs holding one message each (.pgmap, .pgmodel,
// .pgplan), readable by lcm-logplayer, lcm-spy and Python's lcm.EventLog. Writes are atomic
// (temporary file + rename). Loading a missing, truncated, corrupt or wrong-type file throws
// std::invalid_argument whose message names the file.

#include "pushgrasp/learning/models.hpp"
#include "pushgrasp/planning/plan.hpp"
#include "pushgrasp/planning/policy.hpp"
#include "pushgrasp/reachability/reach_map.hpp"

#include <filesystem>

namespace pushgrasp::messaging {

void saveReachMap(const std::filesystem::path& file, const reachability::ReachMap& map);
reachability::ReachMap loadReachMap(const std::filesystem::path& file);

/// A model file holds the push model, the grasp model, or both, of one object class.
void saveModels(const std::filesystem::path& file, const learning::PushModel* push,
                const learning::GraspModel* grasp);
void savePushModel(const std::filesystem::path& file, const learning::PushModel& model);
void saveGraspModel(const std::filesystem::path& file, const learning::GraspModel& model);
/// Throws when the file has no push (grasp) section.
learning::PushModel loadPushModel(const std::filesystem::path& file);
learning::GraspModel loadGraspModel(const std::filesystem::path& file);
/// Which sections a model file has (throws like the loaders for an unreadable file).
struct ModelSections {
  bool push = false, grasp = false;
};
ModelSections modelSections(const std::filesystem::path& file);

void savePlan(const std::filesystem::path& file, const planning::Plan& plan);
planning::Plan loadPlan(const std::filesystem::path& file);

/// The optimal policy of one goal (.pgpolicy, channel PUSHGRASP_POLICY).
void savePolicy(const std::filesystem::path& file, const planning::Policy& policy);
planning::Policy loadPolicy(const std::filesystem::path& file);

/// Low level: one encoded message as an LCM log file with one event on `channel`.
void writeMessageFile(const std::filesystem::path& file, const std::string& channel,
                      const std::string& encoded);
/// The payload of the first event; throws unless the file is a readable LCM log with an event.
std::string readMessageFile(const std::filesystem::path& file, std::string* channel = nullptr);

}  // namespace pushgrasp::messaging
