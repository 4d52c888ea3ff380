// .pgmodel loaders (messaging::modelSections / loadPushModel / loadGraspModel).
#include "../fuzz_common.hpp"

#include "pushgrasp/messaging/files.hpp"

#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static pushgrasp::fuzz::ScratchCleanup cleanup{".pgmodel"};
  const auto& f = pushgrasp::fuzz::writeScratch(data, size, ".pgmodel");
  namespace m = pushgrasp::messaging;
  try {
    (void)m::modelSections(f);
  } catch (const std::exception&) {
  }
  try {
    pushgrasp::learning::PushModel push = m::loadPushModel(f);
    push.prepare();  // what the planner does with a loaded model
  } catch (const std::exception&) {
  }
  try {
    (void)m::loadGraspModel(f);
  } catch (const std::exception&) {
  }
  return 0;
}
