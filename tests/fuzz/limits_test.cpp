// What outside input may cost (issue 8): a message or file claiming a huge array is refused
// before the allocation; absurd planning requests are refused with a reason; a URDF with
// thousands of links or a cycle is refused.
#include <catch2/catch.hpp>

#include "serve.hpp"

#include "pushgrasp/core/object.hpp"
#include "pushgrasp/kinematics/chain.hpp"
#include "pushgrasp/messaging/files.hpp"
#include "pushgrasp/plan_request_t.hpp"
#include "pushgrasp/planning/params.hpp"
#include "pushgrasp/reach_map_t.hpp"
#include "pushgrasp/transition_model_t.hpp"

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace pushgrasp;

// --- the largest allocation while a check runs (malloc and operator new, gcc builds) ----------
#if defined(__SANITIZE_ADDRESS__)
#define PUSHGRASP_COUNT_ALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define PUSHGRASP_COUNT_ALLOC 0
#endif
#endif
#ifndef PUSHGRASP_COUNT_ALLOC
#define PUSHGRASP_COUNT_ALLOC 1
#endif

namespace {
std::atomic<std::size_t> g_largest{0};
std::atomic<bool> g_counting{false};
}  // namespace

#if PUSHGRASP_COUNT_ALLOC
extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* malloc(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) {
    std::size_t prev = g_largest.load(std::memory_order_relaxed);
    while (size > prev && !g_largest.compare_exchange_weak(prev, size)) {
    }
  }
  return __libc_malloc(size);
}
#endif

namespace {

/// Runs f and returns the largest single allocation it made (0 where it cannot be measured).
template <class F>
std::size_t largestAllocation(F&& f) {
  g_largest = 0;
  g_counting = true;
  try {
    f();
  } catch (...) {
    g_counting = false;
    throw;
  }
  g_counting = false;
  return g_largest;
}

constexpr std::size_t kSmall = 1u << 20;  // far below what the claimed arrays would take

std::string encodeMsg(const auto& m) {
  std::string b(static_cast<std::size_t>(m.getEncodedSize()), '\0');
  REQUIRE(m.encode(b.data(), 0, static_cast<int>(b.size())) == static_cast<int>(b.size()));
  return b;
}

void putInt32BE(std::string& b, std::size_t at, std::int32_t v) {
  const auto u = static_cast<std::uint32_t>(v);
  for (int i = 0; i < 4; ++i) b[at + i] = static_cast<char>((u >> (24 - 8 * i)) & 0xff);
}

fs::path scratch(const std::string& name) {
  return fs::temp_directory_path() / ("pushgrasp-limits-" + std::to_string(::getpid()) + "-" + name);
}

}  // namespace

TEST_CASE("a message claiming a huge array is refused before allocating it", "[limits]") {
  if (PUSHGRASP_COUNT_ALLOC) {  // the measurement itself sees an allocation (also one inside liblcm)
    const std::size_t seen = largestAllocation([] {
      std::vector<char> v(8u << 20);
      v[100] = 1;
      REQUIRE(v[100] == 1);
    });
    REQUIRE(seen >= (8u << 20));
  }
  SECTION("plan_request_t with num_obstacles = 2^31 - 1") {
    pushgrasp::plan_request_t m{};
    m.object.class_name = "SSL";
    std::string b = encodeMsg(m);
    putInt32BE(b, b.size() - 4, std::numeric_limits<std::int32_t>::max());  // the last field
    int n = 0;
    const std::size_t big = largestAllocation([&] { n = m.decode(b.data(), 0, static_cast<int>(b.size())); });
    CHECK(n < 0);
    CHECK(big < kSmall);
  }
  SECTION("reach_map_t with num_done_bytes = 2^31 - 1") {
    pushgrasp::reach_map_t m{};
    std::string b = encodeMsg(m);
    putInt32BE(b, b.size() - 4, std::numeric_limits<std::int32_t>::max());
    int n = 0;
    const std::size_t big = largestAllocation([&] { n = m.decode(b.data(), 0, static_cast<int>(b.size())); });
    CHECK(n < 0);
    CHECK(big < kSmall);
  }
  SECTION("a .pgmap whose log event claims 2 GB of data") {
    // an LCM log event: sync word, event number, timestamp, channel length, data length
    std::string f;
    const auto be = [&](std::uint64_t v, int bytes) {
      for (int i = bytes - 1; i >= 0; --i) f.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
    };
    const std::string channel = "PUSHGRASP_REACH_MAP";
    be(0xEDA1DA01, 4);
    be(0, 8);
    be(1, 8);
    be(channel.size(), 4);
    be(0x7ffffff0, 4);
    f += channel;
    f += std::string(64, '\0');
    const fs::path p = scratch("huge.pgmap");
    std::ofstream(p, std::ios::binary) << f;
    std::size_t big = 0;
    CHECK_THROWS_AS(big = largestAllocation([&] { (void)messaging::loadReachMap(p); }), std::invalid_argument);
    big = g_largest;
    CHECK(big < kSmall);
    fs::remove(p);
  }
}

namespace {

plan::PlanService& service() {
  static plan::PlanService* s = [] {
    const core::Config cfg = core::loadConfig(PUSHGRASP_SOURCE_DIR "/config/pushgrasp.yaml");
    planning::PlannerParams params = planning::loadPlannerParams(cfg.planner_file);
    params.time_limit_s = 0.05;
    params.max_targets = 20;
    auto* svc = new plan::PlanService(cfg, params);
    svc->setMap(reachability::ReachMap::ubiquitous(12, 14, 3, 0.03, Eigen::Vector3d(0, 0, 0)));
    const core::ObjectSpec& o = cfg.object(core::classFromName("SSL"));
    svc->setModels(learning::PushModel(o.dims, cfg.table.D_m, 1.0), std::nullopt);
    return svc;
  }();
  return *s;
}

pushgrasp::plan_request_t request() {
  pushgrasp::plan_request_t r{};
  r.request_id = 7;
  r.task_id = 3;
  r.seed = 1;
  r.object.name = "SSL";
  r.object.class_name = "SSL";
  r.object.dims[0] = 0.03;
  r.object.dims[1] = 0.03;
  r.object.dims[2] = 0.10;
  r.object.mass = 0.1;
  r.object.friction = 0.5;
  r.start.x = 0.20;
  r.start.y = 0.10;
  r.start.ori = 38;
  r.goal.x = 0.10;
  r.goal.y = 0.20;
  r.goal.ori = 60;
  r.mode = "push";
  r.rule = "paper";
  return r;
}

}  // namespace

TEST_CASE("a plan request with absurd parameters is refused with a reason", "[limits]") {
  const auto refused = [](pushgrasp::plan_request_t r, const std::string& field) {
    const pushgrasp::plan_t p = service().answer(r);
    CHECK(p.request_id == r.request_id);
    CHECK(p.status == "failed");
    CHECK(p.reason.find(field) != std::string::npos);
  };
  pushgrasp::plan_request_t r = request();
  r.time_limit = 1e9;
  refused(r, "time_limit");
  r.time_limit = std::numeric_limits<double>::quiet_NaN();
  refused(r, "time_limit");
  r.time_limit = -1;
  refused(r, "time_limit");
  r = request();
  r.max_targets = 1000000000;
  refused(r, "max_targets");
  r.max_targets = -5;
  refused(r, "max_targets");
  r = request();
  r.num_obstacles = 1000000;  // claims more obstacles than it carries
  refused(r, "num_obstacles");
  r = request();
  r.mode = "teleport";
  refused(r, "mode");
  // a sane request still plans (and fast: the service's own limits apply)
  const pushgrasp::plan_t ok = service().answer(request());
  CHECK(ok.request_id == 7);
  CHECK(ok.time_ms < 5000);
}

TEST_CASE("planner parameters beyond their range are refused (N, MaxTargets)", "[limits]") {
  planning::PlannerParams p;
  CHECK_THROWS_AS(p.set("pushes_per_step", "1000000000"), std::invalid_argument);
  CHECK_THROWS_AS(p.set("max_targets", "1000000000"), std::invalid_argument);
  CHECK_THROWS_AS(p.set("time_limit_s", "nan"), std::invalid_argument);
  const fs::path f = scratch("planner.yaml");
  std::ofstream(f) << "planner:\n  pushes_per_step: 1000000000\n";
  CHECK_THROWS_AS(planning::loadPlannerParams(f), std::invalid_argument);
  std::ofstream(f) << "planner:\n  max_targets: 1000000000\n";
  CHECK_THROWS_AS(planning::loadPlannerParams(f), std::invalid_argument);
  fs::remove(f);
}

namespace {

std::string chainUrdf(int links) {
  std::string u = "<robot name=\"long\">\n";
  for (int i = 0; i <= links; ++i) u += "<link name=\"l" + std::to_string(i) + "\"/>\n";
  for (int i = 0; i < links; ++i)
    u += "<joint name=\"j" + std::to_string(i) + "\" type=\"revolute\"><parent link=\"l" + std::to_string(i) +
         "\"/><child link=\"l" + std::to_string(i + 1) +
         "\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n";
  return u + "</robot>\n";
}

}  // namespace

TEST_CASE("a URDF with thousands of links or a cycle is refused", "[limits]") {
  // a normal long-ish chain loads
  CHECK(kinematics::parseChain(chainUrdf(20), "l0", "l20").dof() == 20);
  // thousands of links
  try {
    (void)kinematics::parseChain(chainUrdf(5000), "l0", "l5000", {}, "long.urdf");
    FAIL("a 5000-link URDF was accepted");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()).find("long.urdf") != std::string::npos);
  }
  // a cycle: l1 -> l2 -> l3 -> l1
  std::string cyc = "<robot name=\"cycle\"><link name=\"l0\"/><link name=\"l1\"/><link name=\"l2\"/><link name=\"l3\"/>";
  const auto joint = [](int j, int a, int b) {
    return "<joint name=\"j" + std::to_string(j) + "\" type=\"revolute\"><parent link=\"l" + std::to_string(a) +
           "\"/><child link=\"l" + std::to_string(b) +
           "\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>";
  };
  cyc += joint(0, 1, 2) + joint(1, 2, 3) + joint(2, 3, 1) + "</robot>";
  CHECK_THROWS_AS(kinematics::parseChain(cyc, "l0", "l3", {}, "cycle.urdf"), std::invalid_argument);
  CHECK_THROWS_AS(kinematics::parseChain(cyc, "l1", "l3", {}, "cycle.urdf"), std::invalid_argument);
}
