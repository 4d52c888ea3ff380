// The CLIs' text parsers: core::parsePose / parseOrientation / parseShard / parseNumbers.
#include "../fuzz_common.hpp"

#include "pushgrasp/core/util.hpp"

#include <cmath>
#include <stdexcept>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  namespace core = pushgrasp::core;
  try {
    const core::ObjectPose p = core::parsePose(text);
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || p.ori < 0 || p.ori >= 72) std::abort();
  } catch (const std::exception&) {
  }
  try {
    const int o = core::parseOrientation(text);
    if (o < 0 || o >= 72) std::abort();
  } catch (const std::exception&) {
  }
  try {
    const core::Shard s = core::parseShard(text);
    if (s.n < 1 || s.k < 0 || s.k >= s.n) std::abort();
  } catch (const std::exception&) {
  }
  try {
    (void)core::parseNumbers(text, "fuzz");
  } catch (const std::exception&) {
  }
  return 0;
}
