#pragma once
// Arm-versus-table and arm-versus-arm collision (section V-B: "the table ... is used as a
// collision object"). The arm's geometry is the URDF's (kinematics/geometry.hpp) plus optional
// config `extra` capsules for what the URDF lacks; the table top is an axis-aligned box in the
// world frame W. Each shape is enclosed by fitted capsules (the broad phase: a shape whose
// capsules are clear is clear); a shape whose capsules touch is tested exactly (GJK on its
// support function: a mesh's or box's vertices, i.e. its convex hull; a cylinder; a capsule).
// Gripper shapes may press into the table top by a contact tolerance (a push or grasp happens
// at the table top).

#include "pushgrasp/kinematics/chain.hpp"
#include "pushgrasp/kinematics/geometry.hpp"

#include <Eigen/Geometry>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace pushgrasp::kinematics {

/// A capsule in a link frame: an `extra` shape of config, or one of the capsules fitted around a
/// URDF shape (the broad phase of that shape).
struct Capsule {
  std::string link;          // chain link the capsule is attached to
  int link_index = -1;       // index into ChainModel::links
  Eigen::Vector3d from_L = Eigen::Vector3d::Zero(), to_L = Eigen::Vector3d::Zero();  // m, link frame
  double radius_m = 0.02;
  bool gripper = false;      // part of the hand: may touch the table within contact_tolerance_m
  int shape = -1;            // index into CollisionModel::shapes of the shape it encloses (or is)
};

/// Axis-aligned box in W (the table top slab: x, y over the table, z from -thickness to 0).
struct Box {
  Eigen::Vector3d min_W = Eigen::Vector3d::Zero(), max_W = Eigen::Vector3d::Zero();
};

/// Why a pair of links is not checked against each other (MoveIt setup assistant's reasons).
enum class PairReason { Adjacent, Default, Never, Always, Srdf, Checked };
/// "adjacent", "default", "never", "always", "srdf", "checked"
std::string pairReasonName(PairReason r);

/// A pair of chain links (indices into ChainModel::links, first < second) with geometry.
struct LinkPair {
  int a = -1, b = -1;
  PairReason reason = PairReason::Checked;
  int sample_hits = 0;  // postures of the sample in which they touched
};

struct CollisionModel {
  std::vector<LinkShape> shapes;   // every shape, URDF and extra; a plain list per link for other engines
  std::vector<Capsule> capsules;   // the broad phase: capsules enclosing each shape (exact for capsules)
  Box table;
  Eigen::Isometry3d X_W_B = Eigen::Isometry3d::Identity();  // chain base in W
  double contact_tolerance_m = 0.01;  // allowed gripper penetration into the table
  double clearance_m = 0.0;           // required arm distance from the table
  bool self_collision = true;         // check the pairs below
  std::vector<LinkPair> pairs;        // every link pair with geometry on both links, with its verdict
  int self_samples = 0;               // postures the default pairs were computed from
  std::vector<std::pair<int, int>> checked_shape_pairs;  // shape index pairs of the Checked link pairs
  std::vector<std::pair<int, int>> shape_capsules;       // per shape: [first, last) into capsules
  std::vector<Eigen::Vector4d> shape_sphere_L;           // per shape: bounding sphere (centre, radius) in its link

  /// Shapes of chain link `link` (index into ChainModel::links), in URDF order, extras last.
  std::vector<const LinkShape*> shapesOf(int link) const;
};

/// Distance from segment [a, b] to a box (0 when they intersect), m.
double segmentBoxDistance(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Box& box);
/// As segmentBoxDistance, also giving the segment parameter t in [0, 1] of a closest point
/// a + t (b - a) (one of them when the segment runs inside the box).
double segmentBoxDistance(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Box& box, double& t);
/// Distance between segments [a0, a1] and [b0, b1], m.
double segmentSegmentDistance(const Eigen::Vector3d& a0, const Eigen::Vector3d& a1, const Eigen::Vector3d& b0,
                              const Eigen::Vector3d& b1);
/// Reach of a capsule against the table: it collides when its segment is nearer than this, m
/// (radius + clearance, or radius - contact tolerance for gripper capsules).
double capsuleReach(const Capsule& c, const CollisionModel& cm);

/// Support point of shape `s` posed by X_F_S (F: any frame) along d (in F): the point of its
/// convex hull farthest along d (a mesh's or box's vertices, a cylinder, sphere or capsule).
Eigen::Vector3d shapeSupport(const LinkShape& s, const Eigen::Isometry3d& X_F_S, const Eigen::Vector3d& d);

/// Whether two convex sets given by support functions (point of the set farthest along d)
/// intersect (GJK; touching counts as apart).
bool convexIntersect(const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& support_a,
                     const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& support_b);

/// Attaches capsules to chain links (sets link_index). Throws std::invalid_argument naming a
/// capsule whose link is not in the chain.
void bindCapsules(const ChainModel& model, std::vector<Capsule>& capsules, const std::string& source);

/// Fills cm.capsules with `pieces` fitted capsules per non-capsule shape (kinematics::fitCapsules)
/// and each capsule shape itself.
void buildBroadPhase(CollisionModel& cm, int pieces);

/// Keeps only the shapes i with keep[i] (keep has one entry per shape): their capsules, bounding
/// spheres and checked shape pairs follow, renumbered; capsules without a shape (a gripper's
/// pads) stay. For a world that builds fewer solids than the model holds (pads in place of
/// fingers), so that the checks test what that world has. Throws std::invalid_argument when
/// keep's size is not the number of shapes.
void keepShapes(CollisionModel& cm, const std::vector<bool>& keep);

/// Shape `shape` posed at the last forwardKinematics call touches the table (beyond the contact
/// tolerance for gripper shapes, within clearance_m for the others), exactly.
bool shapeHitsTable(const ChainModel& model, const ChainData& data, const CollisionModel& cm, int shape);
/// Shapes `a` and `b` intersect at the last forwardKinematics call, exactly.
bool shapesIntersect(const ChainModel& model, const ChainData& data, const CollisionModel& cm, int a, int b);

/// First capsule whose shape collides with the table at the configuration of the last
/// forwardKinematics(model, data, q) call, or -1 when no shape does.
int firstTableCollision(const ChainModel& model, const ChainData& data, const CollisionModel& cm);
/// First shape (index into cm.shapes) touching the box of half extents `half_O` centred at X_W_O
/// (an object on the table), exactly, at the last forwardKinematics call; -1 when none.
int firstBoxCollision(const ChainModel& model, const ChainData& data, const CollisionModel& cm,
                      const Eigen::Isometry3d& X_W_O, const Eigen::Vector3d& half_O);
/// First checked link pair (index into cm.pairs) in collision, -1 when none (or self_collision off).
int firstSelfCollision(const ChainModel& model, const ChainData& data, const CollisionModel& cm);
/// Table collision (the capsule index, >= 0), else -1 (self-collision not checked: see inCollision).
int firstCollision(const ChainModel& model, const ChainData& data, const CollisionModel& cm);
/// The arm touches the table or itself (a checked pair) at the last forwardKinematics call.
bool inCollision(const ChainModel& model, const ChainData& data, const CollisionModel& cm);

/// Computes cm.pairs: every pair of chain links carrying shapes; Adjacent when the links are
/// rigidly joined or one moving joint apart (links without geometry in between skipped, as
/// MoveIt's setup assistant does), Srdf when `srdf_disabled` names it (link names), Default when
/// the pair touches at the default posture (every joint at 0, or the limit nearest to 0), else by
/// a sample of `samples` random postures (seed `seed`): Never when the pair touched in none,
/// Always when in at least 95 %, Checked otherwise. Fills checked_shape_pairs.
void computeSelfCollisionPairs(const ChainModel& model, CollisionModel& cm, int samples, std::uint64_t seed,
                               const std::vector<std::pair<std::string, std::string>>& srdf_disabled);

/// The `disable_collisions` pairs (link1, link2) of an SRDF file. Throws std::invalid_argument
/// naming the file when it is missing or not XML.
std::vector<std::pair<std::string, std::string>> readSrdfDisabledPairs(const std::filesystem::path& srdf);

}  // namespace pushgrasp::kinematics
