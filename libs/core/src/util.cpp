// Atomic file writes, command-line parsers, the progress bar and the CLI error convention.

#include "pushgrasp/core/util.hpp"

#include "pushgrasp/core/orientation.hpp"

#include <Eigen/Core>

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace pushgrasp::core {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

// a whole token as a finite double
bool toDouble(std::string_view s, double& out) {
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const char* end = s.data() + s.size();
  const auto [p, ec] = std::from_chars(s.data(), end, out);
  return ec == std::errc() && p == end && std::isfinite(out);
}

// a whole token as an int
bool toInt(std::string_view s, int& out) {
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const char* end = s.data() + s.size();
  const auto [p, ec] = std::from_chars(s.data(), end, out);
  return ec == std::errc() && p == end;
}

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t k = s.find(sep, start);
    if (k == std::string_view::npos) {
      out.push_back(s.substr(start));
      return out;
    }
    out.push_back(s.substr(start, k - start));
    start = k + 1;
  }
}

void throwErrno(const std::string& what, const std::filesystem::path& p, int err) {
  throw std::runtime_error("cannot " + what + " " + p.string() + ": " + std::strerror(err));
}

std::string duration(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--";
  const long t = std::lround(s);
  char buf[32];
  if (t >= 3600) {
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
  }
  return buf;
}

}  // namespace

// --- files ---------------------------------------------------------------------------------------

namespace {

[[noreturn]] void readError(const std::filesystem::path& p, const std::string& why) {
  throw std::invalid_argument("cannot read " + p.string() + ": " + why);
}

// ".NAME.tmp." : the prefix of every temporary writeFileAtomic makes for NAME
std::string tempPrefix(const std::filesystem::path& path) {
  std::string name(".");  // (built by appends: GCC 12 -Wrestrict misfires on "." + string)
  name.append(path.filename().string()).append(".tmp.");
  return name;
}

bool processGone(long pid) {
  if (pid <= 0) return false;
  return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

// a leading decimal number of s (the PID in a temporary's name), -1 if none
long leadingPid(std::string_view s) {
  long v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && p != s.data() ? v : -1;
}

}  // namespace

ReadableFile::ReadableFile(const std::filesystem::path& path, std::uint64_t max_bytes) : path_(path) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer (it is refused below)
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK);
  if (fd_ < 0) {
    const int err = errno;
    readError(path, err == ENOENT ? std::string("no such file") : std::string(std::strerror(err)));
  }
  struct stat st {};
  if (::fstat(fd_, &st) != 0) {
    const int err = errno;
    ::close(fd_);
    readError(path, std::strerror(err));
  }
  std::string why;
  if (S_ISDIR(st.st_mode)) {
    why = "is a folder";
  } else if (!S_ISREG(st.st_mode)) {
    why = "not a regular file (a device, FIFO or socket)";
  } else if (static_cast<std::uint64_t>(st.st_size) > max_bytes) {
    why = std::to_string(st.st_size) + " bytes, more than the limit of " + std::to_string(max_bytes);
  }
  if (!why.empty()) {
    ::close(fd_);
    readError(path, why);
  }
  size_ = static_cast<std::uint64_t>(st.st_size);
}

ReadableFile::~ReadableFile() {
  if (fd_ >= 0) ::close(fd_);
}

std::size_t ReadableFile::readAt(std::uint64_t offset, char* out, std::size_t n) const {
  std::size_t got = 0;
  while (got < n) {
    const ssize_t r = ::pread(fd_, out + got, n - got, static_cast<off_t>(offset + got));
    if (r < 0) {
      if (errno == EINTR) continue;
      readError(path_, std::strerror(errno));
    }
    if (r == 0) break;  // end of file
    got += static_cast<std::size_t>(r);
  }
  return got;
}

std::string ReadableFile::readAll() const {
  std::string out(static_cast<std::size_t>(size_), '\0');
  out.resize(readAt(0, out.data(), out.size()));
  return out;
}

std::string readFile(const std::filesystem::path& path, std::uint64_t max_bytes) {
  return ReadableFile(path, max_bytes).readAll();
}

int removeStaleTemporaries(const std::filesystem::path& path) {
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  const std::string prefix = tempPrefix(path);
  // the LCM-log writer of earlier versions named its temporary NAME.tmpPID
  const std::string legacy = path.filename().string() + ".tmp";
  int removed = 0;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    long pid = -1;
    if (name.rfind(prefix, 0) == 0) {
      pid = leadingPid(std::string_view(name).substr(prefix.size()));
    } else if (name.rfind(legacy, 0) == 0) {
      const std::string_view rest = std::string_view(name).substr(legacy.size());
      if (!rest.empty() && rest.find_first_not_of("0123456789") == std::string_view::npos) pid = leadingPid(rest);
    }
    if (!processGone(pid)) continue;
    struct stat st {};
    if (::lstat(it->path().c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::unlink(it->path().c_str()) == 0) ++removed;
  }
  return removed;
}

void writeFileAtomic(const std::filesystem::path& path, std::string_view bytes) {
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create folder " + dir.string() + ": " + ec.message());
  // the target, if it exists, must be a regular file (or a link to one): never replace a device
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) throw std::runtime_error("cannot write " + path.string() + ": is a folder");
    if (!S_ISREG(st.st_mode)) {
      throw std::runtime_error("cannot write " + path.string() +
                               ": not a regular file (a device, FIFO or socket); it is left alone");
    }
  } else if (::lstat(path.c_str(), &st) == 0 && !S_ISLNK(st.st_mode)) {
    throwErrno("write", path, errno);
  }
  removeStaleTemporaries(path);
  // a unique temporary beside the target (mkstemp: O_CREAT | O_EXCL, never through a link)
  std::string tmpl = (dir / tempPrefix(path)).string();
  tmpl.append(std::to_string(::getpid())).append(".XXXXXX");
  const int fd = ::mkostemp(tmpl.data(), O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0) throwErrno("create a temporary file for", path, errno);
  const std::filesystem::path tmp(tmpl);
  auto fail = [&](const char* what) {
    const int err = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    throwErrno(what, path, err);
  };
  const char* p = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("write");
    }
    if (n == 0) {
      errno = EIO;
      fail("write");
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fchmod(fd, 0644) != 0) fail("set permissions of");
  if (::fsync(fd) != 0) fail("sync");
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throwErrno("close", path, err);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throwErrno("rename into", path, err);
  }
  // the rename itself is durable once the folder is synced
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    const int r = ::fsync(dfd);
    const int err = errno;
    ::close(dfd);
    if (r != 0 && err != EINVAL) throwErrno("sync the folder of", path, err);
  }
}

// --- parsers -------------------------------------------------------------------------------------

std::vector<double> parseNumbers(std::string_view text, std::string_view what) {
  std::vector<double> out;
  for (std::string_view tok : split(text, ',')) {
    double v = 0;
    if (!toDouble(tok, v)) {
      throw std::invalid_argument(std::string(what) +
                                  ": expected comma-separated finite numbers, got '" +
                                  std::string(text) + "'");
    }
    out.push_back(v);
  }
  return out;
}

int parseOrientation(std::string_view text) {
  const std::string t(text);
  if (text.find(':') != std::string_view::npos) {
    // alpha:beta:gamma in degrees, snapped to the nearest of table II
    const auto parts = split(text, ':');
    double a[3];
    bool ok = parts.size() == 3;
    for (std::size_t i = 0; ok && i < 3; ++i) ok = toDouble(parts[i], a[i]);
    if (!ok) {
      throw std::invalid_argument("orientation: expected an index 0..71 or alpha:beta:gamma in "
                                  "degrees, got '" + t + "'");
    }
    const double d = kPi / 180.0;
    return nearestOrientation(fixedXYZ({a[0] * d, a[1] * d, a[2] * d}));
  }
  int i = -1;
  if (!toInt(text, i) || i < 0 || i >= kNumOrientations) {
    throw std::invalid_argument("orientation: expected an index 0..71 or alpha:beta:gamma in "
                                "degrees, got '" + t + "'");
  }
  return i;
}

ObjectPose parsePose(std::string_view text) {
  const auto parts = split(text, ',');
  double x = 0, y = 0;
  if (parts.size() != 3 || !toDouble(parts[0], x) || !toDouble(parts[1], y)) {
    throw std::invalid_argument("pose: expected X,Y,ORI (metres in the table frame and an "
                                "orientation), got '" + std::string(text) + "'");
  }
  int ori = 0;
  try {
    ori = parseOrientation(parts[2]);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("pose '" + std::string(text) + "': " + e.what());
  }
  return {x, y, ori};
}

std::string seedProblem(const std::string& text) {
  std::uint64_t v = 0;
  const char* end = text.data() + text.size();
  const auto [p, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || text.front() == '-' || text.front() == '+' || ec != std::errc() || p != end)
    return "seed: expected a whole number 0.." + std::to_string(UINT64_MAX) + ", got '" + text + "'";
  return "";
}

std::string threadsProblem(const std::string& text) {
  int v = 0;
  const char* end = text.data() + text.size();
  const auto [p, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || text.front() == '+' || ec != std::errc() || p != end || v < 1 || v > 1024)
    return "threads: expected a whole number 1..1024, got '" + text + "'";
  return "";
}

Shard parseShard(std::string_view text) {
  const auto parts = split(text, '/');
  Shard s;
  if (parts.size() != 2 || !toInt(parts[0], s.k) || !toInt(parts[1], s.n) || s.n < 1 ||
      s.k < 0 || s.k >= s.n) {
    throw std::invalid_argument("shard: expected K/N with 0 <= K < N, got '" + std::string(text) +
                                "'");
  }
  return s;
}

// --- progress ------------------------------------------------------------------------------------

Progress::Progress(std::string label, std::int64_t total, bool enabled)
    : label_(std::move(label)),
      total_(total),
      enabled_(enabled),
      tty_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {
  last_decile_ = 0;  // the plain-line mode prints at 10%, 20%, ... and a final line
  if (enabled_ && tty_) draw(false);
}

Progress::~Progress() {
  try {
    finish();
  } catch (...) {
  }
}

void Progress::advance(std::int64_t n) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  done_ += n;
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (tty_) {
    if (now - last_draw_ >= std::chrono::milliseconds(100)) draw(false);
  } else if (total_ > 0) {
    const int decile = static_cast<int>(std::min<std::int64_t>(10, 10 * done_ / total_));
    if (decile > last_decile_ && decile < 10) draw(false);
  }
}

void Progress::finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  finished_ = true;
  if (enabled_) draw(true);
}

void Progress::draw(bool final) {
  // caller holds mutex_
  const auto now = std::chrono::steady_clock::now();
  last_draw_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0 ? static_cast<double>(done_) / elapsed : 0.0;
  const double frac =
      total_ > 0 ? std::clamp(static_cast<double>(done_) / static_cast<double>(total_), 0.0, 1.0)
                 : (final ? 1.0 : 0.0);
  const double eta =
      final ? 0.0 : (rate > 0 && total_ > 0 ? static_cast<double>(total_ - done_) / rate : -1.0);
  char buf[256];
  if (tty_) {
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(frac * kWidth);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.append(static_cast<std::size_t>(kWidth - filled), '.');
    std::snprintf(buf, sizeof buf, "\r%s [%s] %5.1f%% %lld/%lld %.1f/s %s %s\x1b[K", label_.c_str(),
                  bar.c_str(), 100.0 * frac, static_cast<long long>(done_),
                  static_cast<long long>(total_), rate, final ? "took" : "ETA",
                  duration(final ? elapsed : eta).c_str());
    std::cerr << buf;
    if (final) std::cerr << '\n';
    std::cerr.flush();
  } else {
    last_decile_ = static_cast<int>(frac * 10);
    std::snprintf(buf, sizeof buf, "%s: %3.0f%% (%lld/%lld) %.1f/s %s %s\n", label_.c_str(),
                  100.0 * frac, static_cast<long long>(done_), static_cast<long long>(total_), rate,
                  final ? "took" : "ETA", duration(final ? elapsed : eta).c_str());
    std::cerr << buf;
    std::cerr.flush();
  }
}

// --- CLI -----------------------------------------------------------------------------------------

int guardedMain(const std::function<int()>& body) {
  auto report = [](std::string what) {
    for (char& ch : what) {
      if (ch == '\n' || ch == '\r') ch = ' ';
    }
    if (what.empty()) what = "unknown error";
    std::cout.flush();
    std::cerr << "error: " << what << '\n';
    std::cerr.flush();
    return 2;
  };
  try {
    return body();
  } catch (const std::exception& e) {
    return report(e.what());
  } catch (...) {
    return report("unknown exception");
  }
}

std::string hashHex(std::string_view bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

std::int64_t creationUtime() {
  if (const char* epoch = std::getenv("SOURCE_DATE_EPOCH"); epoch && *epoch) {
    std::int64_t s = 0;
    const char* end = epoch + std::strlen(epoch);
    const auto [p, ec] = std::from_chars(epoch, end, s);
    // seconds since the epoch, up to the year 9999
    if (ec != std::errc() || p != end || s < 0 || s > 253402300799)
      throw std::invalid_argument(std::string("SOURCE_DATE_EPOCH: expected seconds since the epoch, got '") + epoch + "'");
    return s * 1000000;
  }
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace pushgrasp::core
