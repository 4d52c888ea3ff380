// URDF loading: kinematics::parseChain on arbitrary text, chain base -> tip named as in the
// small test arm and in the iCub model.
#include "../fuzz_common.hpp"

#include "pushgrasp/kinematics/chain.hpp"

#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  namespace k = pushgrasp::kinematics;
  try {
    const k::ChainModel m = k::parseChain(text, "base", "tool", {{"lift", 0.1}}, "fuzz.urdf");
    k::ChainData d(m);
    k::forwardKinematics(m, d, m.midLimits());
    k::computeJacobian(m, d);
  } catch (const std::exception&) {
  }
  try {
    (void)k::parseChain(text, "root_link", "r_hand_dh_frame", {}, "fuzz.urdf");
  } catch (const std::exception&) {
  }
  return 0;
}
