// .pgplan loader (messaging::loadPlan).
#include "../fuzz_common.hpp"

#include "pushgrasp/messaging/files.hpp"

#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static pushgrasp::fuzz::ScratchCleanup cleanup{".pgplan"};
  const auto& f = pushgrasp::fuzz::writeScratch(data, size, ".pgplan");
  try {
    (void)pushgrasp::messaging::loadPlan(f);
  } catch (const std::exception&) {
  }
  return 0;
}
