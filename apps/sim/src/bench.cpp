#include "bench.hpp"

#include "pushgrasp/physics/trials.hpp"

#include <chrono>
#include <ctime>
#include <iomanip>
#include <sstream>

namespace pushgrasp::sim {
namespace {

double cpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

struct Timer {
  double cpu0 = cpuSeconds();
  std::chrono::steady_clock::time_point wall0 = std::chrono::steady_clock::now();
  double cpu() const { return cpuSeconds() - cpu0; }
  double wall() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count(); }
};

// contact_steps0: w.contactSteps() when the timer started
nlohmann::json row(const std::string& scenario, const std::string& what, const physics::ArmWorld& w, double sim_s,
                   const Timer& t, std::int64_t steps, std::int64_t contact_steps0) {
  const double cpu = t.cpu(), wall = t.wall();
  return {{"scenario", scenario},
          {"what", what},
          {"sim_s", sim_s},
          {"cpu_s", cpu},
          {"wall_s", wall},
          {"steps", steps},
          {"real_time_factor", cpu > 0 ? sim_s / cpu : 0.0},
          {"steps_per_s", cpu > 0 ? double(steps) / cpu : 0.0},
          {"step_us", steps > 0 ? 1e6 * cpu / double(steps) : 0.0},
          {"object_links", w.contacts().object_links},
          {"table_links", w.contacts().table_links},
          {"end_stops", w.endStopCount()},
          {"contact_steps", w.contactSteps() - contact_steps0},
          {"max_limit_excess_rad", w.maxLimitExcess()}};
}

}  // namespace

nlohmann::json runBench(const core::Config& config, const kinematics::Robot& robot,
                        const physics::ArmWorldSettings& settings, const BenchOptions& o) {
  const core::ObjectSpec object = config.object(o.object);
  const core::ObjectPose centre{0.5 * config.table.size_x_m, 0.5 * config.table.size_y_m, 0};
  nlohmann::json results = nlohmann::json::array();
  const auto steps = [&](double s, const physics::ArmWorld& w) {
    return static_cast<std::int64_t>(std::llround(s / w.timestep()));
  };

  // the cost of building the world (URDF, multibody) and of a reset
  {
    Timer t;
    physics::ArmWorld w(robot, config.table, object, settings, o.seed, o.engine);
    const double build = t.cpu();
    Timer r;
    for (int i = 0; i < 20; ++i) w.reset(object, centre, Eigen::VectorXd(), o.seed + static_cast<std::uint64_t>(i));
    results.push_back({{"scenario", "setup"},
                       {"what", "construct the world once, then reset it (20 times)"},
                       {"construct_ms", 1e3 * build},
                       {"reset_ms", 1e3 * r.cpu() / 20}});
  }

  // hold: the arm holds its home posture, the object rests
  {
    physics::ArmWorld w(robot, config.table, object, settings, o.seed, o.engine);
    w.runUntilIdle(1.0);
    const std::int64_t c0 = w.contactSteps();
    Timer t;
    const double t0 = w.time_s();
    w.advance(o.seconds);
    results.push_back(row("hold", "the arm holds its posture, the object rests on the table", w, w.time_s() - t0, t,
                          steps(w.time_s() - t0, w), c0));
  }

  // track: random joint trajectories (10 waypoints, at most 1 rad/s per joint) across the middle
  // 80 % of each joint's range. Every pass of the loop advances the clock: a refused command (none
  // is expected: the start is the measured posture, inside the limits) is counted, its reason
  // kept, and the arm holds for 0.1 s, so the scenario ends after its simulated seconds whatever
  // the solver does.
  {
    physics::ArmWorld w(robot, config.table, object, settings, o.seed, o.engine);
    w.runUntilIdle(1.0);
    std::mt19937_64 rng = physics::trialRng(o.seed, 0x7a);
    const Eigen::VectorXd lo = w.lowerLimits(), hi = w.upperLimits();
    const std::int64_t c0 = w.contactSteps();
    Timer t;
    const double t0 = w.time_s();
    std::int64_t id = 0;
    double err_sum = 0;
    int commands = 0, refused = 0;
    double measured_excess = 0;  // of the measured posture past a limit, after every command
    std::string refusal;
    while (w.time_s() - t0 < o.seconds) {
      const Eigen::VectorXd q0 = w.armState().q.cwiseMax(lo).cwiseMin(hi);
      Eigen::VectorXd q1(w.dof());
      for (int j = 0; j < w.dof(); ++j) q1[j] = lo[j] + (0.1 + 0.8 * physics::uniform01(rng)) * (hi[j] - lo[j]);
      const double duration = std::max(0.2, (q1 - q0).cwiseAbs().maxCoeff() / 1.0);
      physics::ArmCommand c;
      c.id = ++id;
      for (int k = 1; k <= 10; ++k) {
        c.time_s.push_back(duration * k / 10);
        c.positions.push_back(q0 + (q1 - q0) * (k / 10.0));
      }
      if (const physics::CommandResult r = w.commandTrajectory(c); !r.accepted()) {
        if (refused++ == 0) refusal = r.reason;
        w.advance(0.1);
        continue;
      }
      const double before = w.time_s();
      w.runUntilIdle(duration + 2.0);
      if (w.time_s() == before) w.step();
      const Eigen::VectorXd q = w.armState().q;
      measured_excess = std::max({measured_excess, (lo - q).maxCoeff(), (q - hi).maxCoeff()});
      err_sum += w.armState().mean_tool_error_m;
      ++commands;
    }
    nlohmann::json r = row("track", "random joint trajectories (<= 1 rad/s), contacts with the table and the object included",
                           w, w.time_s() - t0, t, steps(w.time_s() - t0, w), c0);
    r["commands"] = commands;
    r["refused"] = refused;
    r["first_refusal"] = refusal;
    r["max_measured_excess_rad"] = measured_excess;
    r["mean_tool_error_m"] = commands > 0 ? err_sum / commands : 0.0;
    results.push_back(r);
  }

  // gripper: the pads close and open, the arm holds
  {
    physics::ArmWorld w(robot, config.table, object, settings, o.seed, o.engine);
    w.runUntilIdle(1.0);
    const std::int64_t c0 = w.contactSteps();
    Timer t;
    const double t0 = w.time_s();
    std::int64_t id = 0;
    while (w.time_s() - t0 < o.seconds) {
      physics::GripperCommand g;
      g.id = ++id;
      g.mode = id % 2 ? physics::GripperMode::Close : physics::GripperMode::Open;
      w.commandGripper(g);
      w.runUntilIdle(3.0);
      w.advance(0.1);
    }
    results.push_back(row("gripper", "the pads close and open in turn, the arm holds", w, w.time_s() - t0, t,
                          steps(w.time_s() - t0, w), c0));
  }
  return {{"robot", robot.name},
          {"engine", physics::engineName(o.engine)},
          {"dof", robot.chain.dof()},
          {"timestep_s", settings.engine.timestep_s},
          {"object", core::className(o.object)},
          {"seconds", o.seconds},
          {"results", results}};
}

std::string benchTable(const nlohmann::json& j) {
  std::ostringstream out;
  out << "arm world: " << j["robot"].get<std::string>() << " in " << j.value("engine", std::string("bullet")) << " (" << j["dof"].get<int>() << " joints + 2 gripper pads), "
      << j["object"].get<std::string>() << " object, step " << 1e3 * j["timestep_s"].get<double>()
      << " ms, one thread (CPU time)\n";
  for (const auto& r : j["results"])
    if (r["scenario"] == "setup")
      out << std::fixed << std::setprecision(2) << "  construct " << r["construct_ms"].get<double>() << " ms, reset "
          << r["reset_ms"].get<double>() << " ms\n";
  out << std::left << std::setw(10) << "scenario" << std::right << std::setw(9) << "sim s" << std::setw(9) << "cpu s"
      << std::setw(10) << "step us" << std::setw(12) << "x real time" << std::setw(11) << "end stops" << std::setw(10)
      << "contact" << "\n";
  for (const auto& r : j["results"]) {
    if (r["scenario"] == "setup") continue;
    out << std::left << std::setw(10) << r["scenario"].get<std::string>() << std::right << std::fixed
        << std::setprecision(1) << std::setw(9) << r["sim_s"].get<double>() << std::setprecision(2) << std::setw(9)
        << r["cpu_s"].get<double>() << std::setprecision(1) << std::setw(10) << r["step_us"].get<double>()
        << std::setprecision(0) << std::setw(12) << r["real_time_factor"].get<double>() << std::setw(11)
        << r["end_stops"].get<std::int64_t>() << std::setw(9)
        << (r["steps"].get<std::int64_t>() > 0 ? 100.0 * double(r["contact_steps"].get<std::int64_t>()) / double(r["steps"].get<std::int64_t>()) : 0.0)
        << "%\n";
    if (r.value("refused", 0) > 0)
      out << "  " << r["refused"].get<int>() << " commands refused, the first: " << r["first_refusal"].get<std::string>() << "\n";
  }
  return out.str();
}

}  // namespace pushgrasp::sim
