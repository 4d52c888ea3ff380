#pragma once
// A hand-made push model from the box geometry alone (provenance.engine = "kinematic"), for
// tests, benchmarks and as a stand-in until a model learned in simulation (apps/learn) exists.
// It is not learned: it encodes the expected qualitative behaviour of a quasi-static push.

#include "pushgrasp/learning/models.hpp"

namespace pushgrasp::learning {

struct KinematicModelOptions {
  double trials = 100;     // pseudo-observations per (canonical orientation, pushable part)
  double p_stay = 0.05;    // the object does not move
  double p_rotate = 0.4;   // max probability of a 30 deg turn (part at the facet's edge)
  double p_topple = 0.6;   // max probability of tipping over (part high on a tall object)
  double p_drift = 0.1;    // drift to one of the two diagonal cells ahead (noise of a real push)
  double p_yaw_noise = 0.1;  // a 30 deg turn either way regardless of the part (noise)
  double prior_alpha = 0;  // Dirichlet prior of the resulting model
};

/// For every canonical orientation and pushable part: the object moves one cell along the push
/// (probability 1 - the others), turns 30 deg by the sign of the push's torque about the centre
/// with a probability growing with the part's lateral offset, tips over the leading bottom edge
/// (to the orientation nearest that 90 deg turn, one cell on) with a probability growing with
/// the part's height over the footprint depth (p_topple * clamp((h / depth - 0.3) / 2, 0, 1):
/// a square section lying on the table still rolls now and then), or stays; plus noise: drift
/// to a diagonal cell ahead and a turn either way. Table I dims, D as in core.
PushModel kinematicPushModel(const core::ObjectDims& dims, double D,
                             const KinematicModelOptions& options = {});

}  // namespace pushgrasp::learning
