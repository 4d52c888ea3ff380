#pragma once
// What the two ODE worlds share (internal to libs/physics): ODE's per-thread setup, rotations
// into ODE's layout and the friction direction of a contact.

#include "pushgrasp/physics/settings.hpp"

#include <Eigen/Core>
#include <ode/ode.h>

namespace pushgrasp::physics::detail {

/// dInitODE2 once per process (with a message handler that counts dWorldStep's LCP messages
/// instead of printing them, odeMessageCount) and ODE's data for the calling thread.
void initOdeForThread();

/// A new ODE world with the engine settings (gravity, ERP, CFM, surface layer, correcting
/// velocity, no auto-disable) and a threading implementation of its own (`threading`): ODE's
/// default one is shared by all worlds and not safe to step from several threads at once.
dWorldID createOdeWorld(const EngineSettings& s, dThreadingImplementationID& threading);

/// R into ODE's 3x4 row-major layout.
void toOde(const Eigen::Matrix3d& R, dMatrix3 m);

/// dContactApprox1 bounds friction along fdir1 and fdir2 separately (a pyramid). ODE's default
/// fdir1 is fixed in the world, which makes friction depend on the object's yaw (a box pushed at
/// 30 deg to the world axes slid differently). fdir1 is the sliding direction at the contact
/// (body ba against bb, either may be null: the static world), or `object`'s own x (else y) axis
/// when not sliding: then the pyramid turns with the object, and a sliding contact gets exactly
/// mu * N against the motion.
void frictionDirection(dBodyID ba, dBodyID bb, dBodyID object, const dContactGeom& g, dVector3 fdir);

}  // namespace pushgrasp::physics::detail
