#pragma once
// One command-line convention for every pushgrasp app (CLI11): the global options, accepted
// before or after the subcommand, and the parse that turns every mistake into one `error:` line.

#include <CLI/CLI.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

namespace pushgrasp::app {

/// The options every command of an app accepts, before or after its subcommand
/// (`pushgrasp-plan --json solve ...` and `pushgrasp-plan solve ... --json` are one command).
struct GlobalOptions {
  std::string config;                 ///< --config FILE; empty: core::defaultConfigPath()
  bool json = false;                  ///< --json: the result as JSON on stdout
  bool quiet = false;                 ///< --quiet (alias --no-progress): no progress bar
  std::string lcm_url;                ///< --lcm-url URL; empty: $PUSHGRASP_LCM_URL or the default
  std::string engine;                 ///< --engine bullet|ode; empty: the command's default
  std::optional<std::uint64_t> seed;  ///< --seed N (a whole number >= 0); unset: the command's default

  /// --config, or the default top-level config.
  std::filesystem::path configPath() const;
  /// --lcm-url, or messaging's default ($PUSHGRASP_LCM_URL, else the project's ttl=0 URL).
  std::string lcmUrl() const;
  /// --seed, or `fallback`.
  std::uint64_t seedOr(std::uint64_t fallback) const { return seed ? *seed : fallback; }
};

/// Adds the global options to `app` (the top level, before any subcommand is added) and lets
/// every subcommand added afterwards hand them up, so they are accepted on either side of the
/// subcommand. `engine_help` empty: the app has no --engine.
void addGlobalOptions(CLI::App& app, GlobalOptions& g, const std::string& engine_help = "");

/// Parses the command line. Returns an exit code to return at once (--help: 0), or nothing to
/// go on. Throws std::invalid_argument (one `error:` line, exit 2 through core::guardedMain) for
/// an unknown subcommand (named, with the app's subcommands), an unknown option or a bad value
/// (named by its flag).
std::optional<int> parseCommandLine(CLI::App& app, int argc, const char* const* argv);

/// "FLAG 'VALUE': REASON", with the library's own naming of the value ("rule 'best': ",
/// "planner.rule: ") dropped from `what`.
std::string flagError(const std::string& flag, const std::string& value, const std::string& what);

/// `parse(value)`, with a bad value (std::invalid_argument) reported as the flag's:
/// "--rule 'best': expected paper | ours | ..." rather than the library's own name for it.
template <class F>
auto fromFlag(const std::string& flag, const std::string& value, F&& parse) -> decltype(parse(value)) {
  try {
    return parse(value);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(flagError(flag, value, e.what()));
  }
}

/// The line a subcommand's footer carries about the global options.
std::string globalOptionsHelp(bool engine);

}  // namespace pushgrasp::app
