#pragma once
// pushgrasp-report watch: a live run's pages, rendered as its plans arrive over LCM.

#include "pushgrasp/core/config.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace pushgrasp::report {

struct WatchResult {
  std::vector<std::filesystem::path> files;  // every file written, each once, in order of first write
  int tasks_ended = 0;                       // tasks whose status became reached or failed
};

/// Listens on `lcm_url` to the run's channels and renders each task's pages (as `run` does)
/// when a plan for it arrives and when it ends, then index.html. Stops on SIGINT/SIGTERM, after
/// `tasks` tasks ended (0: no such limit) or after `timeout_s` seconds (0: none). A message that
/// does not decode is logged and counted, never fatal. Throws std::invalid_argument for a bad
/// URL or an output folder that cannot be written. `quiet`: warnings only on stderr (no line per
/// page written).
WatchResult watchRun(const core::Config& cfg, const core::ObjectSpec& fallback, const std::filesystem::path& out,
                     const std::string& lcm_url, int tasks, double timeout_s, int width, int height,
                     bool quiet = false);

}  // namespace pushgrasp::report
