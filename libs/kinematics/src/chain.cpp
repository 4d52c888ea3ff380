#include "pushgrasp/kinematics/chain.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>

namespace pushgrasp::kinematics {
namespace {

Eigen::Isometry3d toIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  X.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y,
                                  pose.rotation.z).normalized().toRotationMatrix();
  return X;
}

Eigen::Isometry3d jointMotion(JointType type, const Eigen::Vector3d& axis, double q) {
  Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
  if (type == JointType::Revolute) {
    M.linear() = axisRotation(axis, q);
  } else {
    M.translation() = axis * q;
  }
  return M;
}

}  // namespace

Eigen::Matrix3d axisRotation(const Eigen::Vector3d& a, double angle) {
  const double s = std::sin(angle), c = std::cos(angle), v = 1.0 - c;
  Eigen::Matrix3d R;
  R << c + a.x() * a.x() * v, a.x() * a.y() * v - a.z() * s, a.x() * a.z() * v + a.y() * s,
      a.y() * a.x() * v + a.z() * s, c + a.y() * a.y() * v, a.y() * a.z() * v - a.x() * s,
      a.z() * a.x() * v - a.y() * s, a.z() * a.y() * v + a.x() * s, c + a.z() * a.z() * v;
  return R;
}

Eigen::Vector3d rotationLog(const Eigen::Matrix3d& R) {
  const double cos_angle = std::clamp((R.trace() - 1.0) * 0.5, -1.0, 1.0);
  const double angle = std::acos(cos_angle);
  const Eigen::Vector3d w(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
  if (angle < 1e-6) return 0.5 * w;  // first order near the identity
  if (angle > M_PI - 1e-3) {
    // near pi: (R + R^T)/2 - cos(angle) I = (1 - cos(angle)) a a^T; sign of a from w
    const Eigen::Matrix3d B = (0.5 * (R + R.transpose()) - cos_angle * Eigen::Matrix3d::Identity()) /
                              (1.0 - cos_angle);
    int i = 0;
    B.diagonal().maxCoeff(&i);
    Eigen::Vector3d axis = B.col(i) / std::sqrt(std::max(B(i, i), 1e-300));
    if (axis.dot(w) < 0) axis = -axis;
    return axis.normalized() * angle;
  }
  return w * (angle / (2.0 * std::sin(angle)));
}

Eigen::VectorXd ChainModel::lowerLimits() const {
  Eigen::VectorXd v(dof());
  for (int i = 0; i < dof(); ++i) v[i] = joints[i].lower;
  return v;
}
Eigen::VectorXd ChainModel::upperLimits() const {
  Eigen::VectorXd v(dof());
  for (int i = 0; i < dof(); ++i) v[i] = joints[i].upper;
  return v;
}
Eigen::VectorXd ChainModel::midLimits() const { return 0.5 * (lowerLimits() + upperLimits()); }

int ChainModel::linkIndex(const std::string& name) const {
  for (std::size_t i = 0; i < links.size(); ++i)
    if (links[i].name == name) return static_cast<int>(i);
  return -1;
}

std::vector<std::string> ChainModel::jointNames() const {
  std::vector<std::string> names;
  for (const auto& j : joints) names.push_back(j.name);
  return names;
}

ChainModel parseChain(const std::string& urdf_xml, const std::string& base_link,
                      const std::string& tip_link, const std::map<std::string, double>& locked,
                      const std::string& source) {
  // urdfdom reports parse errors through console_bridge: keep stderr to our one-line errors
  static std::once_flag quiet;
  std::call_once(quiet, [] { console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE); });
  // tinyxml 2.6 (under urdfdom) reads past the end of a text ending in a truncated UTF-8
  // sequence (found by tests/fuzz urdf): refuse what is not UTF-8 before parsing
  for (std::size_t i = 0; i < urdf_xml.size();) {
    const auto c = static_cast<unsigned char>(urdf_xml[i]);
    const std::size_t n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xe ? 3 : (c >> 3) == 0x1e ? 4 : 0;
    bool ok = n > 0 && c != 0 && i + n <= urdf_xml.size();
    for (std::size_t k = 1; ok && k < n; ++k) ok = (static_cast<unsigned char>(urdf_xml[i + k]) >> 6) == 0x2;
    if (!ok) throw std::invalid_argument(source + ": not UTF-8 text (byte " + std::to_string(i) + ")");
    i += n;
  }
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(urdf_xml);
  if (!urdf) throw std::invalid_argument(source + ": not a valid URDF (urdfdom could not parse it)");
  constexpr std::size_t kMaxLinks = 1000;  // a robot arm has tens; a generated monster is refused
  if (urdf->links_.size() > kMaxLinks)
    throw std::invalid_argument(source + ": " + std::to_string(urdf->links_.size()) + " links (at most " +
                                std::to_string(kMaxLinks) + ")");
  // urdfdom accepts a loop of joints away from the root: every link must reach the root
  for (const auto& [name, start] : urdf->links_) {
    std::size_t up = 0;
    for (urdf::LinkConstSharedPtr l = start; l && l->parent_joint; l = urdf->getLink(l->parent_joint->parent_link_name))
      if (++up > urdf->links_.size())
        throw std::invalid_argument(source + ": the joints above link '" + name + "' form a cycle");
  }
  if (!urdf->getLink(base_link))
    throw std::invalid_argument(source + ": robot '" + urdf->getName() + "' has no link '" +
                                base_link + "' (chain base)");
  if (!urdf->getLink(tip_link))
    throw std::invalid_argument(source + ": robot '" + urdf->getName() + "' has no link '" +
                                tip_link + "' (chain tip)");

  // walk up from the tip to the base
  std::vector<urdf::JointConstSharedPtr> path;
  urdf::LinkConstSharedPtr link = urdf->getLink(tip_link);
  while (link && link->name != base_link) {
    if (!link->parent_joint)
      throw std::invalid_argument(source + ": link '" + tip_link + "' is not below link '" +
                                  base_link + "' (no chain between them)");
    path.push_back(link->parent_joint);
    if (path.size() > urdf->links_.size())
      throw std::invalid_argument(source + ": the joints above link '" + tip_link + "' form a cycle");
    link = urdf->getLink(link->parent_joint->parent_link_name);
  }
  std::reverse(path.begin(), path.end());

  ChainModel m;
  m.base_link = base_link;
  m.tip_link = tip_link;
  m.links.push_back({base_link, -1, Eigen::Isometry3d::Identity()});
  std::map<std::string, double> unused = locked;
  Eigen::Isometry3d X_acc = Eigen::Isometry3d::Identity();  // since the last moving joint
  for (const auto& uj : path) {
    const Eigen::Isometry3d X_origin = toIsometry(uj->parent_to_joint_origin_transform);
    const Eigen::Vector3d axis(uj->axis.x, uj->axis.y, uj->axis.z);
    const bool moving = uj->type == urdf::Joint::REVOLUTE || uj->type == urdf::Joint::CONTINUOUS ||
                        uj->type == urdf::Joint::PRISMATIC;
    if (!moving && uj->type != urdf::Joint::FIXED)
      throw std::invalid_argument(source + ": joint '" + uj->name +
                                  "' has a type the chain cannot use (only revolute, continuous, "
                                  "prismatic, fixed)");
    const JointType type = uj->type == urdf::Joint::PRISMATIC ? JointType::Prismatic : JointType::Revolute;
    auto lk = unused.find(uj->name);
    if (!moving || lk != unused.end()) {
      // fold fixed and locked joints into the running transform
      X_acc = X_acc * X_origin;
      if (moving) {
        if (axis.norm() < 1e-9) throw std::invalid_argument(source + ": joint '" + uj->name + "' has a zero axis");
        X_acc = X_acc * jointMotion(type, axis.normalized(), lk->second);
        unused.erase(lk);
      }
    } else {
      if (axis.norm() < 1e-9) throw std::invalid_argument(source + ": joint '" + uj->name + "' has a zero axis");
      Joint j;
      j.name = uj->name;
      j.type = type;
      j.X_prev_joint = X_acc * X_origin;
      j.axis = axis.normalized();
      if (uj->type == urdf::Joint::CONTINUOUS) {
        j.lower = -M_PI;
        j.upper = M_PI;
      } else {
        if (!uj->limits || !(uj->limits->upper > uj->limits->lower))
          throw std::invalid_argument(source + ": joint '" + uj->name + "' has no valid <limit> lower/upper");
        j.lower = uj->limits->lower;
        j.upper = uj->limits->upper;
      }
      m.joints.push_back(j);
      X_acc = Eigen::Isometry3d::Identity();
    }
    m.links.push_back({uj->child_link_name, m.dof() - 1, X_acc});
  }
  if (!unused.empty())
    throw std::invalid_argument(source + ": locked joint '" + unused.begin()->first +
                                "' is not a moving joint of the chain " + base_link + " -> " + tip_link);
  if (m.joints.empty())
    throw std::invalid_argument(source + ": chain " + base_link + " -> " + tip_link + " has no moving joints");
  m.X_last_tip = X_acc;
  m.locked = locked;

  // reach bound: joint-to-joint distances are invariant under the joints' motion
  Eigen::Isometry3d X_B_J0 = m.joints[0].X_prev_joint;
  m.reach_anchor_B = X_B_J0.translation();
  double bound = 0;
  for (int i = 1; i < m.dof(); ++i) {
    bound += m.joints[i].X_prev_joint.translation().norm();
    if (m.joints[i - 1].type == JointType::Prismatic)
      bound += std::max(std::abs(m.joints[i - 1].lower), std::abs(m.joints[i - 1].upper));
  }
  if (m.joints.back().type == JointType::Prismatic)
    bound += std::max(std::abs(m.joints.back().lower), std::abs(m.joints.back().upper));
  m.reach_bound_m = bound + m.X_last_tip.translation().norm();
  return m;
}

ChainData::ChainData(const ChainModel& model)
    : X_B_J(model.dof(), Eigen::Isometry3d::Identity()), J(6, model.dof()) {
  J.setZero();
}

namespace {
// k when `a` is +-e_k within 1e-12 (URDF joint axes mostly are), else -1
int coordinateAxis(const Eigen::Vector3d& a) {
  for (int k = 0; k < 3; ++k)
    if (std::abs(std::abs(a[k]) - 1.0) < 1e-12 && std::abs(a[(k + 1) % 3]) < 1e-12 && std::abs(a[(k + 2) % 3]) < 1e-12)
      return k;
  return -1;
}
}  // namespace

void forwardKinematics(const ChainModel& model, ChainData& data, const Eigen::Ref<const Eigen::VectorXd>& q) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int i = 0; i < model.dof(); ++i) {
    const Joint& j = model.joints[i];
    X = X * j.X_prev_joint;
    if (j.type == JointType::Revolute) {
      if (const int k = coordinateAxis(j.axis); k >= 0) {
        // about a coordinate axis only two columns turn: R * Rot(e_k, q) without the 3x3 product
        // (the builder's hottest path: FK runs twice per IK iteration)
        const double angle = j.axis[k] > 0 ? q[i] : -q[i];
        const double s = std::sin(angle), c = std::cos(angle);
        const int a = (k + 1) % 3, b = (k + 2) % 3;
        const Eigen::Vector3d ca = X.linear().col(a), cb = X.linear().col(b);
        X.linear().col(a) = c * ca + s * cb;
        X.linear().col(b) = c * cb - s * ca;
      } else {
        X.linear() = X.linear() * axisRotation(j.axis, q[i]);
      }
    } else {
      X.translation() += X.linear() * (j.axis * q[i]);
    }
    data.X_B_J[i] = X;
  }
  data.X_B_T = X * model.X_last_tip;
  data.X_B_G = data.X_B_T * model.X_tip_tool;
}

void computeJacobian(const ChainModel& model, ChainData& data) {
  const Eigen::Vector3d p = data.X_B_G.translation();
  for (int i = 0; i < model.dof(); ++i) {
    const Eigen::Vector3d z = data.X_B_J[i].linear() * model.joints[i].axis;
    if (model.joints[i].type == JointType::Revolute) {
      data.J.col(i).head<3>() = z.cross(p - data.X_B_J[i].translation());
      data.J.col(i).tail<3>() = z;
    } else {
      data.J.col(i).head<3>() = z;
      data.J.col(i).tail<3>().setZero();
    }
  }
}

Eigen::Isometry3d linkPose(const ChainModel& model, const ChainData& data, int link) {
  const LinkFrame& l = model.links.at(static_cast<std::size_t>(link));
  if (l.joint < 0) return l.X_joint_link;
  return data.X_B_J[l.joint] * l.X_joint_link;
}

}  // namespace pushgrasp::kinematics
