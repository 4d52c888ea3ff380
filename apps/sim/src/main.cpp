// pushgrasp-sim: the world as a process (issue 13) — the table, the object and the robot from its
// URDF in Bullet or ODE (--engine), speaking what a robot's driver speaks over LCM.
#include "bench.hpp"
#include "serve.hpp"

#include "pushgrasp/app/cli.hpp"
#include "pushgrasp/core/util.hpp"
#include "pushgrasp/messaging/bus.hpp"
#include "pushgrasp/physics/scene.hpp"

#include <CLI/CLI.hpp>

#include <iostream>
#include <stdexcept>

using namespace pushgrasp;

namespace {

struct Common {
  std::string config;
  std::string engine = "bullet";
  std::string object = "SSL";
  std::uint64_t seed = 1;
};

void addCommon(CLI::App* cmd, Common& c) {
  cmd->add_option("--object", c.object, "object class of table I (SSS ... LLL) on the table until a reset names another")
      ->default_str("SSL");
}

/// The global options as pushgrasp-sim reads them.
std::string globalsHelp() {
  return app::globalOptionsHelp(true) + " --config: sim.yaml beside it holds the arm world's settings; "
         "--engine: bullet (a btMultiBody) or ode (bodies joined by hinges and sliders), default bullet; --seed: the camera noise stream until a "
         "reset names its own (default 1).\n";
}

struct Loaded {
  core::Config config;
  kinematics::Robot robot;
  physics::ArmWorldSettings settings;
  core::ObjectClass object = core::ObjectClass::SSL;
};

Loaded load(const Common& c) {
  Loaded l{core::loadConfig(c.config.empty() ? core::defaultConfigPath() : std::filesystem::path(c.config)), {}, {}, {}};
  l.robot = kinematics::loadRobot(l.config.robot_file, l.config.table);
  l.settings = physics::loadArmWorldSettings(l.config);
  l.object = app::fromFlag("--object", c.object, core::classFromName);
  l.config.object(l.object);  // throws when the config has no object of that class
  return l;
}

}  // namespace

int main(int argc, char** argv) {
  return core::guardedMain([&]() -> int {
    CLI::App cli{"pushgrasp-sim: the world as a process. The table, the object and the robot of robot.yaml "
                 "(from its URDF: link inertias, joint limits, position-controlled joints bounded by the URDF's "
                 "effort and velocity limits) with a two-pad gripper on the tool frame, in Bullet or ODE. It speaks what "
                 "a robot's driver speaks over LCM."};
    app::GlobalOptions g;
    app::addGlobalOptions(cli, g, "physics engine of the arm world: bullet or ode (default bullet)");
    cli.require_subcommand(0, 1);
    cli.footer(
        "Without a subcommand: serve.\n"
        "Protocol: PUSHGRASP_ARM_COMMAND (a joint trajectory) -> PUSHGRASP_ARM_STATE (measured joints at 100 Hz "
        "of simulated time; the command tracked: tracking / done / refused with the reason); "
        "PUSHGRASP_GRIPPER_COMMAND -> PUSHGRASP_GRIPPER_STATE; PUSHGRASP_SIM_CONTROL (reset to a task's "
        "start); PUSHGRASP_OBJECT_STATE (the object as a camera reports it, utime in simulated time).\n"
        "Exit codes: 0 done, 2 bad input.\n\nExamples:\n"
        "  pushgrasp-sim\n"
        "  pushgrasp-sim serve --rate 1 --lcm-url 'udpm://239.255.76.67:7701?ttl=0'\n"
        "  pushgrasp-sim bench --json");

    Common sc;
    std::string rate = "max";
    auto* serve = cli.add_subcommand("serve", "serve the world on LCM until SIGINT/SIGTERM (the default)");
    addCommon(serve, sc);
    serve->add_option("--rate", rate,
                      "max: the clock advances only while something moves, as fast as the CPU allows (same "
                      "commands, same run); a number r: r x real time, always (1: like a robot)")
        ->default_str("max");
    serve->footer(
        globalsHelp() + "Examples:\n"
        "  pushgrasp-sim serve\n"
        "  pushgrasp-sim serve --rate 1 --object MMM\n"
        "  pushgrasp-sim serve --engine ode\n"
        "  pushgrasp-sim serve --config config/pushgrasp.yaml --lcm-url 'udpm://239.255.76.67:7701?ttl=0'");

    Common bc;
    sim::BenchOptions bo;
    auto* bench = cli.add_subcommand("bench", "real-time factor of the arm world on one core (CPU time of this thread)");
    addCommon(bench, bc);
    bench->add_option("--seconds", bo.seconds, "simulated seconds per scenario")->default_str("20")->check(CLI::Range(0.1, 100000.0));
    bench->footer(
        globalsHelp() + "Scenarios: hold (the arm holds its posture), track (random joint trajectories at <= 1 rad/s, contacts "
        "included), gripper (the pads close and open); and the cost of building and resetting the world.\n\n"
        "Examples:\n"
        "  pushgrasp-sim bench\n"
        "  pushgrasp-sim bench --seconds 60 --json\n"
        "  pushgrasp-sim bench --engine ode");

    if (const auto code = app::parseCommandLine(cli, argc, argv)) return *code;
    for (Common* c : {&sc, &bc}) {
      c->config = g.config;
      if (!g.engine.empty()) c->engine = g.engine;
      app::fromFlag("--engine", c->engine, physics::engineFromName);
      c->seed = g.seedOr(1);
    }
    const bool json = g.json;
    const std::string url = g.lcmUrl();
    if (bench->parsed()) {
      const Loaded l = load(bc);
      bo.seed = bc.seed;
      bo.object = l.object;
      bo.engine = physics::engineFromName(bc.engine);
      const nlohmann::json r = sim::runBench(l.config, l.robot, l.settings, bo);
      if (json)
        std::cout << r.dump(2) << "\n";
      else
        std::cout << sim::benchTable(r);
      return 0;
    }
    // serve (also without a subcommand)
    const Loaded l = load(sc);
    sim::ServeOptions so;
    so.lcm_url = messaging::checkLcmUrl(url);
    so.rate = sim::parseRate(rate);
    so.seed = sc.seed;
    so.object = l.object;
    so.engine = physics::engineFromName(sc.engine);
    return sim::serve(l.config, l.robot, l.settings, so);
  });
}
