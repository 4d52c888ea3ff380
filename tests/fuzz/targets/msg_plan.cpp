// pushgrasp-exec serve, PUSHGRASP_PLAN (the executor's plan source): bytes -> plan_t decode ->
// messaging::fromMsg, and the plan converted back as the executor logs it.
#include "../fuzz_common.hpp"

#include "pushgrasp/messaging/convert.hpp"
#include "pushgrasp/plan_t.hpp"

#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace pg = pushgrasp;
  pg::plan_t m;
  if (!pg::fuzz::decodeAll(m, data, size)) return 0;
  try {
    const pg::planning::Plan plan = pg::messaging::fromMsg(m);
    pg::fuzz::reencode(pg::messaging::toMsg(plan));
  } catch (const std::exception&) {
  }
  return 0;
}
