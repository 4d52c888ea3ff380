#pragma once
// Learning from experience: outcomes from the executor update the models (section III-B).

#include "pushgrasp/action_outcome_t.hpp"
#include "pushgrasp/learning/experience.hpp"
#include "pushgrasp/learning/models.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace pushgrasp::learn {

/// Adds one executed outcome to the models with the settings' weight (learning::applyExperience).
/// Throws std::invalid_argument for an outcome that cannot belong to them (other object, part or
/// cell out of range, a part that cannot be pushed, an unknown kind); the models are unchanged.
void applyOutcome(learning::PushModel& push, learning::GraspModel* grasp, const pushgrasp::action_outcome_t& m,
                  const learning::ExperienceSettings& settings = {});

/// `pushgrasp-learn serve`: loads the models, applies every PUSHGRASP_ACTION_OUTCOME as it comes,
/// and at most every 0.2 s saves each changed model atomically (to out_dir/<file name>, or in place)
/// and then publishes it on PUSHGRASP_MODEL (a model that cannot be saved is not published); on
/// SIGINT/SIGTERM the last state is saved and published before it exits.
int serveModels(const std::vector<std::filesystem::path>& models, const std::filesystem::path& out_dir,
                const std::string& lcm_url, const learning::ExperienceSettings& settings = {});

/// `pushgrasp-learn experience`: a model rebuilt from a base model and an experience file.
int rebuildFromExperience(const std::filesystem::path& experience, const std::filesystem::path& base_model,
                          const std::filesystem::path& out, const learning::ExperienceSettings& settings = {});

/// The executed outcomes of an experience file (an LCM log: the executor's experience file, or a
/// whole run's log; events on other channels are ignored), in order. Throws std::invalid_argument
/// naming the file for a log that is damaged (a corrupt stretch, the last event cut short) or
/// holds a PUSHGRASP_ACTION_OUTCOME event that does not decode.
std::vector<learning::Experience> readExperienceLog(const std::filesystem::path& file);

/// Whether `file` is a model file (its first event is on PUSHGRASP_MODEL) rather than a log of
/// outcomes.
bool isModelFile(const std::filesystem::path& file);

}  // namespace pushgrasp::learn
