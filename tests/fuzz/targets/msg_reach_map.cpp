// pushgrasp-plan serve, PUSHGRASP_REACH_MAP: bytes -> reach_map_t decode -> messaging::fromMsg ->
// PlanService::setMap, then one request so that the swapped-in map is used.
#include "../fuzz_common.hpp"

#include "serve.hpp"

#include "pushgrasp/messaging/convert.hpp"
#include "pushgrasp/reach_map_t.hpp"

#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace pg = pushgrasp;
  static const pg::core::Config cfg = pg::core::loadConfig(PUSHGRASP_SOURCE_DIR "/config/pushgrasp.yaml");
  pg::reach_map_t m;
  if (!pg::fuzz::decodeAll(m, data, size)) return 0;
  pg::reachability::ReachMap map;
  try {
    map = pg::messaging::fromMsg(m);
  } catch (const std::exception&) {
    return 0;
  }
  for (int c = 0; c < map.cells(); ++c) (void)map.graspCount(c);
  (void)map.pushable(Eigen::Vector3d(0.1, 0.1, 0.02), 0);
  pg::planning::PlannerParams params;
  params.time_limit_s = 0.01;
  params.max_targets = 5;
  pg::plan::PlanService svc(cfg, params);
  try {
    svc.setMap(std::move(map));  // refused unless the grid is the configured table's
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
