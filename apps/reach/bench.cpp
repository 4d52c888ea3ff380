#include "bench.hpp"

#include <algorithm>
#include <chrono>

#include <time.h>

#if PUSHGRASP_HAVE_KDL
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>
#endif

namespace pushgrasp::reach_app {
namespace kin = pushgrasp::kinematics;
namespace {

// the machine may be shared: time each solve by this thread's CPU time, so preemption by other
// processes neither inflates the times nor trips the timeout (the same clock for every solver)
double cpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

void finish(SolverStats& s, std::vector<double>& ms) {
  s.samples = static_cast<int>(ms.size());
  if (ms.empty()) return;
  double sum = 0;
  for (double v : ms) sum += v;
  s.mean_ms = sum / ms.size();
  std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
  s.median_ms = ms[ms.size() / 2];
}

bool withinTolerance(const kin::ChainModel& m, kin::ChainData& d, const Eigen::VectorXd& q,
                     const Eigen::Isometry3d& target, double tol) {
  if (!q.allFinite()) return false;
  if ((q.array() < m.lowerLimits().array()).any() || (q.array() > m.upperLimits().array()).any()) return false;
  const kin::PoseError pe = kin::poseError(m, d, q, target, Eigen::Vector3d::UnitY(), 0);
  return pe.position_m < tol && pe.orientation_rad < tol;
}

#if PUSHGRASP_HAVE_KDL
KDL::Frame toKdl(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d& R = X.linear();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)),
                    KDL::Vector(X.translation().x(), X.translation().y(), X.translation().z()));
}

// the KDL chain of our parsed model: a fixed segment to the first joint, then one segment per
// joint (motion about its axis, then the fixed offset to the next joint or to the tool)
KDL::Chain toKdlChain(const kin::ChainModel& m) {
  KDL::Chain chain;
  chain.addSegment(KDL::Segment("base", KDL::Joint(KDL::Joint::None), toKdl(m.joints[0].X_prev_joint)));
  for (int i = 0; i < m.dof(); ++i) {
    const kin::Joint& j = m.joints[i];
    const Eigen::Isometry3d next = i + 1 < m.dof() ? m.joints[i + 1].X_prev_joint : m.X_last_tip * m.X_tip_tool;
    const KDL::Joint kj(j.name, KDL::Vector::Zero(), KDL::Vector(j.axis.x(), j.axis.y(), j.axis.z()),
                        j.type == kin::JointType::Revolute ? KDL::Joint::RotAxis : KDL::Joint::TransAxis);
    chain.addSegment(KDL::Segment(j.name, kj, toKdl(next)));
  }
  return chain;
}
#endif

}  // namespace

std::vector<SolverStats> benchIk(const kin::Robot& robot, int samples, std::uint64_t seed, double timeout_s,
                                 bool with_kdl) {
  const kin::ChainModel& m = robot.chain;
  kin::ChainData d(m);
  std::mt19937_64 rng(seed);
  std::vector<Eigen::Isometry3d> targets;
  for (int i = 0; i < samples; ++i) {
    kin::forwardKinematics(m, d, kin::randomConfiguration(m, rng));
    targets.push_back(d.X_B_G);
  }
  const double tol = 1e-5;
  const Eigen::VectorXd mid = m.midLimits();
  std::vector<SolverStats> out;

  // ours
  {
    SolverStats s;
    s.name = "pushgrasp";
    s.protocol = "mid-limits seed, then random restarts until our FK check (1e-5) passes within joint limits, or the budget";
    kin::IkOptions opt = robot.ik;
    opt.position_tolerance_m = opt.orientation_tolerance_rad = tol;
    opt.timeout_s = timeout_s;
    opt.cpu_time_clock = true;
    opt.restarts = 1000;  // bounded by the timeout
    opt.free_angle_rad = 0;
    std::vector<double> ms;
    std::mt19937_64 solver_rng(seed + 1);
    for (const auto& t : targets) {
      const double t0 = cpuMs();
      const kin::IkResult r = kin::solveIk(m, d, t, std::span<const Eigen::VectorXd>(&mid, 1), opt, solver_rng);
      const double dt = cpuMs() - t0;
      ms.push_back(dt);
      if (r.status == kin::IkStatus::Solved && dt <= timeout_s * 1e3 * 1.05 && withinTolerance(m, d, r.q, t, tol)) {
        ++s.solved;
        ++s.fk_checked;
      }
    }
    finish(s, ms);
    out.push_back(s);
  }

#if PUSHGRASP_HAVE_KDL
  if (with_kdl) {
    // KDL's own best protocol (TRAC-IK's benchmark): the mid-limits seed first, then random seeds
    // within the limits, until the solver's own convergence test passes (CartToJnt >= 0) with
    // the joints inside their limits (LMA ignores limits), or the budget is spent
    const KDL::Chain chain = toKdlChain(m);
    KDL::JntArray qmin(m.dof()), qmax(m.dof()), q0(m.dof()), q(m.dof());
    for (int i = 0; i < m.dof(); ++i) {
      qmin(i) = m.joints[i].lower;
      qmax(i) = m.joints[i].upper;
    }
    Eigen::Matrix<double, 6, 1> L;
    L << 1, 1, 1, 1, 1, 1;
    KDL::ChainIkSolverPos_LMA lma(chain, L, tol, 500);
    KDL::ChainFkSolverPos_recursive fk(chain);
    KDL::ChainIkSolverVel_pinv vel(chain);
    KDL::ChainIkSolverPos_NR_JL nrjl(chain, qmin, qmax, fk, vel, 500, tol);
    auto run = [&](const std::string& name, auto&& solve) {
      SolverStats s;
      s.name = name;
      s.protocol = "mid-limits seed, then random restarts until its own convergence test (CartToJnt >= 0) "
                   "within joint limits, or the budget";
      std::vector<double> ms;
      std::mt19937_64 seed_rng(seed + 2);
      for (const auto& t : targets) {
        const KDL::Frame f = toKdl(t);
        const double t0 = cpuMs();
        bool converged = false;
        for (int attempt = 0; !converged && cpuMs() - t0 < timeout_s * 1e3; ++attempt) {
          const Eigen::VectorXd start = attempt == 0 ? mid : kin::randomConfiguration(m, seed_rng);
          for (int i = 0; i < m.dof(); ++i) q0(i) = start[i];
          converged = solve(f) >= 0;
          for (int i = 0; converged && i < m.dof(); ++i) converged = q(i) >= qmin(i) && q(i) <= qmax(i);
        }
        const double dt = cpuMs() - t0;
        ms.push_back(dt);
        if (converged && dt <= timeout_s * 1e3 * 1.05) {
          ++s.solved;
          Eigen::VectorXd qe(m.dof());
          for (int i = 0; i < m.dof(); ++i) qe[i] = q(i);
          if (withinTolerance(m, d, qe, t, tol)) ++s.fk_checked;
        }
      }
      finish(s, ms);
      out.push_back(s);
    };
    run("kdl_lma", [&](const KDL::Frame& f) { return lma.CartToJnt(q0, f, q); });
    run("kdl_nr_jl", [&](const KDL::Frame& f) { return nrjl.CartToJnt(q0, f, q); });
  }
#else
  (void)with_kdl;
#endif
  return out;
}

}  // namespace pushgrasp::reach_app
