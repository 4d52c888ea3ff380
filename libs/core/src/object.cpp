// Object classes and parts (table I, section II-B1/2), resting height and footprint.

#include "pushgrasp/core/object.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace pushgrasp::core {

namespace {

constexpr std::array<const char*, kNumObjectClasses> kClassNames = {
    "SSS", "SSM", "SSL", "SMM", "SML", "MMM", "SLL", "MML", "MLL", "LLL"};

// boundary tolerance: a side within 1 nm of D or 2D counts as equal to it (6.0 cm given as
// 6 * 0.01 m is 0.060000000000000005 in floating point)
constexpr double kBoundaryTol = 1e-9;

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

double sideAlong(const ObjectDims& d, const Eigen::Vector3d& axis) {
  return std::abs(axis.x()) * d.x + std::abs(axis.y()) * d.y + std::abs(axis.z()) * d.z;
}

}  // namespace

std::string className(ObjectClass c) {
  const int i = static_cast<int>(c);
  if (i < 0 || i >= kNumObjectClasses) {
    throw std::invalid_argument("className: invalid object class " + std::to_string(i));
  }
  return kClassNames[i];
}

ObjectClass classFromName(std::string_view name) {
  for (int i = 0; i < kNumObjectClasses; ++i) {
    if (name == kClassNames[i]) return static_cast<ObjectClass>(i);
  }
  throw std::invalid_argument("unknown object class '" + std::string(name) +
                              "' (expected one of SSS SSM SSL SMM SML MMM SLL MML MLL LLL)");
}

ObjectDims canonicalDims(double a, double b, double c) {
  std::array<double, 3> s = {a, b, c};
  for (double v : s) {
    if (!std::isfinite(v) || v <= 0) {
      throw std::invalid_argument("object dimensions must be finite and positive, got " + num(a) +
                                  " x " + num(b) + " x " + num(c) + " m");
    }
  }
  std::sort(s.begin(), s.end());
  return {s[0], s[1], s[2]};
}

int splitCount(double d, double D) {
  if (d <= D + kBoundaryTol) return 1;
  if (d <= 2 * D + kBoundaryTol) return 2;
  return 3;
}

ObjectClass classify(const ObjectDims& dims, double D) {
  const ObjectDims c = canonicalDims(dims.x, dims.y, dims.z);
  const int sx = splitCount(c.x, D), sy = splitCount(c.y, D), sz = splitCount(c.z, D);
  // sorted dims give non-decreasing counts: exactly the ten rows of table I
  const int key = 100 * sx + 10 * sy + sz;
  switch (key) {
    case 111: return ObjectClass::SSS;
    case 112: return ObjectClass::SSM;
    case 113: return ObjectClass::SSL;
    case 122: return ObjectClass::SMM;
    case 123: return ObjectClass::SML;
    case 222: return ObjectClass::MMM;
    case 133: return ObjectClass::SLL;
    case 223: return ObjectClass::MML;
    case 233: return ObjectClass::MLL;
    case 333: return ObjectClass::LLL;
    default: break;
  }
  throw std::logic_error("classify: unexpected split counts " + std::to_string(key));
}

std::vector<Part> objectParts(const ObjectDims& dims, double D) {
  if (!(dims.x > 0 && dims.y > 0 && dims.z > 0) || !std::isfinite(dims.x + dims.y + dims.z)) {
    throw std::invalid_argument("objectParts: dimensions must be finite and positive, got " +
                                num(dims.x) + " x " + num(dims.y) + " x " + num(dims.z) + " m");
  }
  std::vector<Part> parts;
  parts.reserve(54);
  for (int f = 0; f < 6; ++f) {
    const Axis facet = static_cast<Axis>(f);
    const Eigen::Vector3d n = axisVector(facet);
    // side facets: up = +Z; top and bottom: up = +X; right = (-n) x up (seen from outside)
    const Eigen::Vector3d up =
        (facet == Axis::ZPos || facet == Axis::ZNeg) ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d right = (-n).cross(up);
    const double h = sideAlong(dims, up), w = sideAlong(dims, right);
    const double depth = sideAlong(dims, n);
    const int rows = splitCount(h, D), cols = splitCount(w, D);
    const double ph = h / rows, pw = w / cols;
    // rows top to bottom, columns left to right
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) {
        Part p;
        p.index = static_cast<int>(parts.size());
        p.facet = facet;
        p.row = r;
        p.col = c;
        p.normal = n;
        p.up = up;
        p.right = right;
        p.width = pw;
        p.height = ph;
        p.center = n * (depth / 2) + up * (h / 2 - (r + 0.5) * ph) + right * (-w / 2 + (c + 0.5) * pw);
        parts.push_back(p);
      }
    }
  }
  return parts;
}

double restingHeight(const ObjectDims& dims, int ori) {
  return sideAlong(dims, axisVector(upAxis(ori))) / 2;
}

std::vector<Eigen::Vector2d> footprint(const ObjectDims& dims, int ori, double x, double y) {
  // the two object axes that lie flat on the table, as world half-extent vectors
  const Eigen::Matrix3d& R = orientationRotation(ori);
  const int up = static_cast<int>(upAxis(ori)) % 3;
  const Eigen::Vector3d half = dims.vec() / 2;
  std::array<Eigen::Vector2d, 2> e;
  int k = 0;
  for (int i = 0; i < 3; ++i) {
    if (i == up) continue;
    e[k++] = (R.col(i) * half[i]).head<2>();
  }
  Eigen::Vector2d u = e[0], v = e[1];
  if (u.x() * v.y() - u.y() * v.x() < 0) v = -v;  // counter-clockwise seen from above
  const Eigen::Vector2d c(x, y);
  return {c + u + v, c - u + v, c - u - v, c + u - v};
}

}  // namespace pushgrasp::core
