#include "pushgrasp/messaging/convert.hpp"

#include "pushgrasp/core/orientation.hpp"
#include "pushgrasp/core/util.hpp"

#include <chrono>
#include <cstdio>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pushgrasp::messaging {
namespace {

[[noreturn]] void bad(const std::string& type, const std::string& field, const std::string& what) {
  throw std::invalid_argument(type + "." + field + ": " + what);
}

void requireFinite(const std::string& type, const std::string& field, double v) {
  if (!std::isfinite(v)) bad(type, field, "not a finite number");
}

// no table the config accepts is bigger than core::kMaxTableSizeM: a coordinate far beyond is garbage
constexpr double kMaxCoordinateM = 100.0;
// a model's counts are trials (or experience weights): a billion per entry is far beyond any run,
// and a count near DBL_MAX would make every probability 1
constexpr double kMaxModelCount = 1e9;
constexpr double kMaxModelPrior = 1e6;
constexpr std::size_t kMaxNameBytes = 256;

void requireLength(const std::string& type, const std::string& field, const std::string& s, std::size_t max) {
  if (s.size() > max) bad(type, field, std::to_string(s.size()) + " bytes, more than " + std::to_string(max));
}

void requireRange(const std::string& type, const std::string& field, long long v, long long lo,
                  long long hi) {
  if (v < lo || v > hi)
    bad(type, field, std::to_string(v) + " is outside " + std::to_string(lo) + ".." + std::to_string(hi));
}

// bits <-> bytes, little bit order within a byte
std::vector<std::uint8_t> packBits(const std::vector<std::uint8_t>& bits) {
  std::vector<std::uint8_t> bytes((bits.size() + 7) / 8, 0);
  for (std::size_t i = 0; i < bits.size(); ++i)
    if (bits[i]) bytes[i / 8] |= static_cast<std::uint8_t>(1u << (i % 8));
  return bytes;
}

std::vector<std::uint8_t> unpackBits(const std::vector<std::uint8_t>& bytes, std::size_t n) {
  std::vector<std::uint8_t> bits(n, 0);
  for (std::size_t i = 0; i < n; ++i) bits[i] = (bytes[i / 8] >> (i % 8)) & 1u;
  return bits;
}

constexpr int kMaxGrid = 1000;       // cells per axis
constexpr long long kMaxCells = 1000000;

planning::PlanMode modeFromName(const std::string& s) {
  if (s.empty()) bad("plan_t", "mode", "empty (push, grasp or mixed)");
  try {
    return planning::parseMode(s);
  } catch (const std::invalid_argument&) {
    bad("plan_t", "mode", "unknown mode '" + s + "' (push, grasp or mixed)");
  }
}

planning::PlanStatus statusFromMsg(int status) {
  requireRange("plan_t", "status", status, pushgrasp::plan_t::SOLVED, pushgrasp::plan_t::INVALID_GOAL);
  return static_cast<planning::PlanStatus>(status);
}

// the wire's constants are the enum's values
static_assert(pushgrasp::plan_t::SOLVED == static_cast<int>(planning::PlanStatus::Solved));
static_assert(pushgrasp::plan_t::APPROXIMATE == static_cast<int>(planning::PlanStatus::Approximate));
static_assert(pushgrasp::plan_t::FAILED == static_cast<int>(planning::PlanStatus::Failed));
static_assert(pushgrasp::plan_t::INVALID_START == static_cast<int>(planning::PlanStatus::InvalidStart));
static_assert(pushgrasp::plan_t::INVALID_GOAL == static_cast<int>(planning::PlanStatus::InvalidGoal));
static_assert(pushgrasp::plan_action_t::PUSH == static_cast<int>(planning::ActionKind::Push));
static_assert(pushgrasp::plan_action_t::GRASP == static_cast<int>(planning::ActionKind::Grasp));
static_assert(pushgrasp::plan_action_t::PLACE == static_cast<int>(planning::ActionKind::Place));

}  // namespace

std::int64_t nowUtime() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// --- poses and objects -----------------------------------------------------------------------

pushgrasp::object_pose_t toMsg(const core::ObjectPose& p) {
  pushgrasp::object_pose_t m{};
  m.utime = 0;
  m.x = p.x;
  m.y = p.y;
  m.ori = static_cast<int16_t>(p.ori);
  return m;
}

core::ObjectPose fromMsg(const pushgrasp::object_pose_t& m) {
  requireFinite("object_pose_t", "x", m.x);
  requireFinite("object_pose_t", "y", m.y);
  if (std::abs(m.x) > kMaxCoordinateM || std::abs(m.y) > kMaxCoordinateM) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "(%g, %g) m is not on any table", m.x, m.y);
    bad("object_pose_t", "x", buf);
  }
  requireRange("object_pose_t", "ori", m.ori, 0, core::kNumOrientations - 1);
  return {m.x, m.y, m.ori};
}

pushgrasp::object_spec_t toMsg(const core::ObjectSpec& s) {
  pushgrasp::object_spec_t m{};
  m.name = s.name;
  m.class_name = core::className(s.cls);
  m.dims[0] = s.dims.x;
  m.dims[1] = s.dims.y;
  m.dims[2] = s.dims.z;
  m.mass = s.mass_kg;
  m.friction = s.friction;
  return m;
}

learning::Experience fromMsg(const pushgrasp::action_outcome_t& m) {
  learning::Experience e;
  if (m.kind != 0 && m.kind != 1)
    throw std::invalid_argument("action_outcome_t.kind: " + std::to_string(m.kind) + " (0 push, 1 grasp)");
  e.kind = m.kind == 0 ? learning::Experience::Kind::Push : learning::Experience::Kind::Grasp;
  e.dims = core::ObjectDims{m.dims[0], m.dims[1], m.dims[2]};
  e.ori = m.ori;
  e.part = m.part;
  e.cell = m.cell;
  e.outcome_ori = m.outcome_ori;
  e.roll = m.gripper_roll;
  e.success = m.success;
  return e;
}

core::ObjectSpec fromMsg(const pushgrasp::object_spec_t& m) {
  requireLength("object_spec_t", "name", m.name, kMaxNameBytes);
  requireLength("object_spec_t", "class_name", m.class_name, kMaxNameBytes);
  for (int i = 0; i < 3; ++i) {
    requireFinite("object_spec_t", "dims", m.dims[i]);
    if (m.dims[i] <= 0 || m.dims[i] > 2.0)
      bad("object_spec_t", "dims", std::to_string(m.dims[i]) + " m is not a size in (0, 2] m");
  }
  requireFinite("object_spec_t", "mass", m.mass);
  requireFinite("object_spec_t", "friction", m.friction);
  if (m.mass <= 0) bad("object_spec_t", "mass", std::to_string(m.mass) + " kg is not positive");
  if (m.friction < 0) bad("object_spec_t", "friction", std::to_string(m.friction) + " is negative");
  core::ObjectSpec s;
  s.name = m.name;
  s.dims = core::canonicalDims(m.dims[0], m.dims[1], m.dims[2]);
  s.cls = core::classify(s.dims);
  if (!m.class_name.empty() && m.class_name != core::className(s.cls))
    bad("object_spec_t", "class_name",
        "'" + m.class_name + "' does not match dims (class " + core::className(s.cls) + ")");
  s.mass_kg = m.mass;
  s.friction = m.friction;
  return s;
}

// --- reach maps ------------------------------------------------------------------------------

pushgrasp::reach_map_t toMsg(const reachability::ReachMap& map) {
  pushgrasp::reach_map_t m{};
  m.utime = map.provenance.created_utime;
  m.robot = map.provenance.robot;
  m.urdf_hash = map.provenance.urdf_hash;
  m.config_hash = map.provenance.config_hash;
  m.robot_fingerprint = map.provenance.fingerprint;
  m.shard_k = map.provenance.shard_k;
  m.shard_n = map.provenance.shard_n;
  m.nx = map.nx;
  m.ny = map.ny;
  m.nz = map.nz;
  m.orientations = map.orientations;
  m.cell_size = map.cell_size_m;
  for (int i = 0; i < 3; ++i) m.origin[i] = map.origin_W[i];
  m.push_bits = packBits(map.push);
  m.grasp_bits = packBits(map.grasp);
  m.num_bytes = static_cast<int32_t>(m.push_bits.size());
  if (m.grasp_bits.size() != m.push_bits.size())
    throw std::invalid_argument("reach map: push and grasp arrays differ in size");
  std::vector<std::uint8_t> done = map.done;
  if (done.empty()) done.assign(static_cast<std::size_t>(map.cells()), 1);
  m.done_bits = packBits(done);
  m.num_done_bytes = static_cast<int32_t>(m.done_bits.size());
  return m;
}

reachability::ReachMap fromMsg(const pushgrasp::reach_map_t& m) {
  const std::string t = "reach_map_t";
  requireRange(t, "nx", m.nx, 1, kMaxGrid);
  requireRange(t, "ny", m.ny, 1, kMaxGrid);
  requireRange(t, "nz", m.nz, 1, kMaxGrid);
  requireRange(t, "orientations", m.orientations, core::kNumOrientations, core::kNumOrientations);
  const long long cells = static_cast<long long>(m.nx) * m.ny * m.nz;
  if (cells > kMaxCells) bad(t, "nx*ny*nz", std::to_string(cells) + " cells is more than " + std::to_string(kMaxCells));
  requireRange(t, "shard_n", m.shard_n, 1, 1 << 20);
  requireRange(t, "shard_k", m.shard_k, 0, m.shard_n - 1);
  requireFinite(t, "cell_size", m.cell_size);
  if (m.cell_size <= 0) bad(t, "cell_size", "not positive");
  for (double o : m.origin) requireFinite(t, "origin", o);
  const std::size_t entries = static_cast<std::size_t>(cells) * m.orientations;
  const std::size_t bytes = (entries + 7) / 8;
  if (m.num_bytes < 0 || static_cast<std::size_t>(m.num_bytes) != bytes)
    bad(t, "num_bytes", std::to_string(m.num_bytes) + " does not fit the grid (" + std::to_string(bytes) + ")");
  if (m.num_done_bytes < 0 || static_cast<std::size_t>(m.num_done_bytes) != (static_cast<std::size_t>(cells) + 7) / 8)
    bad(t, "num_done_bytes", std::to_string(m.num_done_bytes) + " does not fit the grid");
  reachability::ReachMap map;
  map.nx = m.nx;
  map.ny = m.ny;
  map.nz = m.nz;
  map.orientations = m.orientations;
  map.cell_size_m = m.cell_size;
  map.origin_W = Eigen::Vector3d(m.origin[0], m.origin[1], m.origin[2]);
  map.push = unpackBits(m.push_bits, entries);
  map.grasp = unpackBits(m.grasp_bits, entries);
  map.done = unpackBits(m.done_bits, static_cast<std::size_t>(cells));
  map.provenance.robot = m.robot;
  map.provenance.urdf_hash = m.urdf_hash;
  map.provenance.config_hash = m.config_hash;
  map.provenance.fingerprint = m.robot_fingerprint;
  map.provenance.created_utime = m.utime;
  map.provenance.shard_k = m.shard_k;
  map.provenance.shard_n = m.shard_n;
  return map;
}

// --- transition models -----------------------------------------------------------------------

pushgrasp::transition_model_t toMsg(const learning::PushModel* push, const learning::GraspModel* grasp) {
  if (!push && !grasp) throw std::invalid_argument("a model file needs a push or a grasp model");
  pushgrasp::transition_model_t m{};
  const core::ObjectDims dims = push ? push->dims() : grasp->dims();
  const learning::ModelProvenance& prov = push ? push->provenance : grasp->provenance;
  m.utime = prov.created_utime ? prov.created_utime : core::creationUtime();
  m.class_name = core::className(core::classify(dims));
  m.dims[0] = dims.x;
  m.dims[1] = dims.y;
  m.dims[2] = dims.z;
  m.discretization = core::kDefaultD;
  m.num_parts = push ? push->parts() : grasp->parts();
  m.engine = prov.engine;
  m.config_hash = prov.config_hash;
  m.seed = static_cast<int64_t>(prov.seed);
  m.shard_k = prov.shard_k;
  m.shard_n = prov.shard_n;
  m.has_push = push != nullptr;
  if (push) {
    m.push_prior = push->priorAlpha();
    for (int c = 0; c < learning::kCanonical; ++c)
      for (int p = 0; p < push->parts(); ++p)
        for (int o = 0; o < learning::kOutcomes; ++o) {
          const double n = push->count(c, p, o);
          if (n == 0) continue;
          m.push_row.push_back(c * push->parts() + p);
          m.push_outcome.push_back(static_cast<int16_t>(o));
          m.push_count.push_back(n);
        }
    m.num_push = static_cast<int32_t>(m.push_row.size());
  }
  m.has_grasp = grasp != nullptr;
  if (grasp) {
    if (push && grasp->parts() != push->parts())
      throw std::invalid_argument("push and grasp models are of different objects");
    m.grasp_prior_a = grasp->priorA();
    m.grasp_prior_b = grasp->priorB();
    for (int c = 0; c < learning::kCanonical; ++c)
      for (int p = 0; p < grasp->parts(); ++p)
        for (int r = 0; r < 4; ++r) {
          m.grasp_success.push_back(grasp->successes(c, p, r));
          m.grasp_total.push_back(grasp->trials(12 * c, p, r));
        }
    m.num_grasp = static_cast<int32_t>(m.grasp_success.size());
  }
  return m;
}

Models fromMsg(const pushgrasp::transition_model_t& m) {
  const std::string t = "transition_model_t";
  for (double d : m.dims) {
    requireFinite(t, "dims", d);
    if (d <= 0 || d > 2.0) bad(t, "dims", std::to_string(d) + " m is not a size in (0, 2] m");
  }
  const core::ObjectDims dims = core::canonicalDims(m.dims[0], m.dims[1], m.dims[2]);
  const core::ObjectClass cls = core::classFromName(m.class_name);
  if (cls != core::classify(dims))
    bad(t, "class_name", "'" + m.class_name + "' does not match dims (class " + core::className(core::classify(dims)) + ")");
  const int parts = static_cast<int>(core::objectParts(dims).size());
  if (m.num_parts != parts) bad(t, "num_parts", std::to_string(m.num_parts) + " but class " + m.class_name + " has " + std::to_string(parts));
  requireRange(t, "shard_n", m.shard_n, 1, 1 << 20);
  requireRange(t, "shard_k", m.shard_k, 0, m.shard_n - 1);
  learning::ModelProvenance prov;
  prov.engine = m.engine;
  prov.config_hash = m.config_hash;
  prov.seed = static_cast<std::uint64_t>(m.seed);
  prov.created_utime = m.utime;
  prov.shard_k = m.shard_k;
  prov.shard_n = m.shard_n;

  Models out;
  if (m.has_push) {
    requireFinite(t, "push_prior", m.push_prior);
    if (m.push_prior < 0 || m.push_prior > kMaxModelPrior) bad(t, "push_prior", "outside 0..1e6");
    learning::PushModel push(dims, core::kDefaultD, m.push_prior);
    for (int i = 0; i < m.num_push; ++i) {
      const int row = m.push_row[i];
      requireRange(t, "push_row", row, 0, learning::kCanonical * parts - 1);
      requireRange(t, "push_outcome", m.push_outcome[i], 0, learning::kOutcomes - 1);
      requireFinite(t, "push_count", m.push_count[i]);
      if (m.push_count[i] < 0 || m.push_count[i] > kMaxModelCount)
        bad(t, "push_count", std::to_string(m.push_count[i]) + " is outside 0..1e9");
      const int c = row / parts, p = row % parts;
      const int o = m.push_outcome[i];
      push.add(12 * c, p, o / core::kNumOrientations, o % core::kNumOrientations, m.push_count[i]);
    }
    push.provenance = prov;
    out.push = std::move(push);
  }
  if (m.has_grasp) {
    if (m.num_grasp != learning::kCanonical * parts * 4)
      bad(t, "num_grasp", std::to_string(m.num_grasp) + " entries, expected " + std::to_string(learning::kCanonical * parts * 4));
    requireFinite(t, "grasp_prior_a", m.grasp_prior_a);
    requireFinite(t, "grasp_prior_b", m.grasp_prior_b);
    if (m.grasp_prior_a < 0 || m.grasp_prior_b < 0 || m.grasp_prior_a > kMaxModelPrior || m.grasp_prior_b > kMaxModelPrior)
      bad(t, "grasp_prior_a", "Beta prior outside 0..1e6");
    learning::GraspModel grasp(dims, core::kDefaultD, m.grasp_prior_a, m.grasp_prior_b);
    for (int i = 0; i < m.num_grasp; ++i) {
      const double s = m.grasp_success[i], n = m.grasp_total[i];
      requireFinite(t, "grasp_success", s);
      requireFinite(t, "grasp_total", n);
      if (s < 0 || n < s || n > kMaxModelCount)
        bad(t, "grasp_total", "successes " + std::to_string(s) + " of " + std::to_string(n) + " trials (at most 1e9)");
      const int c = i / (parts * 4), p = (i / 4) % parts, r = i % 4;
      if (s > 0) grasp.add(12 * c, p, r, true, s);
      if (n - s > 0) grasp.add(12 * c, p, r, false, n - s);
    }
    grasp.provenance = prov;
    out.grasp = std::move(grasp);
  }
  if (!out.push && !out.grasp) bad(t, "has_push", "the model has neither a push nor a grasp section");
  return out;
}

// --- plans -----------------------------------------------------------------------------------

pushgrasp::plan_t toMsg(const planning::Plan& plan) {
  pushgrasp::plan_t m{};
  m.utime = nowUtime();
  m.request_id = plan.request_id;
  m.task_id = 0;
  m.seed = static_cast<int64_t>(plan.seed);
  m.status = static_cast<int8_t>(plan.status);
  m.reason = plan.reason;
  m.mode = planning::modeName(plan.mode);
  m.start = toMsg(plan.start);
  m.goal = toMsg(plan.goal);
  m.final_pose = toMsg(plan.final_pose);
  m.distance = plan.distance;
  for (const planning::PlanAction& a : plan.actions) {
    pushgrasp::plan_action_t ma{};
    ma.kind = static_cast<int8_t>(a.kind);
    ma.part = static_cast<int16_t>(a.part);
    ma.gripper_roll = static_cast<int8_t>(a.gripper_roll);
    ma.gripper_ori = static_cast<int8_t>(a.gripper_ori);
    ma.gripper_world_ori = static_cast<int16_t>(a.gripper_world_ori);
    for (int i = 0; i < 3; ++i) {
      ma.gripper_position[i] = a.gripper_position_W[i];
      ma.push_direction[i] = a.push_direction_W[i];
    }
    ma.before = toMsg(a.before);
    ma.expected = toMsg(a.expected);
    ma.probability = a.probability;
    m.actions.push_back(ma);
  }
  m.num_actions = static_cast<int32_t>(m.actions.size());
  for (const planning::TreeNode& n : plan.tree) {
    pushgrasp::tree_node_t mn{};
    mn.pose = toMsg(n.pose);
    mn.parent = n.parent;
    m.tree.push_back(mn);
  }
  m.num_nodes = static_cast<int32_t>(m.tree.size());
  m.path_nodes.assign(plan.path_nodes.begin(), plan.path_nodes.end());
  m.num_path_nodes = static_cast<int32_t>(m.path_nodes.size());
  m.targets = plan.targets;
  m.cost = plan.cost;
  m.success_probability = plan.success_probability;
  m.time_ms = plan.time_ms;
  m.push_only_cost = plan.push_only_cost;
  m.grasp_path_cost = plan.grasp_path_cost;
  return m;
}

planning::PlanRequest fromMsg(const pushgrasp::plan_request_t& m) {
  const std::string t = "plan_request_t";
  planning::PlanRequest r;
  r.request_id = m.request_id;
  r.seed = static_cast<std::uint64_t>(m.seed);
  r.object = fromMsg(m.object).cls;
  r.start = fromMsg(m.start);
  r.goal = fromMsg(m.goal);
  try {
    r.mode = planning::parseMode(m.mode);
  } catch (const std::invalid_argument& e) {
    bad(t, "mode", e.what());
  }
  r.rule = m.rule;
  r.time_limit_s = m.time_limit;
  r.max_targets = m.max_targets;
  if (m.num_obstacles < 0 || m.num_obstacles > 1000 || static_cast<std::size_t>(m.num_obstacles) != m.obstacles.size())
    bad(t, "num_obstacles", std::to_string(m.num_obstacles) + " is outside 0..1000");
  for (const pushgrasp::obstacle_t& o : m.obstacles) {
    planning::Obstacle ob;
    ob.center_W = {o.center[0], o.center[1]};
    ob.half_size = {o.half_size[0], o.half_size[1]};
    ob.yaw = o.yaw;
    ob.height_m = o.height;
    r.obstacles.push_back(ob);
  }
  requireRange(t, "num_refused", m.num_refused, 0, planning::kMaxRefusedActions);
  if (static_cast<std::size_t>(m.num_refused) != m.refused_kind.size() ||
      static_cast<std::size_t>(m.num_refused) != m.refused_part.size())
    bad(t, "num_refused", std::to_string(m.num_refused) + " is unlike refused_kind / refused_part");
  for (int i = 0; i < m.num_refused; ++i) {
    const auto k = static_cast<std::size_t>(i);
    requireRange(t, "refused_kind", m.refused_kind[k], 0, 1);
    requireRange(t, "refused_part", m.refused_part[k], 0, planning::kMaxObjectParts - 1);
    r.refused.push_back({m.refused_kind[k] == 0 ? planning::ActionKind::Push : planning::ActionKind::Grasp,
                         m.refused_part[k]});
  }
  return r;
}

planning::Plan fromMsg(const pushgrasp::plan_t& m) {
  const std::string t = "plan_t";
  // what a plan may hold (the decoder itself only bounds counts by the message's size)
  requireRange(t, "num_actions", m.num_actions, 0, planning::kMaxPlanActions);
  requireRange(t, "num_nodes", m.num_nodes, 0, planning::kMaxPlanTreeNodes);
  requireLength(t, "reason", m.reason, planning::kMaxReasonBytes);
  planning::Plan plan;
  plan.request_id = m.request_id;
  plan.seed = static_cast<std::uint64_t>(m.seed);
  plan.reason = m.reason;
  plan.status = statusFromMsg(m.status);
  plan.mode = modeFromName(m.mode);
  plan.start = fromMsg(m.start);
  plan.goal = fromMsg(m.goal);
  plan.final_pose = fromMsg(m.final_pose);
  plan.distance = m.distance;
  plan.actions.reserve(m.actions.size());
  for (const pushgrasp::plan_action_t& ma : m.actions) {
    planning::PlanAction a;
    requireRange(t, "actions.kind", ma.kind, pushgrasp::plan_action_t::PUSH, pushgrasp::plan_action_t::PLACE);
    requireRange(t, "actions.gripper_roll", ma.gripper_roll, 0, 3);
    requireRange(t, "actions.gripper_ori", ma.gripper_ori, 0, core::kNumGripperOrientations - 1);
    requireRange(t, "actions.gripper_world_ori", ma.gripper_world_ori, 0, core::kNumOrientations - 1);
    requireRange(t, "actions.part", ma.part, 0, 1000);
    a.kind = static_cast<planning::ActionKind>(ma.kind);
    a.part = ma.part;
    a.gripper_roll = ma.gripper_roll;
    a.gripper_ori = ma.gripper_ori;
    a.gripper_world_ori = ma.gripper_world_ori;
    for (int i = 0; i < 3; ++i) {
      requireFinite(t, "actions.gripper_position", ma.gripper_position[i]);
      requireFinite(t, "actions.push_direction", ma.push_direction[i]);
      a.gripper_position_W[i] = ma.gripper_position[i];
      a.push_direction_W[i] = ma.push_direction[i];
    }
    a.before = fromMsg(ma.before);
    a.expected = fromMsg(ma.expected);
    a.probability = ma.probability;
    plan.actions.push_back(a);
  }
  const int nodes = static_cast<int>(m.tree.size());
  for (const pushgrasp::tree_node_t& mn : m.tree) {
    requireRange(t, "tree.parent", mn.parent, -1, nodes - 1);
    plan.tree.push_back({fromMsg(mn.pose), mn.parent});
  }
  for (int32_t i : m.path_nodes) {
    requireRange(t, "path_nodes", i, 0, nodes - 1);
    plan.path_nodes.push_back(i);
  }
  plan.targets = m.targets;
  plan.cost = m.cost;
  plan.success_probability = m.success_probability;
  plan.time_ms = m.time_ms;
  plan.push_only_cost = m.push_only_cost;
  plan.grasp_path_cost = m.grasp_path_cost;
  return plan;
}

}  // namespace pushgrasp::messaging
