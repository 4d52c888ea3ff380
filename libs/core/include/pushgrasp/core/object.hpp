#pragma once
// Object classes and parts (table I, section II-B1/2) and the resting pose of a box.

#include "pushgrasp/core/orientation.hpp"

#include <Eigen/Core>

#include <string>
#include <string_view>
#include <vector>

namespace pushgrasp::core {

inline constexpr double kDefaultD = 0.03;  // m, the discretization constant D

enum class ObjectClass { SSS = 0, SSM, SSL, SMM, SML, MMM, SLL, MML, MLL, LLL };
inline constexpr int kNumObjectClasses = 10;

/// "SSS" ... "LLL".
std::string className(ObjectClass c);
/// Parses "SSL" etc. (case-sensitive). Throws std::invalid_argument naming the value.
ObjectClass classFromName(std::string_view name);

/// Bounding-box dimensions in the object frame, metres: x <= y <= z (smallest -> X, largest -> Z).
struct ObjectDims {
  double x = 0, y = 0, z = 0;
  Eigen::Vector3d vec() const { return {x, y, z}; }
};

/// Sorts any three box sides so that the smallest is X and the largest Z. Throws
/// std::invalid_argument for a non-finite or non-positive side.
ObjectDims canonicalDims(double a, double b, double c);

/// How many parts a side of length d splits into: 1 (d <= D), 2 (d <= 2D) or 3. The
/// comparisons allow 1 nm of roundoff (6 * 0.01 m counts as 2D for D = 0.03 m).
int splitCount(double d, double D = kDefaultD);

/// Table I: class from canonical dims.
ObjectClass classify(const ObjectDims& dims, double D = kDefaultD);

/// A part of a facet (section II-B2).
struct Part {
  int index = 0;                  // global part index, facets in order X+,Y+,Z+,X-,Y-,Z-
  Axis facet = Axis::XPos;        // facet (outward normal) the part lies on
  int row = 0, col = 0;           // in the facet: reading order seen from outside
  Eigen::Vector3d center;         // m, object frame (Ob1), on the facet
  Eigen::Vector3d normal;         // outward unit normal, object frame
  Eigen::Vector3d up, right;      // the facet's "up" and "right" seen from outside, object frame
  double width = 0, height = 0;   // m, extent along right and up
};

/// All parts of a box. Side facets use up = object +Z, Z+ and Z- use up = object +X;
/// right = (-normal) x up. Rows run top to bottom, columns left to right.
std::vector<Part> objectParts(const ObjectDims& dims, double D = kDefaultD);

/// Height of the box centre above the table when resting in orientation `ori`, m.
double restingHeight(const ObjectDims& dims, int ori);

/// Planar footprint half extents (x, y in W) of the box in orientation `ori` are not axis
/// aligned in general; this returns the four footprint corners in W for centre (x, y),
/// counter-clockwise seen from above (a rectangle turned by the orientation's yaw).
std::vector<Eigen::Vector2d> footprint(const ObjectDims& dims, int ori, double x, double y);

}  // namespace pushgrasp::core
