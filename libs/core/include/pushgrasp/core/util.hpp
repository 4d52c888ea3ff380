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

// --- the checked file layer ---------------------------------------------------------------------
// Every file the project reads or writes goes through these. Reads: regular files only (a
// device, FIFO, socket or folder is refused without blocking), size known before reading and
// bounded. Writes: a temporary created with mkstemp + O_NOFOLLOW in the target's folder
// (`.NAME.tmp.PID.XXXXXX`), every result checked (write, fsync, close), renamed over the target
// only on success, the folder fsynced; a target that exists and is not a regular file is refused;
// temporaries left by writers that died (their PID is gone) are removed.

/// The default bound of readFile (a map of the iCub is about 1 MB).
inline constexpr std::uint64_t kMaxReadBytes = 256ull << 20;

/// An open regular file of known size (read-only). Throws std::invalid_argument naming the file:
/// "cannot read FILE: no such file", "...: is a folder", "...: not a regular file (a device, FIFO
/// or socket)", "...: N bytes, more than the limit of M".
class ReadableFile {
 public:
  ReadableFile(const std::filesystem::path& path, std::uint64_t max_bytes = kMaxReadBytes);
  ~ReadableFile();
  ReadableFile(const ReadableFile&) = delete;
  ReadableFile& operator=(const ReadableFile&) = delete;
  std::uint64_t size() const { return size_; }
  const std::filesystem::path& path() const { return path_; }
  /// Reads up to n bytes at offset (fewer only at the end of the file). Throws on a read error.
  std::size_t readAt(std::uint64_t offset, char* out, std::size_t n) const;
  /// The whole file (size() bytes, or fewer if it shrank meanwhile).
  std::string readAll() const;

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  std::uint64_t size_ = 0;
};

/// Writes `bytes` to `path` atomically as described above. Creates parent folders. Throws
/// std::runtime_error ("cannot write FILE: reason"); the previous file is then untouched.
void writeFileAtomic(const std::filesystem::path& path, std::string_view bytes);
/// Reads a whole regular file of at most max_bytes. Throws std::invalid_argument
/// ("cannot read FILE: reason").
std::string readFile(const std::filesystem::path& path, std::uint64_t max_bytes = kMaxReadBytes);
/// Removes the temporaries writeFileAtomic left for `path` when their writer's process is gone;
/// returns how many were removed (writeFileAtomic calls it before each write).
int removeStaleTemporaries(const std::filesystem::path& path);

/// "a,b,c" -> numbers; every one finite. Throws std::invalid_argument naming `what` and the text.
std::vector<double> parseNumbers(std::string_view text, std::string_view what);
/// An orientation: an index 0..71, or "alpha:beta:gamma" in degrees snapped to the nearest of
/// the 72 (table II). Throws std::invalid_argument.
int parseOrientation(std::string_view text);
/// "X,Y,ORI": metres in the table frame and an orientation as parseOrientation takes it.
ObjectPose parsePose(std::string_view text);
/// Command-line checks for CLI11's `->check(...)`: "" when `text` is fine, else why not.
/// A seed is a plain decimal integer 0..2^64-1 (no sign, exponent or fraction: "-1" and "1e23"
/// are refused, never wrapped); a thread count a decimal integer 1..1024.
std::string seedProblem(const std::string& text);
std::string threadsProblem(const std::string& text);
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

/// CPU time of the calling thread, seconds (CLOCK_THREAD_CPUTIME_ID): what a benchmark measured
/// on one core spends, whatever else shares the machine.
double threadCpuSeconds();

/// FNV-1a 64 hash of bytes as 16 hex digits (provenance of configs and URDFs).
std::string hashHex(std::string_view bytes);

}  // namespace pushgrasp::core
