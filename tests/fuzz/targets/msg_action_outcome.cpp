// pushgrasp-learn serve, PUSHGRASP_ACTION_OUTCOME: bytes -> action_outcome_t decode -> the class
// lookup -> learn::applyOutcome on an SSL push + grasp model, then the model message it publishes.
#include "../fuzz_common.hpp"

#include "serve.hpp"

#include "pushgrasp/core/config.hpp"
#include "pushgrasp/core/object.hpp"
#include "pushgrasp/messaging/convert.hpp"

#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace pg = pushgrasp;
  static const pg::core::Config cfg = pg::core::loadConfig(PUSHGRASP_SOURCE_DIR "/config/pushgrasp.yaml");
  static const pg::core::ObjectSpec& obj = cfg.object(pg::core::classFromName("SSL"));
  static pg::learning::PushModel push(obj.dims, cfg.table.D_m, 1.0);
  static pg::learning::GraspModel grasp(obj.dims, cfg.table.D_m, 1.0, 1.0);
  static int applied = 0;
  pg::action_outcome_t m;
  if (!pg::fuzz::decodeAll(m, data, size)) return 0;
  try {
    if (pg::core::classFromName(m.class_name) != obj.cls) return 0;  // "no model of class ..."
    pg::learn::applyOutcome(push, &grasp, m);
    if (++applied % 64 == 1) pg::fuzz::reencode(pg::messaging::toMsg(&push, &grasp));
  } catch (const std::exception&) {
  }
  return 0;
}
