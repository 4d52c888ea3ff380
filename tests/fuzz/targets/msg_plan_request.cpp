// pushgrasp-plan serve, PUSHGRASP_PLAN_REQUEST: bytes -> plan_request_t decode -> PlanService::answer
// -> the plan_t it publishes. The service has a small ubiquitous map and an empty SSL model; the
// request's time_limit / max_targets are kept small when they are in range (so each input costs
// milliseconds), out-of-range values go through unchanged and must be refused with a reason.
#include "../fuzz_common.hpp"

#include "serve.hpp"

#include "pushgrasp/core/object.hpp"
#include "pushgrasp/plan_request_t.hpp"

#include <cmath>
#include <stdexcept>

namespace {

pushgrasp::plan::PlanService& service() {
  namespace pg = pushgrasp;
  static pg::plan::PlanService* s = [] {
    const pg::core::Config cfg = pg::core::loadConfig(PUSHGRASP_SOURCE_DIR "/config/pushgrasp.yaml");
    pg::planning::PlannerParams params = pg::planning::loadPlannerParams(cfg.planner_file);
    params.time_limit_s = 0.02;
    params.max_targets = 20;
    params.mixed_targets = 10;
    params.mixed_samples = 2;
    auto* svc = new pg::plan::PlanService(cfg, params);
    svc->setMap(pg::reachability::ReachMap::ubiquitous(10, 10, 6, 0.03, Eigen::Vector3d(0, 0, 0)));
    const pg::core::ObjectSpec& o = cfg.object(pg::core::classFromName("SSL"));
    svc->setModels(pg::learning::PushModel(o.dims, cfg.table.D_m, 1.0),
                   pg::learning::GraspModel(o.dims, cfg.table.D_m, 1.0, 1.0));
    return svc;
  }();
  return *s;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  pushgrasp::plan_request_t m;
  if (!pushgrasp::fuzz::decodeAll(m, data, size)) return 0;
  if (std::isfinite(m.time_limit) && m.time_limit > 0.02 && m.time_limit <= 60) m.time_limit = 0.02;
  if (m.max_targets > 20 && m.max_targets <= 1000000) m.max_targets = 20;
  const pushgrasp::plan_t plan = service().answer(m);  // never throws
  if (plan.request_id != m.request_id) std::abort();
  if (plan.status == pushgrasp::plan_t::FAILED && plan.reason.empty()) std::abort();
  pushgrasp::fuzz::reencode(plan);
  return 0;
}
