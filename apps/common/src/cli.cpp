#include "pushgrasp/app/cli.hpp"

#include "pushgrasp/core/config.hpp"
#include "pushgrasp/core/util.hpp"
#include "pushgrasp/messaging/bus.hpp"

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace pushgrasp::app {

std::filesystem::path GlobalOptions::configPath() const {
  return config.empty() ? core::defaultConfigPath() : std::filesystem::path(config);
}

std::string GlobalOptions::lcmUrl() const { return lcm_url.empty() ? messaging::defaultLcmUrl() : lcm_url; }

void addGlobalOptions(CLI::App& app, GlobalOptions& g, const std::string& engine_help) {
  app.fallthrough();  // inherited by the subcommands added after this: they hand these up
  auto* group = app.add_option_group("Global options (before or after the subcommand)");
  group->add_option("--config", g.config, "top-level config file ($PUSHGRASP_CONFIG, else the installed or "
                                          "checkout's config/pushgrasp.yaml)")
      ->default_str(core::defaultConfigPath().string());
  group->add_flag("--json", g.json, "print the result as JSON on stdout");
  group->add_flag("--quiet,--no-progress", g.quiet, "no progress bar (--no-progress: the same)");
  group->add_option("--lcm-url", g.lcm_url, "LCM URL, ttl=0 only (default: $PUSHGRASP_LCM_URL or "
                                            "udpm://239.255.76.67:7667?ttl=0)");
  if (!engine_help.empty()) group->add_option("--engine", g.engine, engine_help);
  group->add_option_function<std::string>(
          "--seed",
          [&g](const std::string& text) {
            if (const auto problem = core::seedProblem(text); !problem.empty())
              throw std::invalid_argument("--seed: " + problem.substr(problem.find(':') + 2));
            g.seed = std::stoull(text);
          },
          "random seed, a whole number >= 0 (same seed, same output)")
      ->type_name("UINT");
}

std::string flagError(const std::string& flag, const std::string& value, const std::string& what) {
  std::string reason = what;
  // "rule 'best': expected ..." / "planner.rule: expected ..., got 'best'": the flag names it now
  if (const auto q = reason.find("'" + value + "': "); q != std::string::npos && q < 48)
    reason = reason.substr(q + value.size() + 4);
  else if (const auto c = reason.find(": "); c != std::string::npos && c < 48 && reason.find(' ') > c)
    reason = reason.substr(c + 2);  // one word ("pose", "planner.rule") before the colon
  return flag + " '" + value + "': " + reason;
}

std::string globalOptionsHelp(bool engine) {
  return "Global options, before or after the subcommand: --config FILE (default " + core::defaultConfigPath().string() +
         "), --json, --quiet (--no-progress), --lcm-url URL, " + (engine ? "--engine bullet|ode, " : "") +
         "--seed N (see the app's --help).";
}

namespace {

/// The first word of argv that is neither an option nor the value of one of the app's own
/// options: the subcommand the user meant.
std::string firstWord(CLI::App& app, int argc, const char* const* argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--") return "";
    if (a.rfind("-", 0) == 0) {
      if (a.find('=') != std::string::npos) continue;
      const CLI::Option* opt = app.get_option_no_throw(a);
      if (!opt) {
        for (const auto* group : app.get_subcommands([](const CLI::App* s) { return s->get_name().empty(); }))
          if ((opt = group->get_option_no_throw(a)) != nullptr) break;
      }
      if (opt && opt->get_items_expected_max() != 0 && i + 1 < argc) ++i;  // its value (a flag has none)
      continue;
    }
    return a;
  }
  return "";
}

/// "--threads: threads: expected ..." (CLI11 naming the flag, then the check naming the value
/// again) -> "--threads: expected ...".
std::string withoutRepeatedName(const std::string& what) {
  if (what.rfind("--", 0) != 0) return what;
  const auto c = what.find(": ");
  if (c == std::string::npos) return what;
  const std::string name = what.substr(2, c - 2);
  std::string again = name;
  std::replace(again.begin(), again.end(), '-', '_');
  for (const std::string& n : {name, again})
    if (what.compare(c + 2, n.size() + 2, n + ": ") == 0) return what.substr(0, c + 2) + what.substr(c + 4 + n.size());
  return what;
}

}  // namespace

std::optional<int> parseCommandLine(CLI::App& app, int argc, const char* const* argv) {
  std::vector<std::string> names;
  for (const auto* s : app.get_subcommands([](const CLI::App* s) { return !s->get_name().empty(); }))
    names.push_back(s->get_name());
  // every subcommand's --help names the global options (unless its footer already explains them)
  const bool engine = app.get_option_no_throw("--engine") != nullptr;
  for (auto* s : app.get_subcommands([](const CLI::App* s) { return !s->get_name().empty(); })) {
    const std::string footer = s->get_footer();
    if (footer.find("Global options") == std::string::npos)
      s->footer(footer + (footer.empty() || footer.back() == '\n' ? "" : "\n") + globalOptionsHelp(engine));
  }
  const std::string word = firstWord(app, argc, argv);
  if (!word.empty() && !names.empty() && std::find(names.begin(), names.end(), word) == names.end()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown subcommand '" + word + "' (try: " + list + ")");
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::RequiredError& e) {
    if (app.get_subcommands().empty() && !names.empty()) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      throw std::invalid_argument("a subcommand is needed: " + list + " (try --help)");
    }
    throw std::invalid_argument(e.what());
  } catch (const CLI::ParseError& e) {
    throw std::invalid_argument(withoutRepeatedName(e.what()));  // one `error:` line, exit 2
  }
  return std::nullopt;
}

}  // namespace pushgrasp::app
