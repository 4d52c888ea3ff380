// What the two ODE worlds share: ODE's per-thread setup, rotations, the friction direction.

#include "ode_common.hpp"

#include <atomic>
#include <cstdarg>
#include <mutex>

#include "../scene_factories.hpp"

namespace pushgrasp::physics {
namespace detail {
namespace {

std::atomic<long> g_lcp_messages{0};

// dWorldStep's LCP reports a degenerate pivot ("LCP internal error, s <= 0") as a message and
// carries on; a few per thousand trials are expected with box-on-box contacts. They are counted
// (odeMessageCount) instead of printed. Errors and debug messages still abort as ODE intends.
void quietMessage(int, const char*, va_list) { g_lcp_messages.fetch_add(1, std::memory_order_relaxed); }

}  // namespace

void initOdeForThread() {
  static std::once_flag once;
  std::call_once(once, [] {
    dInitODE2(0);
    dSetMessageHandler(&quietMessage);
  });
  // per-thread ODE data; with dInitODE2(0) ODE releases it itself when the thread exits
  thread_local bool ready = false;
  if (!ready) {
    dAllocateODEDataForThread(dAllocateMaskAll);
    ready = true;
  }
}

dWorldID createOdeWorld(const EngineSettings& s, dThreadingImplementationID& threading) {
  const dWorldID world = dWorldCreate();
  threading = dThreadingAllocateSelfThreadedImplementation();
  dWorldSetStepThreadingImplementation(world, dThreadingImplementationGetFunctions(threading), threading);
  dWorldSetGravity(world, 0, 0, -s.gravity_m_s2);
  dWorldSetERP(world, s.ode_erp);
  dWorldSetCFM(world, s.ode_cfm);
  dWorldSetContactSurfaceLayer(world, s.ode_surface_layer_m);
  dWorldSetContactMaxCorrectingVel(world, s.ode_max_correcting_vel_m_s);
  dWorldSetAutoDisableFlag(world, 0);
  return world;
}

void toOde(const Eigen::Matrix3d& R, dMatrix3 m) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m[i * 4 + j] = R(i, j);
    m[i * 4 + 3] = 0;
  }
}

void frictionDirection(dBodyID ba, dBodyID bb, dBodyID object, const dContactGeom& g, dVector3 fdir) {
  const Eigen::Vector3d p(g.pos[0], g.pos[1], g.pos[2]), n(g.normal[0], g.normal[1], g.normal[2]);
  auto velocityAt = [&](dBodyID body) {
    if (!body) return Eigen::Vector3d(Eigen::Vector3d::Zero());
    dVector3 v;
    dBodyGetPointVel(body, p.x(), p.y(), p.z(), v);
    return Eigen::Vector3d(v[0], v[1], v[2]);
  };
  const Eigen::Vector3d rel = velocityAt(ba) - velocityAt(bb);
  Eigen::Vector3d t = rel - n * n.dot(rel);
  if (t.norm() < 1e-5) {
    const dReal* R = dBodyGetRotation(object);
    for (const int axis : {0, 1}) {
      const Eigen::Vector3d x(R[axis], R[4 + axis], R[8 + axis]);  // object axis in W
      t = x - n * n.dot(x);
      if (t.norm() > 0.1) break;
    }
  }
  t.normalize();
  fdir[0] = t.x();
  fdir[1] = t.y();
  fdir[2] = t.z();
  fdir[3] = 0;
}

}  // namespace detail

long odeMessageCount() { return detail::g_lcp_messages.load(); }

}  // namespace pushgrasp::physics
