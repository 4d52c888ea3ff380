// pushgrasp-exec serve, PUSHGRASP_TASK: bytes -> task_t decode -> exec::taskFromMsg -> the
// on-table check -> the first plan request the executor would send.
#include "../fuzz_common.hpp"

#include "pushgrasp/execution/executor.hpp"

#include "pushgrasp/core/config.hpp"
#include "pushgrasp/task_t.hpp"

#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace pg = pushgrasp;
  static const pg::core::Config cfg = pg::core::loadConfig(PUSHGRASP_SOURCE_DIR "/config/pushgrasp.yaml");
  pg::task_t m;
  if (!pg::fuzz::decodeAll(m, data, size)) return 0;
  try {
    const pg::exec::TaskSpec t = pg::exec::taskFromMsg(m);
    for (const pg::core::ObjectPose& p : {t.start, t.goal})
      if (p.x < 0 || p.y < 0 || p.x > cfg.table.size_x_m || p.y > cfg.table.size_y_m) return 0;
    pg::fuzz::reencode(pg::exec::makeRequest(t, t.start, 0));
  } catch (const std::exception&) {
  }
  return 0;
}
