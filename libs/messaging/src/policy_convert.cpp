// planning::Policy <-> policy_t (the .pgpolicy file and channel PUSHGRASP_POLICY).
#include "pushgrasp/messaging/convert.hpp"

#include "pushgrasp/core/orientation.hpp"

#include <stdexcept>
#include <string>

namespace pushgrasp::messaging {

namespace {
constexpr int kGraspBase = 64;  // action codes: part (push), 64 + 4 * part + roll (grasp)
}

pushgrasp::policy_t toMsg(const planning::Policy& p) {
  p.validate();
  pushgrasp::policy_t m{};
  m.utime = nowUtime();
  m.goal = toMsg(p.goal);
  m.mode = planning::modeName(p.mode);
  m.object_class = p.object_class;
  m.map_name = p.map_name;
  m.model_name = p.model_name;
  m.cell_m = p.cell_m;
  m.table_x_m = p.table_x_m;
  m.table_y_m = p.table_y_m;
  m.nx = p.nx;
  m.ny = p.ny;
  m.goal_threshold_m = p.goal_threshold_m;
  m.orientation_weight = p.orientation_weight;
  m.tolerance = p.tolerance;
  m.unobserved = planning::unobservedName(p.unobserved);
  m.iterations = p.iterations;
  m.converged = p.converged;
  m.residual = p.residual;
  m.time_ms = p.time_ms;
  m.state_actions = p.state_actions;
  m.parts = p.parts;
  m.num_states = p.states();
  m.value = p.value;
  m.action.assign(p.value.size(), -1);
  m.num_places = 6 * p.parts * 4;
  m.place.assign(static_cast<std::size_t>(m.num_places), -1);
  for (std::size_t s = 0; s < p.action.size(); ++s) {
    const planning::PolicyAction& a = p.action[s];
    if (a.kind == planning::PolicyActionKind::Push) {
      m.action[s] = a.part;
    } else if (a.kind == planning::PolicyActionKind::GraspPlace) {
      m.action[s] = static_cast<std::int16_t>(kGraspBase + 4 * a.part + a.roll);
      const int family = core::canonicalOf(static_cast<int>(s) / (p.nx * p.ny)) / core::kYawSteps;
      int& place = m.place[static_cast<std::size_t>((family * p.parts + a.part) * 4 + a.roll)];
      if (place >= 0 && place != a.place)
        throw std::invalid_argument("policy: two grasps of part " + std::to_string(a.part) + ", roll " +
                                    std::to_string(a.roll) + " are placed at different states");
      place = a.place;
    }
  }
  return m;
}

planning::Policy fromMsg(const pushgrasp::policy_t& m) {
  planning::Policy p;
  p.goal = fromMsg(m.goal);
  if (m.mode != "push" && m.mode != "grasp" && m.mode != "mixed")
    throw std::invalid_argument("policy_t.mode: expected push, grasp or mixed, got '" + m.mode + "'");
  p.mode = planning::parseMode(m.mode);
  p.object_class = m.object_class;
  p.map_name = m.map_name;
  p.model_name = m.model_name;
  p.cell_m = m.cell_m;
  p.table_x_m = m.table_x_m;
  p.table_y_m = m.table_y_m;
  p.nx = m.nx;
  p.ny = m.ny;
  p.goal_threshold_m = m.goal_threshold_m;
  p.orientation_weight = m.orientation_weight;
  p.tolerance = m.tolerance;
  p.unobserved = planning::parseUnobserved(m.unobserved);
  p.iterations = m.iterations;
  p.converged = m.converged;
  p.residual = m.residual;
  p.time_ms = m.time_ms;
  p.state_actions = m.state_actions;
  p.parts = m.parts;
  // sizes before anything is indexed
  if (m.parts < 1 || m.parts > 64) throw std::invalid_argument("policy_t.parts: expected 1 .. 64, got " + std::to_string(m.parts));
  if (m.nx < 1 || m.ny < 1 || m.nx > 100000 || m.ny > 100000 ||
      static_cast<long long>(m.nx) * m.ny * 72 != m.num_states)
    throw std::invalid_argument("policy_t.num_states: " + std::to_string(m.num_states) + " is not nx * ny * 72");
  if (m.num_places != 6 * m.parts * 4)
    throw std::invalid_argument("policy_t.num_places: expected " + std::to_string(6 * m.parts * 4) + ", got " +
                                std::to_string(m.num_places));
  p.value = m.value;
  p.action.assign(m.action.size(), planning::PolicyAction{});
  for (std::size_t s = 0; s < m.action.size(); ++s) {
    const int code = m.action[s];
    planning::PolicyAction& a = p.action[s];
    if (code == -1) continue;
    if (code >= 0 && code < m.parts) {
      a.kind = planning::PolicyActionKind::Push;
      a.part = static_cast<std::int16_t>(code);
    } else if (code >= kGraspBase && code < kGraspBase + 4 * m.parts) {
      a.kind = planning::PolicyActionKind::GraspPlace;
      a.part = static_cast<std::int16_t>((code - kGraspBase) / 4);
      a.roll = static_cast<std::int8_t>((code - kGraspBase) % 4);
      const int family = core::canonicalOf(static_cast<int>(s) / (m.nx * m.ny)) / core::kYawSteps;
      a.place = m.place[static_cast<std::size_t>((family * m.parts + a.part) * 4 + a.roll)];
      if (a.place < 0 || a.place >= m.num_states)
        throw std::invalid_argument("policy_t.place: state " + std::to_string(s) + "'s grasp has no place");
    } else {
      throw std::invalid_argument("policy_t.action: unknown code " + std::to_string(code) + " at state " +
                                  std::to_string(s));
    }
  }
  p.validate();
  return p;
}

}  // namespace pushgrasp::messaging
