#include "pushgrasp/kinematics/ik.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <time.h>

namespace pushgrasp::kinematics {
namespace {

using Clock = std::chrono::steady_clock;

// this thread's CPU time on the steady clock's scale (for timeouts that ignore preemption)
Clock::time_point threadCpuNow() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return Clock::time_point(std::chrono::duration_cast<Clock::duration>(
      std::chrono::seconds(ts.tv_sec) + std::chrono::nanoseconds(ts.tv_nsec)));
}
using Vector6d = Eigen::Matrix<double, 6, 1>;
constexpr int kMaxVars = 17;  // 16 joints + the free angle: small fixed-capacity types, no heap
using MatJ = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxVars>;
using VecX = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxVars, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

// One solve's scratch state: joint vector extended by the free angle (last entry when used).
struct Problem {
  const ChainModel& model;
  ChainData& data;
  const Eigen::Isometry3d& target;
  const IkOptions& opt;
  bool free;        // free rotation about the tool axis
  int n;            // dof + (free ? 1 : 0)
  Eigen::VectorXd lo, hi;
  Eigen::Vector3d axis;  // unit free axis in G
  int evaluations = 0;
  Clock::time_point now() const { return opt.cpu_time_clock ? threadCpuNow() : Clock::now(); }

  // weighted error e = W [p_t - p; log(R_t R_eff^T)] at x; FK and Jacobian are left in data
  template <class V>
  Vector6d error(const V& x, bool jacobian, MatJ* Jx) {
    ++evaluations;
    forwardKinematics(model, data, x.head(model.dof()));
    Eigen::Matrix3d R_eff = data.X_B_G.linear();
    if (free) R_eff = R_eff * axisRotation(axis, x[n - 1]);
    Vector6d e;
    e.head<3>() = target.translation() - data.X_B_G.translation();
    e.tail<3>() = rotationLog(target.linear() * R_eff.transpose()) * opt.orientation_weight_m;
    if (jacobian) {
      computeJacobian(model, data);
      Jx->leftCols(model.dof()) = data.J;
      if (free) {
        Jx->col(n - 1).head<3>().setZero();
        Jx->col(n - 1).tail<3>() = data.X_B_G.linear() * axis;
      }
      Jx->bottomRows<3>() *= opt.orientation_weight_m;
    }
    return e;
  }

  bool converged(const Vector6d& e) const {
    return e.head<3>().norm() < opt.position_tolerance_m &&
           e.tail<3>().norm() < opt.orientation_tolerance_rad * opt.orientation_weight_m;
  }
};

void clampTo(Eigen::VectorXd& x, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  x = x.cwiseMax(lo).cwiseMin(hi);
}

// Levenberg-Marquardt with projection onto the limits and an active set for joints pinned
// at a limit. Returns the squared weighted error of the final x.
double runDls(Problem& P, Eigen::VectorXd& x, int& iterations, const Clock::time_point* deadline,
              bool& solved) {
  MatJ Jx(6, P.n), Jm(6, P.n), Jn(6, P.n);
  Vector6d e = P.error(x, true, &Jx);
  double err2 = e.squaredNorm();
  double lambda = 1e-4;
  VecX dx(P.n);
  Eigen::VectorXd xn(P.n);
  int stall = 0;
  solved = P.converged(e);
  for (int it = 0; it < P.opt.max_iterations && !solved; ++it) {
    ++iterations;
    if (deadline && (it & 15) == 15 && P.now() > *deadline) break;
    // damped step, then drop joints pinned at a limit that the step pushes outward
    Jm = Jx;
    for (int pass = 0; pass < 2; ++pass) {
      Matrix6d A = Jm.lazyProduct(Jm.transpose());
      A.diagonal().array() += lambda * (1.0 + A.diagonal().array());
      const Vector6d y = A.llt().solve(e);
      dx = Jm.transpose().lazyProduct(y);
      bool changed = false;
      for (int i = 0; i < P.n; ++i) {
        if ((x[i] <= P.lo[i] && dx[i] < 0) || (x[i] >= P.hi[i] && dx[i] > 0)) {
          if (Jm.col(i).squaredNorm() > 0) {
            Jm.col(i).setZero();
            changed = true;
          }
        }
      }
      if (!changed) break;
    }
    xn = x + dx;
    clampTo(xn, P.lo, P.hi);
    const Vector6d en = P.error(xn, true, &Jn);
    const double err2n = en.squaredNorm();
    if (err2n < err2) {
      // slow progress (< 10 % per step) for several steps: a local minimum or a limit, give up
      stall = (err2n > 0.81 * err2) ? stall + 1 : 0;
      x = xn;
      e = en;
      Jx = Jn;
      err2 = err2n;
      lambda = std::max(lambda * 0.3, 1e-9);
      solved = P.converged(e);
    } else {
      lambda *= 10.0;
      ++stall;
      if (lambda > 1e3) break;
    }
    if (stall >= P.opt.stall_iterations) break;
  }
  if (!solved) P.error(x, false, nullptr);  // leave FK at x
  return err2;
}

// SLSQP's internal accuracy is absolute: scale the objective so 1e-5 m errors still matter
constexpr double kNloptScale = 1e6;

// NLopt SLSQP on 0.5 |e|^2 with bound constraints; x is updated with NLopt's best point.
struct NloptContext {
  Problem* P;
  MatJ Jx;
  const Clock::time_point* deadline;
  double best_f = std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_x;  // our own record: NLopt's returned x is not trusted
};

double nloptObjective(unsigned n, const double* x, double* grad, void* ctx_ptr) {
  auto* ctx = static_cast<NloptContext*>(ctx_ptr);
  Eigen::Map<const Eigen::VectorXd> xv(x, n);
  const Vector6d e = ctx->P->error(xv, grad != nullptr, &ctx->Jx);
  if (grad) {
    Eigen::Map<Eigen::VectorXd> g(grad, n);
    g = -kNloptScale * (ctx->Jx.transpose().lazyProduct(e));  // Gauss-Newton gradient (exact for position)
  }
  const double f = 0.5 * kNloptScale * e.squaredNorm();
  if (f < ctx->best_f) {
    ctx->best_f = f;
    ctx->best_x = xv;
  }
  if (ctx->P->converged(e) || (ctx->deadline && (ctx->P->evaluations & 7) == 0 && ctx->P->now() > *ctx->deadline)) {
    // stop early: NLopt keeps the best x seen, which we re-check by FK anyway
    throw nlopt::forced_stop();
  }
  return f;
}

void runNlopt(Problem& P, Eigen::VectorXd& x, const Clock::time_point* deadline) {
  nlopt::opt solver(nlopt::LD_SLSQP, static_cast<unsigned>(P.n));
  std::vector<double> lo(P.lo.data(), P.lo.data() + P.n), hi(P.hi.data(), P.hi.data() + P.n);
  solver.set_lower_bounds(lo);
  solver.set_upper_bounds(hi);
  NloptContext ctx{&P, MatJ(6, P.n), deadline,
                   std::numeric_limits<double>::infinity(), x};
  solver.set_min_objective(nloptObjective, &ctx);
  solver.set_maxeval(P.opt.nlopt_max_evaluations);
  solver.set_ftol_abs(1e-16);
  solver.set_ftol_rel(1e-2);  // stop a run that has stalled at a local minimum or a limit
  solver.set_xtol_rel(1e-12);
  std::vector<double> xs(x.data(), x.data() + P.n);
  double f = 0;
  try {
    solver.optimize(xs, f);
  } catch (const std::exception&) {
    // forced stop, roundoff or a failure: xs holds NLopt's best point, verified below by FK
  }
  if (ctx.best_x.allFinite()) {
    x = ctx.best_x;
    clampTo(x, P.lo, P.hi);
  }
}

Problem makeProblem(const ChainModel& model, ChainData& data, const Eigen::Isometry3d& X_B_target,
                    const IkOptions& opt) {
  const int dof = model.dof();
  if (dof + 1 > kMaxVars)
    throw std::invalid_argument("IK: chains of more than " + std::to_string(kMaxVars - 1) + " joints are not supported");
  Problem P{model, data, X_B_target, opt, opt.free_angle_rad > 0, dof + (opt.free_angle_rad > 0 ? 1 : 0),
            Eigen::VectorXd(), Eigen::VectorXd(), opt.free_axis_G.normalized()};
  P.lo.resize(P.n);
  P.hi.resize(P.n);
  P.lo.head(dof) = model.lowerLimits();
  P.hi.head(dof) = model.upperLimits();
  if (P.free) {
    P.lo[P.n - 1] = -opt.free_angle_rad;
    P.hi[P.n - 1] = opt.free_angle_rad;
  }
  return P;
}

// verify x by FK, never by a solver's return code; fills q, free angle, errors and status
void verifyResult(Problem& P, const Eigen::VectorXd& x, IkResult& res) {
  const ChainModel& model = P.model;
  const int dof = model.dof();
  res.q = x.head(dof);
  res.free_angle_rad = P.free ? x[P.n - 1] : 0.0;
  forwardKinematics(model, P.data, res.q);
  Eigen::Matrix3d R_eff = P.data.X_B_G.linear();
  if (P.free) R_eff = R_eff * axisRotation(P.axis, res.free_angle_rad);
  res.position_error_m = (P.target.translation() - P.data.X_B_G.translation()).norm();
  res.orientation_error_rad = rotationLog(P.target.linear() * R_eff.transpose()).norm();
  const bool in_limits = (res.q.array() >= model.lowerLimits().array()).all() &&
                         (res.q.array() <= model.upperLimits().array()).all();
  res.status = (in_limits && res.position_error_m < P.opt.position_tolerance_m &&
                res.orientation_error_rad < P.opt.orientation_tolerance_rad)
                   ? IkStatus::Solved
                   : IkStatus::NoSolution;
}

}  // namespace

std::string statusName(IkStatus s) {
  switch (s) {
    case IkStatus::Solved: return "solved";
    case IkStatus::Unreachable: return "unreachable";
    case IkStatus::NoSolution: return "no_solution";
  }
  return "unknown";
}

Eigen::VectorXd randomConfiguration(const ChainModel& model, std::mt19937_64& rng) {
  Eigen::VectorXd q(model.dof());
  for (int i = 0; i < model.dof(); ++i)
    q[i] = model.joints[i].lower + uniform01(rng) * (model.joints[i].upper - model.joints[i].lower);
  return q;
}

PoseError poseError(const ChainModel& model, ChainData& data, const Eigen::VectorXd& q,
                    const Eigen::Isometry3d& X_B_target, const Eigen::Vector3d& free_axis_G,
                    double free_angle_rad) {
  forwardKinematics(model, data, q);
  PoseError pe;
  pe.position_m = (X_B_target.translation() - data.X_B_G.translation()).norm();
  const Eigen::Matrix3d M = data.X_B_G.linear().transpose() * X_B_target.linear();  // G -> target
  double psi = 0;
  if (free_angle_rad > 0) {
    // twist of M about the axis (swing-twist), clamped to the tolerance
    const Eigen::Quaterniond qm(M);
    const Eigen::Vector3d a = free_axis_G.normalized();
    psi = 2.0 * std::atan2(qm.vec().dot(a), qm.w());
    if (psi > M_PI) psi -= 2 * M_PI;
    if (psi < -M_PI) psi += 2 * M_PI;
    psi = std::clamp(psi, -free_angle_rad, free_angle_rad);
    pe.orientation_rad = rotationLog(axisRotation(a, psi).transpose() * M).norm();
  } else {
    pe.orientation_rad = rotationLog(M).norm();
  }
  pe.free_angle_rad = psi;
  return pe;
}

IkResult solveIk(const ChainModel& model, ChainData& data, const Eigen::Isometry3d& X_B_target,
                 std::span<const Eigen::VectorXd> seeds, const IkOptions& opt,
                 std::mt19937_64& rng) {
  const auto start = opt.cpu_time_clock ? threadCpuNow() : Clock::now();
  const Clock::time_point deadline_tp =
      start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(opt.timeout_s));
  const Clock::time_point* deadline = opt.timeout_s > 0 ? &deadline_tp : nullptr;
  const int dof = model.dof();
  IkResult res;
  res.q = model.midLimits();

  // early reject: farther than the chain can ever reach
  const double dist = (X_B_target.translation() - model.reach_anchor_B).norm();
  if (dist > model.reach_bound_m + opt.position_tolerance_m) {
    res.status = IkStatus::Unreachable;
    res.position_error_m = dist - model.reach_bound_m;
    res.orientation_error_rad = 0;
    return res;
  }

  Problem P = makeProblem(model, data, X_B_target, opt);

  double best = std::numeric_limits<double>::infinity();
  Eigen::VectorXd x(P.n), best_x(P.n);
  const int total = static_cast<int>(seeds.size()) + opt.restarts;
  for (int attempt = 0; attempt < total; ++attempt) {
    if (deadline && P.now() > *deadline) break;
    if (attempt < static_cast<int>(seeds.size())) {
      if (seeds[attempt].size() != dof)
        throw std::invalid_argument("IK seed has " + std::to_string(seeds[attempt].size()) +
                                    " joints, the chain has " + std::to_string(dof));
      x.head(dof) = seeds[attempt];
    } else {
      x.head(dof) = randomConfiguration(model, rng);
    }
    if (P.free) x[P.n - 1] = 0;
    clampTo(x, P.lo, P.hi);
    ++res.attempts;

    bool solved = false;
    double err2 = 0;
    if (opt.method != IkMethod::Nlopt) {
      err2 = runDls(P, x, res.iterations, deadline, solved);
    }
    // NLopt: from the seed when it is the only method, else only to finish a DLS run that came close
    if (!solved && (opt.method == IkMethod::Nlopt ||
                    (opt.method == IkMethod::DlsThenNlopt && err2 < opt.nlopt_gate * opt.nlopt_gate))) {
      runNlopt(P, x, deadline);
      const Vector6d e = P.error(x, false, nullptr);
      err2 = e.squaredNorm();
      solved = P.converged(e);
      if (!solved && opt.method == IkMethod::DlsThenNlopt && err2 < 1e-4) {
        // NLopt landed close: let the fast iteration finish the last digits
        err2 = runDls(P, x, res.iterations, deadline, solved);
      }
    }
    if (err2 < best) {
      best = err2;
      best_x = x;
    }
    if (solved) break;
  }

  verifyResult(P, best_x, res);
  return res;
}

namespace {
// the extended vector (joints, free angle) of a solution to refine, clamped to the limits
Eigen::VectorXd startVector(const Problem& P, const IkResult& start, const char* what) {
  const int dof = P.model.dof();
  if (start.q.size() != dof)
    throw std::invalid_argument(std::string(what) + ": start has " + std::to_string(start.q.size()) +
                                " joints, the chain has " + std::to_string(dof));
  Eigen::VectorXd x(P.n);
  x.head(dof) = start.q;
  if (P.free) x[P.n - 1] = start.free_angle_rad;
  clampTo(x, P.lo, P.hi);
  return x;
}
// a null-space step dx (largest joint move capped at max_step, none when below min_step), then
// the pose re-converged by DLS; x moves only when that succeeds
bool stepAndReconverge(Problem& P, Eigen::VectorXd& x, Eigen::VectorXd dx, double min_step, double max_step,
                       int& iterations) {
  const double big = dx.head(P.model.dof()).cwiseAbs().maxCoeff();
  if (!(big > min_step)) return false;
  if (big > max_step) dx *= max_step / big;
  Eigen::VectorXd xn = x + dx;
  clampTo(xn, P.lo, P.hi);
  bool solved = false;
  runDls(P, xn, iterations, nullptr, solved);
  if (!solved) return false;
  x = xn;
  return true;
}
}  // namespace

IkResult repairCollision(const ChainModel& model, ChainData& data, const CollisionModel& cm,
                         const Eigen::Isometry3d& X_B_target, const IkResult& start, const IkOptions& opt,
                         const RepairOptions& ro) {
  Problem P = makeProblem(model, data, X_B_target, opt);
  Eigen::VectorXd x = startVector(P, start, "collision repair");
  IkResult res = start;
  res.status = IkStatus::NoSolution;
  const Eigen::Matrix3d R_BW = cm.X_W_B.linear().transpose();
  MatJ Jx(6, P.n);
  std::vector<Eigen::RowVectorXd> rows;
  std::vector<double> deltas;
  double last_worst = std::numeric_limits<double>::infinity();
  for (int round = 0;; ++round) {
    const Vector6d e = P.error(x, true, &Jx);  // FK and the task Jacobian at x
    if (!P.converged(e)) break;
    // constraints: every capsule nearer to the table than its reach plus the margin
    rows.clear();
    deltas.clear();
    // the exact shapes decide; the rows come from the capsules enclosing them
    const bool colliding = inCollision(model, data, cm);
    for (const Capsule& c : cm.capsules) {
      const Eigen::Isometry3d X_W_L = cm.X_W_B * linkPose(model, data, c.link_index);
      const Eigen::Vector3d a = X_W_L * c.from_L, b = X_W_L * c.to_L;
      const double reach = capsuleReach(c, cm);
      double t = 0;
      const double dist = segmentBoxDistance(a, b, cm.table, t);
      if (dist >= reach + ro.margin_m) continue;
      Eigen::Vector3d p_W = a + t * (b - a), n_W = Eigen::Vector3d::UnitZ();
      double delta = 0;
      if (dist > 1e-9) {
        const Eigen::Vector3d closest = p_W.cwiseMax(cm.table.min_W).cwiseMin(cm.table.max_W);
        n_W = (p_W - closest) / dist;
        delta = reach + ro.margin_m - dist;
      } else {
        // inside the slab: lift the capsule's lowest end above the table top
        p_W = a.z() < b.z() ? a : b;
        delta = cm.table.max_W.z() + reach + ro.margin_m - p_W.z();
      }
      // point Jacobian (linear rows) of p on its link: joints up to the link's joint move it
      const int last = model.links[static_cast<std::size_t>(c.link_index)].joint;
      const Eigen::Vector3d p_B = cm.X_W_B.inverse() * p_W, n_B = R_BW * n_W;
      Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(P.n);
      for (int i = 0; i <= last; ++i) {
        const Eigen::Vector3d z = data.X_B_J[i].linear() * model.joints[i].axis;
        const Eigen::Vector3d v = model.joints[i].type == JointType::Revolute
                                      ? Eigen::Vector3d(z.cross(p_B - data.X_B_J[i].translation()))
                                      : z;
        row[i] = n_B.dot(v);
      }
      rows.push_back(row);
      deltas.push_back(delta);
    }
    if (!colliding) {
      verifyResult(P, x, res);
      forwardKinematics(model, data, res.q);
      if (res.status == IkStatus::Solved && inCollision(model, data, cm)) res.status = IkStatus::NoSolution;
      return res;
    }
    if (round >= ro.max_rounds || rows.empty()) break;  // no rows: only self-collision, not repaired here
    // give up when a round did not cut the worst penetration by a tenth: the arm is pinned
    const double worst = *std::max_element(deltas.begin(), deltas.end());
    if (round > 0 && worst > 0.9 * last_worst) break;
    last_worst = worst;
    // null space of the task: N = I - Jx^+ Jx (damped), then the least-norm step within it
    const int m = static_cast<int>(rows.size());
    Eigen::MatrixXd A(m, P.n);
    Eigen::VectorXd d(m);
    for (int k = 0; k < m; ++k) {
      A.row(k) = rows[static_cast<std::size_t>(k)];
      d[k] = deltas[static_cast<std::size_t>(k)];
    }
    // variables pinned at a limit that the step would push outward are locked (active set),
    // so the step stays in the null space instead of being clamped out of it
    Eigen::MatrixXd Jd = Jx;
    Eigen::VectorXd dx(P.n);
    for (int pass = 0; pass < 3; ++pass) {
      Matrix6d JJt = Jd * Jd.transpose();
      JJt.diagonal().array() += 1e-10;
      Eigen::MatrixXd N = Eigen::MatrixXd::Identity(P.n, P.n) - Jd.transpose() * JJt.llt().solve(Jd);
      for (int i = 0; i < P.n; ++i)
        if (Jd.col(i).squaredNorm() == 0 && A.col(i).squaredNorm() == 0) {
          N.row(i).setZero();
          N.col(i).setZero();
        }
      Eigen::MatrixXd G = A * N * A.transpose();
      G.diagonal().array() += 1e-6;
      dx = N * A.transpose() * G.llt().solve(d);
      bool changed = false;
      for (int i = 0; i < P.n; ++i)
        if (((x[i] <= P.lo[i] + 1e-12 && dx[i] < 0) || (x[i] >= P.hi[i] - 1e-12 && dx[i] > 0)) &&
            (Jd.col(i).squaredNorm() > 0 || A.col(i).squaredNorm() > 0)) {
          Jd.col(i).setZero();
          A.col(i).setZero();
          changed = true;
        }
      if (!changed) break;
    }
    if (!stepAndReconverge(P, x, dx, 1e-9, ro.max_step_rad, res.iterations)) break;  // 1e-9: nothing lifts them
  }
  verifyResult(P, x, res);
  res.status = IkStatus::NoSolution;
  return res;
}

IkResult centerPosture(const ChainModel& model, ChainData& data, const Eigen::Isometry3d& X_B_target,
                       const IkResult& start, const IkOptions& opt, int rounds, double fraction,
                       double max_step_rad) {
  const int dof = model.dof();
  Problem P = makeProblem(model, data, X_B_target, opt);
  Eigen::VectorXd x = startVector(P, start, "posture centering");
  const Eigen::VectorXd mid = model.midLimits();
  const Eigen::VectorXd range = (model.upperLimits() - model.lowerLimits()).cwiseMax(1e-9);
  IkResult res = start;
  MatJ Jx(6, P.n);
  bool moved = false;
  for (int round = 0; round < rounds; ++round) {
    const Vector6d e = P.error(x, true, &Jx);
    if (!P.converged(e)) break;
    // desired step in normalized joint coordinates s = q / range: towards mid, then projected
    // into the task null space in those coordinates (so wide and narrow joints count alike)
    Eigen::VectorXd ds = Eigen::VectorXd::Zero(P.n);
    ds.head(dof) = -fraction * (x.head(dof) - mid).cwiseQuotient(range);
    Eigen::MatrixXd Js = Jx;
    for (int i = 0; i < dof; ++i) Js.col(i) *= range[i];
    Matrix6d JJt = Js * Js.transpose();
    JJt.diagonal().array() += 1e-10;
    const Eigen::VectorXd ns = ds - Js.transpose() * JJt.llt().solve(Js * ds);
    Eigen::VectorXd dx = ns;
    dx.head(dof) = ns.head(dof).cwiseProduct(range);
    if (!stepAndReconverge(P, x, dx, 1e-6, max_step_rad, res.iterations)) break;
    moved = true;
  }
  if (!moved) {
    res.status = IkStatus::NoSolution;
    return res;
  }
  verifyResult(P, x, res);
  return res;
}

}  // namespace pushgrasp::kinematics
