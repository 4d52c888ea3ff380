// Atomic writes, command-line parsers, progress, guardedMain, hashHex.

#include "pushgrasp/core/util.hpp"
#include "pushgrasp/core/orientation.hpp"

#include "test_helpers.hpp"

#include <catch2/catch.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>

using namespace pushgrasp::core;
namespace fs = std::filesystem;

namespace {


// captures std::cerr while alive
struct CaptureCerr {
  std::ostringstream out;
  std::streambuf* old;
  CaptureCerr() : old(std::cerr.rdbuf(out.rdbuf())) {}
  ~CaptureCerr() { std::cerr.rdbuf(old); }
};

std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST_CASE("writeFileAtomic writes, creates folders and leaves no temporary file", "[util]") {
  test::TempDir dir("core_util_");
  const fs::path file = dir.path / "a" / "b" / "out.bin";
  const std::string bytes("hello\0world", 11);
  writeFileAtomic(file, bytes);
  CHECK(readFile(file) == bytes);
  CHECK(entries(file.parent_path()) == std::vector<std::string>{"out.bin"});
  writeFileAtomic(file, "");
  CHECK(readFile(file).empty());
  CHECK(entries(file.parent_path()) == std::vector<std::string>{"out.bin"});
  CHECK((fs::status(file).permissions() & fs::perms::others_read) != fs::perms::none);
}

TEST_CASE("writeFileAtomic replaces the file atomically (rename, not rewrite in place)", "[util]") {
  test::TempDir dir("core_util_");
  const fs::path file = dir.path / "map.pgmap";
  writeFileAtomic(file, "old contents");
  // a reader that opened the old file keeps seeing the old, complete file
  const int fd = ::open(file.c_str(), O_RDONLY);
  REQUIRE(fd >= 0);
  writeFileAtomic(file, "new contents, longer");
  char buf[64] = {};
  const ssize_t n = ::pread(fd, buf, sizeof buf, 0);
  ::close(fd);
  CHECK(std::string(buf, static_cast<std::size_t>(n)) == "old contents");
  CHECK(readFile(file) == "new contents, longer");
  CHECK(entries(dir.path) == std::vector<std::string>{"map.pgmap"});
}

TEST_CASE("writeFileAtomic failures throw and clean up", "[util]") {
  test::TempDir dir("core_util_");
  fs::create_directories(dir.path / "target_is_a_folder");
  CHECK_THROWS_AS(writeFileAtomic(dir.path / "target_is_a_folder", "x"), std::runtime_error);
  // a parent that is a file
  writeFileAtomic(dir.path / "plain", "x");
  CHECK_THROWS_AS(writeFileAtomic(dir.path / "plain" / "child", "x"), std::runtime_error);
  CHECK(entries(dir.path) == std::vector<std::string>{"plain", "target_is_a_folder"});
}

TEST_CASE("readFile of a missing file names the file", "[util]") {
  CHECK_THROWS_WITH(readFile("/nonexistent/file.bin"), Catch::StartsWith("cannot read /nonexistent/file.bin: "));
  CHECK_THROWS_AS(readFile("/nonexistent/file.bin"), std::invalid_argument);
}

TEST_CASE("parseNumbers", "[util]") {
  CHECK(parseNumbers("1,2.5,-3e-2", "x") == std::vector<double>{1, 2.5, -0.03});
  CHECK(parseNumbers(" 4 , +5 ", "x") == std::vector<double>{4, 5});
  for (const char* bad : {"", "1,,2", "1,a", "nan", "1,inf", "1;2", "1 2", "0x", "1,2,"}) {
    INFO(bad);
    CHECK_THROWS_AS(parseNumbers(bad, "--goal"), std::invalid_argument);
  }
  CHECK_THROWS_WITH(parseNumbers("1,a", "--goal"), Catch::Contains("--goal") && Catch::Contains("'1,a'"));
}

TEST_CASE("parseOrientation: index or alpha:beta:gamma degrees", "[util]") {
  CHECK(parseOrientation("0") == 0);
  CHECK(parseOrientation("71") == 71);
  CHECK(parseOrientation(" 14 ") == 14);
  CHECK(parseOrientation("0:0:30") == 1);
  CHECK(parseOrientation("90:0:60") == 14);
  CHECK(parseOrientation("0:270:0") == 24);
  CHECK(parseOrientation("0:-90:0") == 24);
  CHECK(parseOrientation("180:0:330") == 47);
  CHECK(parseOrientation("0:0:44") == 1);   // snapped to 30
  CHECK(parseOrientation("0:0:-20") == 11);  // snapped to 330
  for (const char* bad : {"", "-1", "72", "1000", "abc", "1.5", "nan", "0:0", "0:0:0:0", "0:nan:0",
                          "a:b:c", "0:0:inf", "3x"}) {
    INFO(bad);
    CHECK_THROWS_AS(parseOrientation(bad), std::invalid_argument);
  }
  CHECK_THROWS_WITH(parseOrientation("72"), Catch::Contains("'72'"));
}

TEST_CASE("parsePose: X,Y,ORI", "[util]") {
  const ObjectPose p = parsePose("0.12,-0.05,13");
  CHECK(p.x == 0.12);
  CHECK(p.y == -0.05);
  CHECK(p.ori == 13);
  CHECK(parsePose("0.1,0.2,90:0:60") == ObjectPose{0.1, 0.2, 14});
  for (const char* bad : {"", "0.1,0.2", "0.1,0.2,3,4", "nan,0,0", "0,inf,0", "0,0,72", "0,0,-1",
                          "x,0,0", "0,0,abc", "0.1 0.2 3"}) {
    INFO(bad);
    CHECK_THROWS_AS(parsePose(bad), std::invalid_argument);
  }
  CHECK_THROWS_WITH(parsePose("nan,0,0"), Catch::Contains("'nan,0,0'"));
}

TEST_CASE("parseShard: K/N with 0 <= K < N", "[util]") {
  CHECK(parseShard("0/1").k == 0);
  CHECK(parseShard("0/1").n == 1);
  CHECK(parseShard("3/8").k == 3);
  CHECK(parseShard("3/8").n == 8);
  for (const char* bad : {"", "1", "1/1", "2/1", "-1/4", "1/0", "1/-2", "a/b", "1/2/3", "1.5/4", "1/4x", "nan/2"}) {
    INFO(bad);
    CHECK_THROWS_AS(parseShard(bad), std::invalid_argument);
  }
  CHECK_THROWS_WITH(parseShard("4/4"), Catch::Contains("'4/4'"));
}

TEST_CASE("creationUtime: now, or SOURCE_DATE_EPOCH seconds when set", "[util]") {
  const char* old = std::getenv("SOURCE_DATE_EPOCH");
  const std::string saved = old ? old : "";
  ::unsetenv("SOURCE_DATE_EPOCH");
  const auto now = std::chrono::duration_cast<std::chrono::microseconds>(
                       std::chrono::system_clock::now().time_since_epoch()).count();
  CHECK(std::llabs(creationUtime() - now) < 60 * 1000000LL);
  ::setenv("SOURCE_DATE_EPOCH", "1765000000", 1);
  CHECK(creationUtime() == 1765000000LL * 1000000);
  ::setenv("SOURCE_DATE_EPOCH", "0", 1);
  CHECK(creationUtime() == 0);
  for (const char* bad : {"soon", "-5", "1.5", "12x", " 12", "253402300800", "99999999999999999999"}) {
    INFO(bad);
    ::setenv("SOURCE_DATE_EPOCH", bad, 1);
    CHECK_THROWS_WITH(creationUtime(), Catch::Contains("SOURCE_DATE_EPOCH") && Catch::Contains(bad));
  }
  if (old) ::setenv("SOURCE_DATE_EPOCH", saved.c_str(), 1);
  else ::unsetenv("SOURCE_DATE_EPOCH");
}

TEST_CASE("guardedMain: exactly one error line and exit code 2", "[util]") {
  {
    CaptureCerr cap;
    CHECK(guardedMain([] { return 0; }) == 0);
    CHECK(guardedMain([] { return 1; }) == 1);
    CHECK(cap.out.str().empty());
  }
  {
    CaptureCerr cap;
    CHECK(guardedMain([]() -> int { throw std::invalid_argument("config/x.yaml: a: bad\nsecond line"); }) == 2);
    CHECK(cap.out.str() == "error: config/x.yaml: a: bad second line\n");
  }
  {
    CaptureCerr cap;
    CHECK(guardedMain([]() -> int { throw std::runtime_error("disk full"); }) == 2);
    CHECK(cap.out.str() == "error: disk full\n");
  }
  {
    CaptureCerr cap;
    CHECK(guardedMain([]() -> int { throw 42; }) == 2);
    CHECK(cap.out.str() == "error: unknown exception\n");
  }
}

TEST_CASE("Progress: a line per 10% without a terminal, one carriage-return bar with one", "[util]") {
  CaptureCerr cap;
  {
    Progress p("build", 100);
    for (int i = 0; i < 100; ++i) p.advance();
    p.finish();
    p.finish();  // idempotent
  }
  const std::string out = cap.out.str();
  if (::isatty(STDERR_FILENO)) {
    CHECK(out.find('\r') != std::string::npos);
    CHECK(std::count(out.begin(), out.end(), '\n') == 1);
    CHECK(out.find("100.0%") != std::string::npos);
  } else {
    CHECK(out.find('\r') == std::string::npos);
    CHECK(std::count(out.begin(), out.end(), '\n') == 10);
    CHECK(out.find("build:  10% (10/100)") != std::string::npos);
    CHECK(out.find("build: 100% (100/100)") != std::string::npos);
    CHECK(out.find("/s") != std::string::npos);
    CHECK(out.find("ETA") != std::string::npos);
  }
  // disabled: silent
  cap.out.str("");
  {
    Progress q("quiet", 10, false);
    q.advance(10);
  }
  CHECK(cap.out.str().empty());
}

TEST_CASE("Progress: advance is thread-safe", "[util]") {
  CaptureCerr cap;
  {
    Progress p("threads", 4000);
    std::vector<std::thread> ts;
    for (int t = 0; t < 4; ++t) {
      ts.emplace_back([&p] {
        for (int i = 0; i < 1000; ++i) p.advance();
      });
    }
    for (auto& t : ts) t.join();
  }  // the destructor finishes
  CHECK(cap.out.str().find("4000/4000") != std::string::npos);
}

TEST_CASE("hashHex is FNV-1a 64", "[util]") {
  CHECK(hashHex("") == "cbf29ce484222325");
  CHECK(hashHex("a") == "af63dc4c8601ec8c");
  CHECK(hashHex("foobar") == "85944171f73967e8");
  CHECK(hashHex("foobar").size() == 16);
}

// --- the checked file layer (issue 19, causes 2, 3, 4, 9) ------------------------------------------

namespace {

// runs f in a child process; returns its exit code (128 + signal when killed)
template <class F>
int inChild(F&& f) {
  std::cout.flush();
  std::cerr.flush();
  const pid_t pid = ::fork();
  if (pid == 0) {
    int code = 1;
    try {
      code = f();
    } catch (...) {
      code = 99;
    }
    std::_Exit(code);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

TEST_CASE("reads take regular files only, of known and bounded size", "[util][files]") {
  test::TempDir dir("core_files_");
  CHECK_THROWS_WITH(readFile("/dev/zero"), "cannot read /dev/zero: not a regular file (a device, FIFO or socket)");
  CHECK_THROWS_WITH(readFile(dir.path), Catch::EndsWith(": is a folder"));
  CHECK_THROWS_WITH(readFile(dir.path / "none"), Catch::EndsWith(": no such file"));
  // a FIFO without a writer: refused at once, never waited on
  const fs::path fifo = dir.path / "fifo";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  CHECK_THROWS_WITH(readFile(fifo), Catch::EndsWith("not a regular file (a device, FIFO or socket)"));
  // the size is known before anything is read
  const fs::path f = dir.write("ten", "0123456789");
  CHECK(readFile(f, 10) == "0123456789");
  CHECK_THROWS_WITH(readFile(f, 9), Catch::EndsWith("ten: 10 bytes, more than the limit of 9"));
  const ReadableFile rf(f);
  CHECK(rf.size() == 10);
  char buf[4] = {0, 0, 0, 0};
  CHECK(rf.readAt(8, buf, 4) == 2);
  CHECK(std::string(buf, 2) == "89");
}

TEST_CASE("writeFileAtomic never replaces a device, FIFO or folder", "[util][files]") {
  test::TempDir dir("core_files_");
  const fs::path fifo = dir.path / "fifo";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  CHECK_THROWS_WITH(writeFileAtomic(fifo, "x"), Catch::Contains("not a regular file"));
  CHECK(fs::is_fifo(fifo));
  CHECK_THROWS_WITH(writeFileAtomic("/dev/null", "x"), Catch::Contains("not a regular file"));
  CHECK(fs::is_character_file("/dev/null"));
  CHECK(entries(dir.path) == std::vector<std::string>{"fifo"});  // no temporary left
}

TEST_CASE("writeFileAtomic's temporary is not predictable and never followed through a link", "[util][files]") {
  test::TempDir dir("core_files_");
  const fs::path victim = dir.write("victim", "precious");
  const fs::path out = dir.path / "out.pgmap";
  // links planted at the names an earlier writer used (<out>.tmp<pid>) and at the hidden prefix
  fs::create_symlink(victim, dir.path / ("out.pgmap.tmp" + std::to_string(::getpid())));
  fs::create_symlink(victim, dir.path / (".out.pgmap.tmp." + std::to_string(::getpid())));
  writeFileAtomic(out, "new bytes");
  CHECK(readFile(victim) == "precious");
  CHECK(readFile(out) == "new bytes");
  CHECK(!fs::is_symlink(out));
}

TEST_CASE("temporaries of writers that died are removed, a live writer's are kept", "[util][files]") {
  test::TempDir dir("core_files_");
  const fs::path out = dir.path / "model.pgmodel";
  // a process that is gone: a child that has exited and been reaped
  const pid_t dead = ::fork();
  if (dead == 0) std::_Exit(0);
  ::waitpid(dead, nullptr, 0);
  const std::string d = std::to_string(dead), me = std::to_string(::getpid());
  dir.write(".model.pgmodel.tmp." + d + ".AbC123", "half");
  dir.write("model.pgmodel.tmp" + d, "half (older writer)");
  dir.write(".model.pgmodel.tmp." + me + ".XyZ789", "a live writer's");
  dir.write(".other.pgmodel.tmp." + d + ".AbC123", "another file's");
  writeFileAtomic(out, "whole");
  CHECK(entries(dir.path) == std::vector<std::string>{".model.pgmodel.tmp." + me + ".XyZ789",
                                                      ".other.pgmodel.tmp." + d + ".AbC123", "model.pgmodel"});
}

TEST_CASE("a write that fails (file-size limit) throws and leaves the old file whole", "[util][files]") {
  test::TempDir dir("core_files_");
  const fs::path out = dir.write("model", "the good old model");
  const int code = inChild([&] {
    ::signal(SIGXFSZ, SIG_IGN);
    rlimit lim{4096, 4096};
    ::setrlimit(RLIMIT_FSIZE, &lim);
    try {
      writeFileAtomic(out, std::string(100000, 'x'));
    } catch (const std::runtime_error& e) {
      return std::string(e.what()).find("cannot write") != std::string::npos ? 0 : 3;
    }
    return 4;  // reported success
  });
  CHECK(code == 0);
  CHECK(readFile(out) == "the good old model");
  CHECK(entries(dir.path) == std::vector<std::string>{"model"});
}

TEST_CASE("seeds and thread counts on the command line are parsed strictly", "[util][cli]") {
  CHECK(seedProblem("0").empty());
  CHECK(seedProblem("18446744073709551615").empty());
  for (const char* bad : {"-1", "1e23", "18446744073709551616", "+1", "1.5", "", " 1", "0x10"})
    CHECK_THAT(seedProblem(bad), Catch::StartsWith("seed: expected a whole number"));
  CHECK(threadsProblem("1").empty());
  CHECK(threadsProblem("1024").empty());
  for (const char* bad : {"-5", "0", "1025", "2.0", "", "1e3"})
    CHECK_THAT(threadsProblem(bad), Catch::StartsWith("threads: expected a whole number 1..1024"));
}
