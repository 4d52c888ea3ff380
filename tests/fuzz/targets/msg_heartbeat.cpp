// Every service's PUSHGRASP_HEARTBEAT subscription (the executor watches the planner's) and the
// channels only clients read (exec status, object state, joint trajectory): decode, re-encode.
#include "../fuzz_common.hpp"

#include "pushgrasp/exec_status_t.hpp"
#include "pushgrasp/heartbeat_t.hpp"
#include "pushgrasp/joint_trajectory_t.hpp"
#include "pushgrasp/object_state_t.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace pg = pushgrasp;
  pg::heartbeat_t h;
  if (pg::fuzz::decodeAll(h, data, size)) pg::fuzz::reencode(h);
  pg::exec_status_t s;
  if (pg::fuzz::decodeAll(s, data, size)) pg::fuzz::reencode(s);
  pg::object_state_t o;
  if (pg::fuzz::decodeAll(o, data, size)) pg::fuzz::reencode(o);
  pg::joint_trajectory_t j;
  if (pg::fuzz::decodeAll(j, data, size)) pg::fuzz::reencode(j);
  return 0;
}
