#include "pushgrasp/kinematics/collision.hpp"

#include "pushgrasp/kinematics/ik.hpp"

#include <tinyxml.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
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

Eigen::Vector3d shapeSupport(const LinkShape& s, const Eigen::Isometry3d& X_F_S, const Eigen::Vector3d& d) {
  const Eigen::Vector3d d_S = X_F_S.linear().transpose() * d;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  const double n = d_S.norm();
  switch (s.kind) {
    case ShapeKind::Box:
    case ShapeKind::Mesh: {
      double best = -1e300;
      for (const auto& v : s.vertices_S)
        if (const double t = v.dot(d_S); t > best) {
          best = t;
          p = v;
        }
      break;
    }
    case ShapeKind::Cylinder: {
      const Eigen::Vector2d perp(d_S.x(), d_S.y());
      if (perp.norm() > 1e-15) p.head<2>() = s.size.x() * perp / perp.norm();
      p.z() = (d_S.z() >= 0 ? 0.5 : -0.5) * s.size.y();
      break;
    }
    case ShapeKind::Sphere:
      if (n > 0) p = s.size.x() * d_S / n;
      break;
    case ShapeKind::Capsule:
      p.z() = (d_S.z() >= 0 ? 0.5 : -0.5) * s.size.y();
      if (n > 0) p += s.size.x() * d_S / n;
      break;
  }
  return X_F_S * p;
}

namespace {

using Support = std::function<Eigen::Vector3d(const Eigen::Vector3d&)>;

Eigen::Vector3d boxSupport(const Box& b, const Eigen::Vector3d& d) {
  return {d.x() >= 0 ? b.max_W.x() : b.min_W.x(), d.y() >= 0 ? b.max_W.y() : b.min_W.y(),
          d.z() >= 0 ? b.max_W.z() : b.min_W.z()};
}

Eigen::Vector3d tripleCross(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return a.cross(b).cross(a); }

// GJK simplex step: pts[n-1] is the newest point; reduces the simplex towards the origin and sets
// the next search direction; true when the simplex encloses (or touches) the origin
bool simplexStep(Eigen::Vector3d* pts, int& n, Eigen::Vector3d& d) {
  const Eigen::Vector3d A = pts[n - 1], AO = -A;
  auto line = [&](const Eigen::Vector3d B) {
    const Eigen::Vector3d AB = B - A;
    if (AB.dot(AO) > 0) {
      pts[0] = B;
      pts[1] = A;
      n = 2;
      d = tripleCross(AB, AO);
      if (d.squaredNorm() < 1e-30) return true;  // the origin on the segment
    } else {
      pts[0] = A;
      n = 1;
      d = AO;
    }
    return false;
  };
  auto triangle = [&](const Eigen::Vector3d B, const Eigen::Vector3d C) {
    const Eigen::Vector3d AB = B - A, AC = C - A, ABC = AB.cross(AC);
    if (ABC.cross(AC).dot(AO) > 0) {
      if (AC.dot(AO) > 0) {
        pts[0] = C;
        pts[1] = A;
        n = 2;
        d = tripleCross(AC, AO);
        return d.squaredNorm() < 1e-30;
      }
      return line(B);
    }
    if (AB.cross(ABC).dot(AO) > 0) return line(B);
    const double side = ABC.dot(AO);
    if (side > 0) {
      pts[0] = C;
      pts[1] = B;
      pts[2] = A;
      d = ABC;
    } else if (side < 0) {
      pts[0] = B;
      pts[1] = C;
      pts[2] = A;
      d = -ABC;
    } else {
      return true;  // the origin in the triangle
    }
    n = 3;
    return false;
  };
  switch (n) {
    case 2: return line(pts[0]);
    case 3: return triangle(pts[1], pts[0]);
    case 4: {
      const Eigen::Vector3d B = pts[2], C = pts[1], D = pts[0];
      // each face through A with its normal pointing away from the fourth point
      const Eigen::Vector3d faces[3][2] = {{B, C}, {C, D}, {D, B}};
      const Eigen::Vector3d opposite[3] = {D, B, C};
      for (int f = 0; f < 3; ++f) {
        Eigen::Vector3d nrm = (faces[f][0] - A).cross(faces[f][1] - A);
        if (nrm.dot(opposite[f] - A) > 0) nrm = -nrm;
        if (nrm.dot(AO) > 0) {
          pts[0] = faces[f][1];
          pts[1] = faces[f][0];
          pts[2] = A;
          n = 3;
          return triangle(faces[f][0], faces[f][1]);
        }
      }
      return true;
    }
    default: return false;
  }
}

template <class SA, class SB>
bool gjk(const SA& sa, const SB& sb) {
  auto S = [&](const Eigen::Vector3d& d) -> Eigen::Vector3d { return sa(d) - sb(-d); };
  Eigen::Vector3d pts[4];
  int n = 1;
  pts[0] = S(Eigen::Vector3d::UnitX());
  Eigen::Vector3d d = -pts[0];
  for (int it = 0; it < 64; ++it) {
    const double dn = d.norm();
    if (dn < 1e-15) return true;
    const Eigen::Vector3d a = S(d);
    if (a.dot(d) < 1e-12 * dn) return false;  // no support point past the origin: apart
    pts[n++] = a;
    if (simplexStep(pts, n, d)) return true;
  }
  return true;  // not converged: take it as touching (conservative)
}

Box tableFor(const LinkShape& s, const CollisionModel& cm) {
  Box b = cm.table;
  if (s.gripper) {
    b.max_W.z() -= cm.contact_tolerance_m;
  } else {
    b.min_W.array() -= cm.clearance_m;
    b.max_W.array() += cm.clearance_m;
  }
  return b;
}

bool capsuleExact(const LinkShape& s) { return s.kind == ShapeKind::Capsule || s.kind == ShapeKind::Sphere; }

}  // namespace

std::string pairReasonName(PairReason r) {
  switch (r) {
    case PairReason::Adjacent: return "adjacent";
    case PairReason::Default: return "default";
    case PairReason::Never: return "never";
    case PairReason::Always: return "always";
    case PairReason::Srdf: return "srdf";
    case PairReason::Checked: return "checked";
  }
  return "unknown";
}

std::vector<const LinkShape*> CollisionModel::shapesOf(int link) const {
  std::vector<const LinkShape*> out;
  for (const auto& s : shapes)
    if (s.link_index == link) out.push_back(&s);
  return out;
}

double segmentSegmentDistance(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1, const Eigen::Vector3d& p2,
                              const Eigen::Vector3d& q2) {
  // closest points of two segments (clamped parameters of the two infinite lines)
  const Eigen::Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0, t = 0;
  if (a <= 1e-18 && e <= 1e-18) return r.norm();
  if (a <= 1e-18) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= 1e-18) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), den = a * e - b * b;
      s = den > 1e-18 ? std::clamp((b * f - c * e) / den, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p1 + s * d1) - (p2 + t * d2)).norm();
}

bool convexIntersect(const Support& support_a, const Support& support_b) { return gjk(support_a, support_b); }

void buildBroadPhase(CollisionModel& cm, int pieces) {
  cm.capsules.clear();
  cm.shape_capsules.clear();
  cm.shape_sphere_L.clear();
  for (std::size_t i = 0; i < cm.shapes.size(); ++i) {
    const LinkShape& s = cm.shapes[i];
    const int first = static_cast<int>(cm.capsules.size());
    for (const CapsuleFit& f : enclosingCapsules(s, pieces)) {
      Capsule c;
      c.link = s.link;
      c.link_index = s.link_index;
      c.from_L = f.from;
      c.to_L = f.to;
      c.radius_m = f.radius_m;
      c.gripper = s.gripper;
      c.shape = static_cast<int>(i);
      cm.capsules.push_back(c);
    }
    const int last = static_cast<int>(cm.capsules.size());
    cm.shape_capsules.emplace_back(first, last);
    // bounding sphere of the shape's capsules: centre of their end points' box
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
    for (int k = first; k < last; ++k) {
      lo = lo.cwiseMin(cm.capsules[k].from_L).cwiseMin(cm.capsules[k].to_L);
      hi = hi.cwiseMax(cm.capsules[k].from_L).cwiseMax(cm.capsules[k].to_L);
    }
    const Eigen::Vector3d centre = first < last ? Eigen::Vector3d(0.5 * (lo + hi)) : Eigen::Vector3d::Zero();
    double r = 0;
    for (int k = first; k < last; ++k)
      r = std::max({r, (cm.capsules[k].from_L - centre).norm() + cm.capsules[k].radius_m,
                    (cm.capsules[k].to_L - centre).norm() + cm.capsules[k].radius_m});
    cm.shape_sphere_L.emplace_back(centre.x(), centre.y(), centre.z(), r);
  }
}

void keepShapes(CollisionModel& cm, const std::vector<bool>& keep) {
  if (keep.size() != cm.shapes.size())
    throw std::invalid_argument("keepShapes: " + std::to_string(keep.size()) + " flags for " +
                                std::to_string(cm.shapes.size()) + " shapes");
  std::vector<int> renumber(cm.shapes.size(), -1);
  std::vector<LinkShape> shapes;
  std::vector<Capsule> capsules;
  std::vector<std::pair<int, int>> ranges;
  std::vector<Eigen::Vector4d> spheres;
  const bool have_ranges = cm.shape_capsules.size() == cm.shapes.size();
  for (std::size_t i = 0; i < cm.shapes.size(); ++i) {
    if (!keep[i]) continue;
    renumber[i] = static_cast<int>(shapes.size());
    shapes.push_back(cm.shapes[i]);
    if (i < cm.shape_sphere_L.size()) spheres.push_back(cm.shape_sphere_L[i]);
    const int first = static_cast<int>(capsules.size());
    if (have_ranges)
      for (int k = cm.shape_capsules[i].first; k < cm.shape_capsules[i].second; ++k) {
        Capsule c = cm.capsules[static_cast<std::size_t>(k)];
        c.shape = renumber[i];
        capsules.push_back(c);
      }
    ranges.emplace_back(first, static_cast<int>(capsules.size()));
  }
  for (const Capsule& c : cm.capsules)
    if (c.shape < 0) capsules.push_back(c);  // no shape of their own: kept as they are
  std::vector<std::pair<int, int>> pairs;
  for (const auto& [a, b] : cm.checked_shape_pairs)
    if (renumber[static_cast<std::size_t>(a)] >= 0 && renumber[static_cast<std::size_t>(b)] >= 0)
      pairs.emplace_back(renumber[static_cast<std::size_t>(a)], renumber[static_cast<std::size_t>(b)]);
  cm.shapes = std::move(shapes);
  cm.capsules = std::move(capsules);
  cm.shape_capsules = std::move(ranges);
  cm.shape_sphere_L = std::move(spheres);
  cm.checked_shape_pairs = std::move(pairs);
}

bool shapeHitsTable(const ChainModel& model, const ChainData& data, const CollisionModel& cm, int shape) {
  const LinkShape& s = cm.shapes[static_cast<std::size_t>(shape)];
  const Eigen::Isometry3d X_W_S = cm.X_W_B * linkPose(model, data, s.link_index) * s.X_L_S;
  const Box b = tableFor(s, cm);
  return gjk([&](const Eigen::Vector3d& d) { return shapeSupport(s, X_W_S, d); },
             [&](const Eigen::Vector3d& d) { return boxSupport(b, d); });
}

bool shapesIntersect(const ChainModel& model, const ChainData& data, const CollisionModel& cm, int a, int b) {
  const LinkShape& sa = cm.shapes[static_cast<std::size_t>(a)];
  const LinkShape& sb = cm.shapes[static_cast<std::size_t>(b)];
  const Eigen::Isometry3d X_B_La = linkPose(model, data, sa.link_index), X_B_Lb = linkPose(model, data, sb.link_index);
  // broad phase: bounding spheres, then the capsules
  const Eigen::Vector4d ba = cm.shape_sphere_L[static_cast<std::size_t>(a)], bb = cm.shape_sphere_L[static_cast<std::size_t>(b)];
  if ((X_B_La * ba.head<3>() - X_B_Lb * bb.head<3>()).norm() >= ba[3] + bb[3]) return false;
  bool near = false;
  const auto [a0, a1] = cm.shape_capsules[static_cast<std::size_t>(a)];
  const auto [b0, b1] = cm.shape_capsules[static_cast<std::size_t>(b)];
  for (int i = a0; i < a1 && !near; ++i)
    for (int j = b0; j < b1 && !near; ++j) {
      const Capsule& ca = cm.capsules[static_cast<std::size_t>(i)];
      const Capsule& cb = cm.capsules[static_cast<std::size_t>(j)];
      near = segmentSegmentDistance(X_B_La * ca.from_L, X_B_La * ca.to_L, X_B_Lb * cb.from_L, X_B_Lb * cb.to_L) <
             ca.radius_m + cb.radius_m;
    }
  if (!near) return false;
  if (capsuleExact(sa) && capsuleExact(sb)) return true;
  const Eigen::Isometry3d X_B_Sa = X_B_La * sa.X_L_S, X_B_Sb = X_B_Lb * sb.X_L_S;
  return gjk([&](const Eigen::Vector3d& d) { return shapeSupport(sa, X_B_Sa, d); },
             [&](const Eigen::Vector3d& d) { return shapeSupport(sb, X_B_Sb, d); });
}

int firstTableCollision(const ChainModel& model, const ChainData& data, const CollisionModel& cm) {
  int tested = -1;  // the shape whose exact test ran last (and found it clear)
  for (std::size_t i = 0; i < cm.capsules.size(); ++i) {
    const Capsule& c = cm.capsules[i];
    if (c.shape >= 0 && c.shape == tested) continue;
    const Eigen::Isometry3d X_W_L = cm.X_W_B * linkPose(model, data, c.link_index);
    const Eigen::Vector3d a = X_W_L * c.from_L, b = X_W_L * c.to_L;
    const double reach = capsuleReach(c, cm);  // collision when segment distance < reach
    // quick accept: the whole capsule is above the table top or clear of it sideways
    if (std::min(a.z(), b.z()) - cm.table.max_W.z() >= reach) continue;
    if (std::min(a.x(), b.x()) - cm.table.max_W.x() >= reach || cm.table.min_W.x() - std::max(a.x(), b.x()) >= reach) continue;
    if (std::min(a.y(), b.y()) - cm.table.max_W.y() >= reach || cm.table.min_W.y() - std::max(a.y(), b.y()) >= reach) continue;
    if (segmentBoxDistance(a, b, cm.table) >= reach) continue;
    // the enclosing capsule touches: the shape itself decides
    if (c.shape < 0 || capsuleExact(cm.shapes[static_cast<std::size_t>(c.shape)])) return static_cast<int>(i);
    if (shapeHitsTable(model, data, cm, c.shape)) return static_cast<int>(i);
    tested = c.shape;
  }
  return -1;
}

int firstBoxCollision(const ChainModel& model, const ChainData& data, const CollisionModel& cm,
                      const Eigen::Isometry3d& X_W_O, const Eigen::Vector3d& half_O) {
  Box box;
  box.min_W = -half_O;
  box.max_W = half_O;
  const Eigen::Isometry3d X_O_B = X_W_O.inverse() * cm.X_W_B;
  for (std::size_t s = 0; s < cm.shapes.size(); ++s) {
    const LinkShape& sh = cm.shapes[s];
    const Eigen::Isometry3d X_O_L = X_O_B * linkPose(model, data, sh.link_index);
    const auto [first, last] = cm.shape_capsules[s];
    bool near = false;
    for (int k = first; k < last && !near; ++k) {
      const Capsule& c = cm.capsules[static_cast<std::size_t>(k)];
      near = segmentBoxDistance(X_O_L * c.from_L, X_O_L * c.to_L, box) < c.radius_m;
    }
    if (!near) continue;
    if (capsuleExact(sh)) return static_cast<int>(s);
    const Eigen::Isometry3d X_O_S = X_O_L * sh.X_L_S;
    if (gjk([&](const Eigen::Vector3d& d) { return shapeSupport(sh, X_O_S, d); },
            [&](const Eigen::Vector3d& d) { return boxSupport(box, d); }))
      return static_cast<int>(s);
  }
  // capsules added without a shape (a gripper's pads): exact as they are
  for (std::size_t k = 0; k < cm.capsules.size(); ++k) {
    const Capsule& c = cm.capsules[k];
    if (c.shape >= 0) continue;
    const Eigen::Isometry3d X_O_L = X_O_B * linkPose(model, data, c.link_index);
    if (segmentBoxDistance(X_O_L * c.from_L, X_O_L * c.to_L, box) < c.radius_m) return static_cast<int>(cm.shapes.size() + k);
  }
  return -1;
}

int firstSelfCollision(const ChainModel& model, const ChainData& data, const CollisionModel& cm) {
  if (!cm.self_collision) return -1;
  for (const auto& [a, b] : cm.checked_shape_pairs)
    if (shapesIntersect(model, data, cm, a, b)) {
      const int la = cm.shapes[static_cast<std::size_t>(a)].link_index, lb = cm.shapes[static_cast<std::size_t>(b)].link_index;
      for (std::size_t p = 0; p < cm.pairs.size(); ++p)
        if ((cm.pairs[p].a == la && cm.pairs[p].b == lb) || (cm.pairs[p].a == lb && cm.pairs[p].b == la))
          return static_cast<int>(p);
      return 0;
    }
  return -1;
}

int firstCollision(const ChainModel& model, const ChainData& data, const CollisionModel& cm) {
  return firstTableCollision(model, data, cm);
}

bool inCollision(const ChainModel& model, const ChainData& data, const CollisionModel& cm) {
  return firstTableCollision(model, data, cm) >= 0 || firstSelfCollision(model, data, cm) >= 0;
}

void computeSelfCollisionPairs(const ChainModel& model, CollisionModel& cm, int samples, std::uint64_t seed,
                               const std::vector<std::pair<std::string, std::string>>& srdf_disabled) {
  cm.pairs.clear();
  cm.checked_shape_pairs.clear();
  cm.self_samples = samples;
  const int nl = static_cast<int>(model.links.size());
  std::vector<char> has(static_cast<std::size_t>(nl), 0);
  for (const auto& s : cm.shapes) has[static_cast<std::size_t>(s.link_index)] = 1;
  // bodies: links rigidly attached to the same moving joint (-1: the base)
  std::vector<char> body_has(static_cast<std::size_t>(model.dof() + 1), 0);
  for (int l = 0; l < nl; ++l)
    if (has[static_cast<std::size_t>(l)]) body_has[static_cast<std::size_t>(model.links[static_cast<std::size_t>(l)].joint + 1)] = 1;
  auto adjacent = [&](int la, int lb) {
    int ja = model.links[static_cast<std::size_t>(la)].joint, jb = model.links[static_cast<std::size_t>(lb)].joint;
    if (ja > jb) std::swap(ja, jb);
    for (int j = ja + 1; j < jb; ++j)
      if (body_has[static_cast<std::size_t>(j + 1)]) return false;  // a body with geometry in between
    return true;
  };
  for (int a = 0; a < nl; ++a)
    for (int b = a + 1; b < nl; ++b) {
      if (!has[static_cast<std::size_t>(a)] || !has[static_cast<std::size_t>(b)]) continue;
      LinkPair p{a, b, adjacent(a, b) ? PairReason::Adjacent : PairReason::Checked, 0};
      for (const auto& [n1, n2] : srdf_disabled)
        if (p.reason == PairReason::Checked &&
            ((n1 == model.links[static_cast<std::size_t>(a)].name && n2 == model.links[static_cast<std::size_t>(b)].name) ||
             (n2 == model.links[static_cast<std::size_t>(a)].name && n1 == model.links[static_cast<std::size_t>(b)].name)))
          p.reason = PairReason::Srdf;
      cm.pairs.push_back(p);
    }
  // the sample: how often each remaining pair touches
  std::vector<std::vector<std::pair<int, int>>> shape_pairs(cm.pairs.size());
  for (std::size_t p = 0; p < cm.pairs.size(); ++p)
    for (std::size_t i = 0; i < cm.shapes.size(); ++i)
      for (std::size_t j = 0; j < cm.shapes.size(); ++j)
        if (cm.shapes[i].link_index == cm.pairs[p].a && cm.shapes[j].link_index == cm.pairs[p].b)
          shape_pairs[p].emplace_back(static_cast<int>(i), static_cast<int>(j));
  ChainData data(model);
  // the default posture: links touching there are meant to (MoveIt's "default" reason)
  forwardKinematics(model, data, Eigen::VectorXd::Zero(model.dof()).cwiseMax(model.lowerLimits()).cwiseMin(model.upperLimits()));
  for (std::size_t p = 0; p < cm.pairs.size(); ++p)
    if (cm.pairs[p].reason == PairReason::Checked)
      for (const auto& [i, j] : shape_pairs[p])
        if (shapesIntersect(model, data, cm, i, j)) {
          cm.pairs[p].reason = PairReason::Default;
          break;
        }
  std::mt19937_64 rng(seed);
  for (int n = 0; n < samples; ++n) {
    forwardKinematics(model, data, randomConfiguration(model, rng));
    for (std::size_t p = 0; p < cm.pairs.size(); ++p) {
      if (cm.pairs[p].reason != PairReason::Checked) continue;
      for (const auto& [i, j] : shape_pairs[p])
        if (shapesIntersect(model, data, cm, i, j)) {
          ++cm.pairs[p].sample_hits;
          break;
        }
    }
  }
  // MoveIt's setup assistant: never in the sample, or in at least 95 % of it
  for (std::size_t p = 0; p < cm.pairs.size(); ++p) {
    LinkPair& lp = cm.pairs[p];
    if (lp.reason != PairReason::Checked || samples <= 0) continue;
    if (lp.sample_hits == 0) lp.reason = PairReason::Never;
    else if (lp.sample_hits >= 0.95 * samples) lp.reason = PairReason::Always;
    else cm.checked_shape_pairs.insert(cm.checked_shape_pairs.end(), shape_pairs[p].begin(), shape_pairs[p].end());
  }
}

std::vector<std::pair<std::string, std::string>> readSrdfDisabledPairs(const std::filesystem::path& srdf) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(srdf, ec)) throw std::invalid_argument("SRDF " + srdf.string() + ": no such file");
  TiXmlDocument doc;
  if (!doc.LoadFile(srdf.string().c_str()))
    throw std::invalid_argument("SRDF " + srdf.string() + ": not XML (" + doc.ErrorDesc() + ")");
  const TiXmlElement* root = doc.RootElement();
  if (!root || std::string(root->Value()) != "robot")
    throw std::invalid_argument("SRDF " + srdf.string() + ": expected a <robot> root element");
  std::vector<std::pair<std::string, std::string>> out;
  for (const TiXmlElement* e = root->FirstChildElement("disable_collisions"); e; e = e->NextSiblingElement("disable_collisions")) {
    const char* l1 = e->Attribute("link1");
    const char* l2 = e->Attribute("link2");
    if (!l1 || !l2) throw std::invalid_argument("SRDF " + srdf.string() + ": a disable_collisions without link1/link2");
    out.emplace_back(l1, l2);
  }
  return out;
}

}  // namespace pushgrasp::kinematics
