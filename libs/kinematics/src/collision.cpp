#include "pushgrasp/kinematics/collision.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pushgrasp::kinematics {
namespace {

double pointBoxDistance(const Eigen::Vector3d& p, const Box& box) {
  const Eigen::Vector3d d = (box.min_W - p).cwiseMax(p - box.max_W).cwiseMax(0.0);
  return d.norm();
}

}  // namespace

double segmentBoxDistance(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Box& box) {
  double t = 0;
  return segmentBoxDistance(a, b, box, t);
}

double capsuleReach(const Capsule& c, const CollisionModel& cm) {
  return c.radius_m + (c.gripper ? -cm.contact_tolerance_m : cm.clearance_m);
}

double segmentBoxDistance(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Box& box, double& t) {
  // the distance to a convex set is convex along the segment: golden-section search
  constexpr double kInvPhi = 0.6180339887498949;
  double lo = 0, hi = 1;
  double t1 = hi - kInvPhi * (hi - lo), t2 = lo + kInvPhi * (hi - lo);
  double f1 = pointBoxDistance(a + t1 * (b - a), box), f2 = pointBoxDistance(a + t2 * (b - a), box);
  for (int i = 0; i < 40 && hi - lo > 1e-6; ++i) {
    if (f1 <= f2) {
      hi = t2;
      t2 = t1;
      f2 = f1;
      t1 = hi - kInvPhi * (hi - lo);
      f1 = pointBoxDistance(a + t1 * (b - a), box);
    } else {
      lo = t1;
      t1 = t2;
      f1 = f2;
      t2 = lo + kInvPhi * (hi - lo);
      f2 = pointBoxDistance(a + t2 * (b - a), box);
    }
    if (std::min(f1, f2) == 0.0) {
      t = f1 == 0.0 ? t1 : t2;
      return 0.0;
    }
  }
  const double fa = pointBoxDistance(a, box), fb = pointBoxDistance(b, box);
  const double best = std::min({f1, f2, fa, fb});
  t = best == f1 ? t1 : best == f2 ? t2 : best == fa ? 0.0 : 1.0;
  return best;
}

void bindCapsules(const ChainModel& model, std::vector<Capsule>& capsules, const std::string& source) {
  for (std::size_t i = 0; i < capsules.size(); ++i) {
    capsules[i].link_index = model.linkIndex(capsules[i].link);
    if (capsules[i].link_index < 0)
      throw std::invalid_argument(source + ": collision.capsules[" + std::to_string(i) + "].link: '" +
                                  capsules[i].link + "' is not a link of the chain " +
                                  model.base_link + " -> " + model.tip_link);
  }
}

int firstCollision(const ChainModel& model, const ChainData& data, const CollisionModel& cm) {
  for (std::size_t i = 0; i < cm.capsules.size(); ++i) {
    const Capsule& c = cm.capsules[i];
    const Eigen::Isometry3d X_W_L = cm.X_W_B * linkPose(model, data, c.link_index);
    const Eigen::Vector3d a = X_W_L * c.from_L, b = X_W_L * c.to_L;
    const double reach = capsuleReach(c, cm);  // collision when segment distance < reach
    // quick accept: the whole capsule is above the table top or clear of it sideways
    if (std::min(a.z(), b.z()) - cm.table.max_W.z() >= reach) continue;
    if (std::min(a.x(), b.x()) - cm.table.max_W.x() >= reach || cm.table.min_W.x() - std::max(a.x(), b.x()) >= reach) continue;
    if (std::min(a.y(), b.y()) - cm.table.max_W.y() >= reach || cm.table.min_W.y() - std::max(a.y(), b.y()) >= reach) continue;
    if (segmentBoxDistance(a, b, cm.table) < reach) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace pushgrasp::kinematics
