// .pgmap loader (messaging::loadReachMap): bytes as a file on disk.
#include "../fuzz_common.hpp"

#include "pushgrasp/messaging/files.hpp"

#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static pushgrasp::fuzz::ScratchCleanup cleanup{".pgmap"};
  const auto& f = pushgrasp::fuzz::writeScratch(data, size, ".pgmap");
  try {
    const pushgrasp::reachability::ReachMap map = pushgrasp::messaging::loadReachMap(f);
    // a loaded map must be usable: every lookup in range
    for (int c = 0; c < map.cells(); c += 97) (void)map.pushCount(c);
  } catch (const std::exception&) {
  }
  return 0;
}
