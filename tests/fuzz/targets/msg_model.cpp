// pushgrasp-plan serve, PUSHGRASP_MODEL: bytes -> transition_model_t decode -> messaging::fromMsg
// -> PlanService::setModels (which prepares the push model for sampling).
#include "../fuzz_common.hpp"

#include "serve.hpp"

#include "pushgrasp/messaging/convert.hpp"
#include "pushgrasp/transition_model_t.hpp"

#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace pg = pushgrasp;
  static const pg::core::Config cfg = pg::core::loadConfig(PUSHGRASP_SOURCE_DIR "/config/pushgrasp.yaml");
  static pg::plan::PlanService svc(cfg, pg::planning::PlannerParams{});
  pg::transition_model_t m;
  if (!pg::fuzz::decodeAll(m, data, size)) return 0;
  try {
    pg::messaging::Models models = pg::messaging::fromMsg(m);
    if (!models.push) return 0;  // the service refuses a model without a push section
    svc.setModels(std::move(*models.push), std::move(models.grasp));
  } catch (const std::exception&) {
  }
  return 0;
}
