#include "robot_info.hpp"

#include <cmath>
#include <cstdio>
#include <map>

namespace pushgrasp::reach_app {
namespace kin = pushgrasp::kinematics;
using nlohmann::json;

namespace {

json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// fixed-XYZ angles (deg) of a rotation: R = Rz(y) Ry(p) Rx(r)
Eigen::Vector3d rpyDeg(const Eigen::Matrix3d& R) {
  const double p = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double r = std::atan2(R(2, 1), R(2, 2)), y = std::atan2(R(1, 0), R(0, 0));
  return Eigen::Vector3d(r, p, y) * (180.0 / M_PI);
}

json pose(const Eigen::Isometry3d& X) { return {{"xyz", vec(X.translation())}, {"rpy_deg", vec(rpyDeg(X.linear()))}}; }

json sizeJson(const kin::LinkShape& s) {
  switch (s.kind) {
    case kin::ShapeKind::Box: return {{"extents_m", vec(s.size)}};
    case kin::ShapeKind::Cylinder: return {{"radius_m", s.size.x()}, {"length_m", s.size.y()}};
    case kin::ShapeKind::Sphere: return {{"radius_m", s.size.x()}};
    case kin::ShapeKind::Capsule: return {{"radius_m", s.size.x()}, {"length_m", s.size.y()}};
    case kin::ShapeKind::Mesh: {
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
      for (const auto& v : s.vertices_S) {
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
      }
      return {{"scale", vec(s.size)}, {"vertices", s.vertices_S.size()}, {"triangles", s.triangles.size()},
              {"bounds_min_m", vec(lo)}, {"bounds_max_m", vec(hi)}};
    }
  }
  return json::object();
}

}  // namespace

json robotJson(const kin::Robot& robot) {
  const kin::ChainModel& m = robot.chain;
  const kin::CollisionModel& cm = robot.collision;
  json joints = json::array();
  for (const auto& j : m.joints)
    joints.push_back({{"name", j.name}, {"type", j.type == kin::JointType::Revolute ? "revolute" : "prismatic"},
                      {"lower", j.lower}, {"upper", j.upper}, {"axis", vec(j.axis)}});
  json locked = json::object();
  for (const auto& [n, v] : m.locked) locked[n] = v;
  json links = json::array();
  for (std::size_t li = 0; li < m.links.size(); ++li) {
    json shapes = json::array(), capsules = json::array();
    for (std::size_t si = 0; si < cm.shapes.size(); ++si) {
      const kin::LinkShape& s = cm.shapes[si];
      if (s.link_index != static_cast<int>(li)) continue;
      json js = {{"index", si}, {"kind", kin::shapeKindName(s.kind)}, {"source", kin::shapeSourceName(s.source)},
                 {"urdf_link", s.urdf_link}, {"size", sizeJson(s)}, {"pose_in_link", pose(s.X_L_S)},
                 {"gripper", s.gripper}};
      if (s.kind == kin::ShapeKind::Mesh) {
        js["uri"] = s.uri;
        js["file"] = s.mesh_file;
      }
      shapes.push_back(js);
    }
    for (const auto& c : cm.capsules)
      if (c.link_index == static_cast<int>(li))
        capsules.push_back({{"shape", c.shape}, {"radius_m", c.radius_m}, {"from", vec(c.from_L)}, {"to", vec(c.to_L)},
                            {"source", c.shape >= 0 && cm.shapes[static_cast<std::size_t>(c.shape)].source ==
                                                           kin::ShapeSource::Extra
                                           ? "extra"
                                           : "fitted"}});
    const int joint = m.links[li].joint;
    links.push_back({{"name", m.links[li].name}, {"after_joint", joint < 0 ? json(nullptr) : json(m.joints[static_cast<std::size_t>(joint)].name)},
                     {"shapes", shapes}, {"capsules", capsules}});
  }
  json pairs = json::array();
  int checked = 0;
  for (const auto& p : cm.pairs) {
    pairs.push_back({{"link1", m.links[static_cast<std::size_t>(p.a)].name}, {"link2", m.links[static_cast<std::size_t>(p.b)].name},
                     {"reason", kin::pairReasonName(p.reason)}, {"sample_hits", p.sample_hits}});
    checked += p.reason == kin::PairReason::Checked;
  }
  return {{"name", robot.name},
          {"urdf", robot.urdf_file.string()},
          {"srdf", robot.srdf_file.empty() ? json(nullptr) : json(robot.srdf_file.string())},
          {"base_link", m.base_link},
          {"tip_link", m.tip_link},
          {"dof", m.dof()},
          {"joints", joints},
          {"locked", locked},
          {"links", links},
          {"shapes", cm.shapes.size()},
          {"capsules", cm.capsules.size()},
          {"contact_tolerance_m", cm.contact_tolerance_m},
          {"clearance_m", cm.clearance_m},
          {"self_collision", {{"enabled", cm.self_collision}, {"samples", cm.self_samples}, {"checked_pairs", checked}, {"pairs", pairs}}},
          {"tool", {{"in", m.tip_link}, {"xyz", vec(m.X_tip_tool.translation())}, {"rpy_deg", vec(rpyDeg(m.X_tip_tool.linear()))}}},
          {"base_in_table", pose(robot.X_W_B)}};
}

std::string robotText(const kin::Robot& robot) {
  const json j = robotJson(robot);
  std::string out;
  char buf[512];
  auto line = [&](const char* fmt, auto... args) {
    std::snprintf(buf, sizeof buf, fmt, args...);
    out += buf;
  };
  line("robot %s: chain %s -> %s, %d joints (URDF %s)\n", robot.name.c_str(), robot.chain.base_link.c_str(),
       robot.chain.tip_link.c_str(), robot.chain.dof(), robot.urdf_file.string().c_str());
  line("joints (rad or m):\n");
  for (const auto& jt : j["joints"])
    line("  %-20s %-9s [%8.4f, %8.4f]\n", jt["name"].get<std::string>().c_str(), jt["type"].get<std::string>().c_str(),
         jt["lower"].get<double>(), jt["upper"].get<double>());
  for (const auto& [n, v] : robot.chain.locked) line("  %-20s locked at %.4f\n", n.c_str(), v);
  line("collision shapes per link (source: urdf_primitive, urdf_mesh, extra; each enclosed by fitted capsules):\n");
  for (const auto& l : j["links"]) {
    if (l["shapes"].empty()) continue;
    line("  %s\n", l["name"].get<std::string>().c_str());
    for (const auto& s : l["shapes"]) {
      std::string what = s["kind"].get<std::string>();
      what.append(" ").append(s["source"].get<std::string>());
      if (s.contains("file")) what.append(" ").append(s["file"].get<std::string>());
      if (s["urdf_link"] != l["name"]) what.append(" (of ").append(s["urdf_link"].get<std::string>()).append(")");
      if (s["gripper"].get<bool>()) what.append(" [gripper]");
      line("    #%-3d %s %s\n", s["index"].get<int>(), what.c_str(), s["size"].dump().c_str());
    }
    for (const auto& c : l["capsules"])
      line("         capsule %-6s r %.4f from %s to %s\n", c["source"].get<std::string>().c_str(), c["radius_m"].get<double>(),
           c["from"].dump().c_str(), c["to"].dump().c_str());
  }
  const json& sc = j["self_collision"];
  line("self-collision: %s, %d pairs checked (default pairs from %d random postures)\n",
       sc["enabled"].get<bool>() ? "on" : "off", sc["checked_pairs"].get<int>(), sc["samples"].get<int>());
  std::map<std::string, int> by_reason;
  for (const auto& p : sc["pairs"]) {
    ++by_reason[p["reason"].get<std::string>()];
    line("  %-16s %-16s %-9s (touched in %d)\n", p["link1"].get<std::string>().c_str(), p["link2"].get<std::string>().c_str(),
         p["reason"].get<std::string>().c_str(), p["sample_hits"].get<int>());
  }
  line("tool frame G in %s: xyz %s, rpy_deg %s\n", robot.chain.tip_link.c_str(), j["tool"]["xyz"].dump().c_str(),
       j["tool"]["rpy_deg"].dump().c_str());
  return out;
}

}  // namespace pushgrasp::reach_app
