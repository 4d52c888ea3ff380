#include "pushgrasp/messaging/bus.hpp"

#include "pushgrasp/heartbeat_t.hpp"
#include "pushgrasp/messaging/channels.hpp"
#include "pushgrasp/object_pose_t.hpp"

#include <catch2/catch.hpp>

#include <fstream>
#include <string>

using namespace pushgrasp;

TEST_CASE("LCM URLs stay on this host", "[messaging][bus]") {
  CHECK(messaging::checkLcmUrl("udpm://239.255.76.67:7667?ttl=0") == "udpm://239.255.76.67:7667?ttl=0");
  CHECK(messaging::checkLcmUrl("udpm://239.255.76.67:7667") == "udpm://239.255.76.67:7667?ttl=0");
  CHECK(messaging::checkLcmUrl("udpm://239.255.76.67:7667?recv_buf_size=2097152") ==
        "udpm://239.255.76.67:7667?recv_buf_size=2097152&ttl=0");
  CHECK(messaging::checkLcmUrl("memq://") == "memq://");
  CHECK_THROWS_WITH(messaging::checkLcmUrl("udpm://239.255.76.67:7667?ttl=1"), Catch::Contains("ttl=1"));
  CHECK_THROWS_AS(messaging::checkLcmUrl("tcpq://localhost:7700"), std::invalid_argument);
}

TEST_CASE("the LCM URL rule: every case of tests/data/lcm_urls.txt (the Python client's too)", "[messaging][bus]") {
  std::ifstream in(PUSHGRASP_SOURCE_DIR "/tests/data/lcm_urls.txt");
  REQUIRE(in);
  int cases = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    ++cases;
    const std::string refused = " refused";
    if (line.size() >= refused.size() && line.compare(line.size() - refused.size(), refused.size(), refused) == 0) {
      const std::string url = line.substr(0, line.size() - refused.size());
      INFO(url);
      CHECK_THROWS_AS(messaging::checkLcmUrl(url), std::invalid_argument);
    } else {
      const std::size_t arrow = line.find(" -> ");
      REQUIRE(arrow != std::string::npos);
      INFO(line);
      CHECK(messaging::checkLcmUrl(line.substr(0, arrow)) == line.substr(arrow + 4));
    }
  }
  CHECK(cases >= 20);
}

TEST_CASE("typed subscriptions decode, garbage is counted and ignored", "[messaging][bus]") {
  messaging::Bus bus("memq://");
  std::vector<pushgrasp::object_pose_t> got;
  bus.subscribe<pushgrasp::object_pose_t>("POSE", [&](const pushgrasp::object_pose_t& m) {
    if (m.ori > 71) throw std::invalid_argument("ori out of range");
    got.push_back(m);
  });
  pushgrasp::object_pose_t p{};
  p.x = 0.1;
  p.y = 0.2;
  p.ori = 36;
  bus.publish("POSE", p);
  const char garbage[] = "definitely not an LCM message";
  bus.publishRaw("POSE", garbage, sizeof garbage);
  p.ori = 500;
  bus.publish("POSE", p);
  for (int i = 0; i < 5; ++i) bus.handle(0);
  REQUIRE(got.size() == 1);
  CHECK(got[0].ori == 36);
  CHECK(bus.handled() == 1);
  CHECK(bus.rejected() == 2);
}

TEST_CASE("heartbeats count up and carry the counters", "[messaging][bus]") {
  messaging::Bus bus("memq://");
  std::vector<pushgrasp::heartbeat_t> beats;
  bus.subscribe<pushgrasp::heartbeat_t>(messaging::kChannelHeartbeat,
                                        [&](const pushgrasp::heartbeat_t& h) { beats.push_back(h); });
  messaging::Heartbeat hb(bus, "test", std::chrono::milliseconds(100000));
  hb.tick("idle");
  hb.tick("idle");  // within the period: not sent
  hb.tick("busy", true);
  for (int i = 0; i < 5; ++i) bus.handle(0);
  REQUIRE(beats.size() == 2);
  CHECK(beats[0].seq == 0);
  CHECK(beats[1].seq == 1);
  CHECK(beats[1].state == "busy");
  CHECK(beats[0].process == "test");
}
