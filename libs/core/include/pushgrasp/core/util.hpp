#pragma once
// Small shared pieces for apps and libraries: atomic file writes, text parsers for the
// command line, a progress bar, and the error convention of every CLI.

#include "pushgrasp/core/grid.hpp"

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

namespace pushgrasp::core {

/// Writes `bytes` to `path` through a temporary file in the same folder and a rename, so a
/// reader never sees a half-written file. Creates parent folders. Throws std::runtime_error.
void writeFileAtomic(const std::filesystem::path& path, std::string_view bytes);
/// Reads a whole file. Throws std::invalid_argument ("cannot read FILE: reason").
std::string readFile(const std::filesystem::path& path);

/// "a,b,c" -> numbers; every one finite. Throws std::invalid_argument naming `what` and the text.
std::vector<double> parseNumbers(std::string_view text, std::string_view what);
/// An orientation: an index 0..71, or "alpha:beta:gamma" in degrees snapped to the nearest of
/// the 72 (table II). Throws std::invalid_argument.
int parseOrientation(std::string_view text);
/// "X,Y,ORI": metres in the table frame and an orientation as parseOrientation takes it.
ObjectPose parsePose(std::string_view text);
/// "K/N" with 0 <= K < N. Throws std::invalid_argument.
struct Shard {
  int k = 0;
  int n = 1;
};
Shard parseShard(std::string_view text);

/// Progress on stderr with percentage, rate/s and ETA: a single-line \r bar when stderr is a
/// terminal, otherwise one line per 10% and a final line. `enabled = false` makes it silent.
/// Thread-safe `advance`; the destructor calls finish().
class Progress {
 public:
  Progress(std::string label, std::int64_t total, bool enabled = true);
  ~Progress();
  void advance(std::int64_t n = 1);
  void finish();

 private:
  void draw(bool final);
  std::string label_;
  std::int64_t total_, done_ = 0;
  bool enabled_, tty_, finished_ = false;
  int last_decile_ = -1;
  std::chrono::steady_clock::time_point start_, last_draw_;
  std::mutex mutex_;
};

/// Runs a CLI body: std::invalid_argument and other exceptions become one line
/// "error: <what>" on stderr and exit code 2. The body returns 0 (done) or 1 (task failed).
int guardedMain(const std::function<int()>& body);

/// The creation time stamped into written files and their provenance, in microseconds since
/// the epoch: now, or $SOURCE_DATE_EPOCH (seconds; the reproducible-builds convention) when it is
/// set, so that shards made on many machines and a one-machine run write the same bytes.
/// Throws std::invalid_argument when SOURCE_DATE_EPOCH is not a number of seconds.
std::int64_t creationUtime();

/// FNV-1a 64 hash of bytes as 16 hex digits (provenance of configs and URDFs).
std::string hashHex(std::string_view bytes);

}  // namespace pushgrasp::core
