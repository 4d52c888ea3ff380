#pragma once
// Reach map files for pushgrasp-reach. With libs/messaging (PUSHGRASP_HAVE_MESSAGING) these are
// messaging's .pgmap LCM event logs; without it, a temporary checksummed binary format with the
// same two functions, so switching is this one header.

#include "pushgrasp/reachability/reach_map.hpp"

#include <filesystem>

#if PUSHGRASP_HAVE_MESSAGING
#include "pushgrasp/messaging/files.hpp"
namespace pushgrasp::reach_app {
using messaging::loadReachMap;
using messaging::saveReachMap;
}  // namespace pushgrasp::reach_app
#else
namespace pushgrasp::reach_app {
/// Writes the map atomically (core::writeFileAtomic).
void saveReachMap(const std::filesystem::path& file, const reachability::ReachMap& map);
/// Reads a map; a missing, truncated or corrupt file throws std::invalid_argument naming it.
reachability::ReachMap loadReachMap(const std::filesystem::path& file);
}  // namespace pushgrasp::reach_app
#endif
