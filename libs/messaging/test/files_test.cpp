#include "pushgrasp/messaging/files.hpp"

#include "pushgrasp/messaging/channels.hpp"
#include "pushgrasp/messaging/convert.hpp"
#include "pushgrasp/messaging/log_file.hpp"

#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <iostream>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace pushgrasp;

namespace {

fs::path tempDir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("pushgrasp-messaging-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Runs `write` in a forked child under a file-size limit of `limit_bytes` (SIGXFSZ ignored, so the
// write fails with EFBIG): 0 when it threw std::runtime_error, 3 when it threw anything else, 4
// when it claimed success.
int exitOfWriteUnderFileLimit(std::size_t limit_bytes, const std::function<void()>& write) {
  std::cout.flush();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    rlimit lim{static_cast<rlim_t>(limit_bytes), static_cast<rlim_t>(limit_bytes)};
    ::setrlimit(RLIMIT_FSIZE, &lim);
    try {
      write();
    } catch (const std::runtime_error&) {
      std::_Exit(0);
    } catch (...) {
      std::_Exit(3);
    }
    std::_Exit(4);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

reachability::ReachMap smallMap() {
  reachability::ReachMap map = reachability::ReachMap::empty(3, 2, 2, 0.03, Eigen::Vector3d(0, 0, 0));
  for (std::size_t i = 0; i < map.push.size(); i += 7) map.push[i] = 1;
  for (std::size_t i = 0; i < map.grasp.size(); i += 5) map.grasp[i] = 1;
  map.provenance.robot = "test-arm";
  map.provenance.urdf_hash = "0123";
  return map;
}

std::string slurp(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace

TEST_CASE("a reach map survives a file round trip", "[messaging][files]") {
  const fs::path dir = tempDir("map");
  const reachability::ReachMap map = smallMap();
  messaging::saveReachMap(dir / "m.pgmap", map);
  const reachability::ReachMap back = messaging::loadReachMap(dir / "m.pgmap");
  CHECK(back.nx == 3);
  CHECK(back.ny == 2);
  CHECK(back.nz == 2);
  CHECK(back.push == map.push);
  CHECK(back.grasp == map.grasp);
  CHECK(back.provenance.robot == "test-arm");
  // the write left no temporary file behind
  int files = 0;
  for (auto& e : fs::directory_iterator(dir)) { (void)e; ++files; }
  CHECK(files == 1);
  std::string channel;
  messaging::readMessageFile(dir / "m.pgmap", &channel);
  CHECK(channel == messaging::kChannelReachMap);
}

TEST_CASE("models survive a file round trip, push and grasp sections", "[messaging][files]") {
  const fs::path dir = tempDir("model");
  const core::ObjectDims dims = core::canonicalDims(0.03, 0.03, 0.10);
  learning::PushModel push(dims, 0.03, 0.01);
  push.add(36, 0, 1, 36, 3);
  push.add(36, 0, 4, 36, 2);
  push.add(12 + 5, 3, 7, 14, 1.5);  // yaw 5 steps: stored in the canonical row of 12
  push.provenance.engine = "bullet";
  push.provenance.seed = 42;
  learning::GraspModel grasp(dims, 0.03, 1, 1);
  grasp.add(0, 2, 1, true, 4);
  grasp.add(0, 2, 1, false, 1);
  messaging::saveModels(dir / "ssl.pgmodel", &push, &grasp);
  const learning::PushModel p2 = messaging::loadPushModel(dir / "ssl.pgmodel");
  const learning::GraspModel g2 = messaging::loadGraspModel(dir / "ssl.pgmodel");
  CHECK(p2.parts() == 14);
  CHECK(p2.trials(36, 0) == Approx(5));
  CHECK(p2.trials(12, 3) == Approx(1.5));
  CHECK(p2.probability(36, 0, 1, 36) == Approx(push.probability(36, 0, 1, 36)));
  CHECK(p2.priorAlpha() == Approx(0.01));
  CHECK(p2.provenance.engine == "bullet");
  CHECK(p2.provenance.seed == 42);
  CHECK(g2.trials(0, 2, 1) == Approx(5));
  CHECK(g2.probability(0, 2, 1) == Approx(grasp.probability(0, 2, 1)));

  messaging::savePushModel(dir / "push-only.pgmodel", push);
  CHECK_THROWS_WITH(messaging::loadGraspModel(dir / "push-only.pgmodel"),
                    Catch::Contains("holds no grasp model"));
}

TEST_CASE("a plan survives a file round trip", "[messaging][files]") {
  const fs::path dir = tempDir("plan");
  planning::Plan plan;
  plan.request_id = 7;
  plan.seed = 99;
  plan.status = planning::PlanStatus::Solved;
  plan.start = {0.20, 0.10, 38};
  plan.goal = {0.10, 0.20, 60};
  plan.final_pose = {0.11, 0.19, 60};
  planning::PlanAction a;
  a.part = 3;
  a.gripper_roll = 2;
  a.gripper_ori = 17;
  a.gripper_world_ori = 40;
  a.gripper_position_W = {0.2, 0.1, 0.015};
  a.push_direction_W = {1, 0, 0};
  a.before = plan.start;
  a.expected = plan.final_pose;
  a.probability = 0.25;
  plan.actions = {a};
  plan.tree = {{plan.start, -1}, {plan.final_pose, 0}};
  plan.path_nodes = {0, 1};
  plan.targets = 4;
  plan.cost = 0.75;
  plan.success_probability = 0.25;
  messaging::savePlan(dir / "p.pgplan", plan);
  const planning::Plan back = messaging::loadPlan(dir / "p.pgplan");
  CHECK(back.request_id == 7);
  CHECK(back.seed == 99);
  CHECK(back.status == planning::PlanStatus::Solved);
  REQUIRE(back.actions.size() == 1);
  CHECK(back.actions[0].part == 3);
  CHECK(back.actions[0].gripper_world_ori == 40);
  CHECK(back.actions[0].expected == plan.final_pose);
  CHECK(back.tree.size() == 2);
  CHECK(back.tree[1].parent == 0);
  CHECK(back.path_nodes == plan.path_nodes);
}

TEST_CASE("missing, truncated, corrupt and wrong-type files are refused by name", "[messaging][files]") {
  const fs::path dir = tempDir("bad");
  CHECK_THROWS_WITH(messaging::loadReachMap(dir / "nope.pgmap"), Catch::Contains("nope.pgmap: no such file"));

  messaging::saveReachMap(dir / "good.pgmap", smallMap());
  const std::string bytes = slurp(dir / "good.pgmap");
  for (std::size_t cut : {std::size_t{3}, bytes.size() / 2, bytes.size() - 1}) {
    std::ofstream(dir / "cut.pgmap", std::ios::binary) << bytes.substr(0, cut);
    CHECK_THROWS_AS(messaging::loadReachMap(dir / "cut.pgmap"), std::invalid_argument);
  }
  // the payload starts after the event header (28 bytes) and the channel name: flip its fingerprint
  std::string flipped = bytes;
  flipped[28 + std::string(messaging::kChannelReachMap).size() + 3] ^= 0x7f;
  std::ofstream(dir / "flip.pgmap", std::ios::binary) << flipped;
  CHECK_THROWS_AS(messaging::loadReachMap(dir / "flip.pgmap"), std::invalid_argument);

  std::ofstream(dir / "text.pgmap") << "this is not an LCM log\n";
  CHECK_THROWS_AS(messaging::loadReachMap(dir / "text.pgmap"), std::invalid_argument);

  // a reach map is not a plan
  CHECK_THROWS_WITH(messaging::loadPlan(dir / "good.pgmap"), Catch::Contains("not a plan_t"));
}

TEST_CASE("messages with impossible contents are refused", "[messaging][convert]") {
  pushgrasp::reach_map_t m = messaging::toMsg(smallMap());
  m.num_bytes = 3;
  m.push_bits.resize(3);
  m.grasp_bits.resize(3);
  CHECK_THROWS_WITH(messaging::fromMsg(m), Catch::Contains("num_bytes"));

  pushgrasp::object_pose_t p{};
  p.x = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(messaging::fromMsg(p), Catch::Contains("object_pose_t.x"));
  p.x = 0.1;
  p.ori = 72;
  CHECK_THROWS_WITH(messaging::fromMsg(p), Catch::Contains("object_pose_t.ori"));

  pushgrasp::object_spec_t s{};
  s.dims[0] = 0.03;
  s.dims[1] = 0.10;
  s.dims[2] = 0.03;
  s.mass = 0.1;
  s.friction = 0.5;
  s.class_name = "SSL";
  const core::ObjectSpec spec = messaging::fromMsg(s);
  CHECK(spec.cls == core::ObjectClass::SSL);
  CHECK(spec.dims.z == Approx(0.10));
  s.class_name = "LLL";
  CHECK_THROWS_WITH(messaging::fromMsg(s), Catch::Contains("does not match dims"));
  s.class_name = "";
  s.mass = -1;
  CHECK_THROWS_WITH(messaging::fromMsg(s), Catch::Contains("mass"));
}

// --- the checked file layer (issue 19, causes 1, 2, 3, 5) ------------------------------------------

namespace {

std::string event(const std::string& channel, const std::string& data, std::int64_t n = 0) {
  messaging::LogEvent ev;
  ev.eventnum = n;
  ev.timestamp = 1000 + n;
  ev.channel = channel;
  ev.data = data;
  return messaging::encodeLogEvent(ev);
}

void putBE32(std::string& b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + i] = static_cast<char>((v >> (24 - 8 * i)) & 0xff);
}

}  // namespace

TEST_CASE("an LCM log written here is read back by liblcm's format, event by event", "[messaging][files]") {
  const fs::path dir = tempDir("log");
  std::string bytes;
  for (int i = 0; i < 5; ++i) bytes += event("CH" + std::to_string(i), std::string(static_cast<std::size_t>(i * 7), 'a' + i), i);
  core::writeFileAtomic(dir / "five.lcmlog", bytes);
  messaging::LogReader r(dir / "five.lcmlog");
  messaging::LogEvent ev;
  for (int i = 0; i < 5; ++i) {
    REQUIRE(r.next(ev) == messaging::LogReader::Next::Event);
    CHECK(ev.channel == "CH" + std::to_string(i));
    CHECK(ev.data.size() == static_cast<std::size_t>(i * 7));
    CHECK(ev.eventnum == i);
  }
  CHECK(r.next(ev) == messaging::LogReader::Next::End);
  CHECK(r.damaged() == 0);
  CHECK_FALSE(r.truncated());
}

TEST_CASE("a damaged header is skipped to the next sync word and counted, a cut-short tail is counted", "[messaging][files]") {
  const fs::path dir = tempDir("resync");
  std::vector<std::size_t> starts;
  std::string bytes;
  for (int i = 0; i < 14; ++i) {
    starts.push_back(bytes.size());
    bytes += event("PUSHGRASP_ACTION_OUTCOME", std::string(40, static_cast<char>(i)), i);
  }
  // one flipped bit in entry 2's sync word
  std::string flipped = bytes;
  flipped[starts[1]] ^= 0x01;
  core::writeFileAtomic(dir / "flip.lcmlog", flipped);
  messaging::LogReader r(dir / "flip.lcmlog");
  messaging::LogEvent ev;
  int n = 0;
  while (r.next(ev) == messaging::LogReader::Next::Event) ++n;
  CHECK(n == 13);
  CHECK(r.damaged() == 1);
  CHECK(r.skippedBytes() == starts[2] - starts[1]);
  // strict reading (a message file) refuses it instead, naming the byte
  messaging::LogReader strict(dir / "flip.lcmlog");
  REQUIRE(strict.next(ev, false) == messaging::LogReader::Next::Event);
  CHECK_THROWS_WITH(strict.next(ev, false), Catch::Contains("corrupt LCM log at byte " + std::to_string(starts[1])));
  // the last entry cut short
  core::writeFileAtomic(dir / "cut.lcmlog", bytes.substr(0, bytes.size() - 10));
  messaging::LogReader c(dir / "cut.lcmlog");
  n = 0;
  while (c.next(ev) == messaging::LogReader::Next::Event) ++n;
  CHECK(n == 13);
  CHECK(c.truncated());
  CHECK(c.damaged() == 0);
}

TEST_CASE("a log event claiming 2 GB is refused from the file's size, before any allocation", "[messaging][files]") {
  const fs::path dir = tempDir("claim");
  for (const std::uint32_t claim : {0x7fffffffu, 0x7ffffff0u, 0x80000000u, 0xffffffffu}) {
    std::string bytes = event(messaging::kChannelReachMap, std::string(64, '\0'));
    putBE32(bytes, 24, claim);  // the data length
    core::writeFileAtomic(dir / "huge.pgmap", bytes);
    CHECK_THROWS_WITH(messaging::loadReachMap(dir / "huge.pgmap"), Catch::Contains("huge.pgmap"));
    putBE32(bytes, 24, 64);
    putBE32(bytes, 20, claim);  // the channel length
    core::writeFileAtomic(dir / "huge.pgmap", bytes);
    CHECK_THROWS_WITH(messaging::loadReachMap(dir / "huge.pgmap"), Catch::Contains("huge.pgmap"));
  }
}

TEST_CASE("a map is not written over a FIFO or device, a failed write keeps the old map", "[messaging][files]") {
  const fs::path dir = tempDir("special");
  const fs::path fifo = dir / "fifo.pgmap";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  CHECK_THROWS_WITH(messaging::saveReachMap(fifo, smallMap()), Catch::Contains("not a regular file"));
  CHECK(fs::is_fifo(fifo));
  CHECK_THROWS_AS(messaging::loadReachMap(fifo), std::invalid_argument);  // and never blocks
  CHECK_THROWS_WITH(messaging::saveReachMap("/dev/null", smallMap()), Catch::Contains("not a regular file"));
  CHECK(fs::is_character_file("/dev/null"));
  // under a file-size limit the write fails: the learner's old model stays whole
  const fs::path good = dir / "good.pgmap";
  messaging::saveReachMap(good, smallMap());
  const std::string before = slurp(good);
  reachability::ReachMap big = reachability::ReachMap::ubiquitous(10, 10, 6, 0.03, Eigen::Vector3d::Zero());
  CHECK(exitOfWriteUnderFileLimit(before.size() + 100, [&] { messaging::saveReachMap(good, big); }) == 0);
  CHECK(slurp(good) == before);
  int files = 0;
  for (auto& e : fs::directory_iterator(dir)) {
    (void)e;
    ++files;
  }
  CHECK(files == 2);  // fifo and good: no temporary left
}

namespace {

messaging::LogEvent outcomeEvent(int i) {
  messaging::LogEvent ev;
  ev.timestamp = 1000 + i;
  ev.channel = messaging::kChannelActionOutcome;
  ev.data = std::string(40 + i, static_cast<char>('a' + i));
  return ev;
}

std::vector<messaging::LogEvent> readAll(const fs::path& file) {
  messaging::LogReader r(file);
  std::vector<messaging::LogEvent> out;
  messaging::LogEvent ev;
  while (r.next(ev, false) == messaging::LogReader::Next::Event) out.push_back(ev);
  return out;
}

}  // namespace

TEST_CASE("the experience appender adds whole events, numbered on across reopenings", "[messaging][files]") {
  const fs::path dir = tempDir("append");
  const fs::path file = dir / "sub" / "experience.lcmlog";
  {
    messaging::LogAppender a(file);
    CHECK(a.eventsAtOpen() == 0);
    for (int i = 0; i < 3; ++i) a.append(outcomeEvent(i));
  }
  {
    messaging::LogAppender a(file);
    CHECK(a.eventsAtOpen() == 3);
    for (int i = 3; i < 5; ++i) a.append(outcomeEvent(i));
  }
  const auto events = readAll(file);
  REQUIRE(events.size() == 5);
  for (int i = 0; i < 5; ++i) {
    CHECK(events[i].eventnum == i);
    CHECK(events[i].timestamp == 1000 + i);
    CHECK(events[i].data == outcomeEvent(i).data);
  }
}

TEST_CASE("an event cut short by a writer that died is cut off before the next one is appended", "[messaging][files]") {
  const fs::path dir = tempDir("append-tail");
  const fs::path file = dir / "experience.lcmlog";
  std::string bytes = messaging::encodeLogEvent(outcomeEvent(0)) + messaging::encodeLogEvent(outcomeEvent(1));
  const std::string third = messaging::encodeLogEvent(outcomeEvent(2));
  bytes += third.substr(0, third.size() / 2);
  std::ofstream(file, std::ios::binary) << bytes;
  {
    messaging::LogAppender a(file);
    CHECK(a.eventsAtOpen() == 2);
    CHECK(a.tailRemoved() == third.size() / 2);
    a.append(outcomeEvent(3));
  }
  messaging::LogReader r(file);
  messaging::LogEvent ev;
  int n = 0;
  while (r.next(ev) == messaging::LogReader::Next::Event) ++n;
  CHECK(n == 3);
  CHECK(r.damaged() == 0);
  CHECK_FALSE(r.truncated());
  CHECK(ev.data == outcomeEvent(3).data);
  // bytes after the last whole event that are no event at all are cut off the same way
  const std::string garbage = "not an event, no sync word";
  std::ofstream(file, std::ios::binary | std::ios::app) << garbage;
  {
    messaging::LogAppender a(file);
    CHECK(a.eventsAtOpen() == 3);
    CHECK(a.damagedAtOpen() == 1);
    CHECK(a.tailRemoved() == garbage.size());
    a.append(outcomeEvent(4));
  }
  const auto events = readAll(file);
  REQUIRE(events.size() == 4);
  CHECK(events[3].eventnum == 3);
  CHECK(events[3].data == outcomeEvent(4).data);
}

TEST_CASE("the experience appender refuses links, folders, FIFOs, devices and files that are not logs", "[messaging][files]") {
  const fs::path dir = tempDir("append-refuse");
  const fs::path target = dir / "other.txt";
  std::ofstream(target) << "precious\n";
  fs::create_symlink(target, dir / "link.lcmlog");
  CHECK_THROWS_WITH(messaging::LogAppender(dir / "link.lcmlog"), Catch::Contains("symbolic link"));
  CHECK_THROWS_WITH(messaging::LogAppender(dir), Catch::Contains("is a folder"));
  const fs::path fifo = dir / "fifo.lcmlog";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  CHECK_THROWS_WITH(messaging::LogAppender(fifo), Catch::Contains("not a regular file"));  // never blocks
  CHECK_THROWS_WITH(messaging::LogAppender("/dev/null"), Catch::Contains("not a regular file"));
  CHECK_THROWS_WITH(messaging::LogAppender(target), Catch::Contains("not an LCM log"));
  CHECK(slurp(target) == "precious\n");
  CHECK(fs::is_fifo(fifo));
  CHECK(fs::is_character_file("/dev/null"));
}

TEST_CASE("an append that fails under a file-size limit leaves the whole events before it", "[messaging][files]") {
  const fs::path dir = tempDir("append-limit");
  const fs::path file = dir / "experience.lcmlog";
  {
    messaging::LogAppender a(file);
    a.append(outcomeEvent(0));
    a.append(outcomeEvent(1));
  }
  const std::string before = slurp(file);
  CHECK(exitOfWriteUnderFileLimit(before.size() + 30, [&] {
          messaging::LogAppender a(file);
          a.append(outcomeEvent(2));  // 28 + 27 + 42 bytes: more than the 30 allowed
        }) == 0);
  CHECK(slurp(file) == before);
  CHECK(readAll(file).size() == 2);
}
