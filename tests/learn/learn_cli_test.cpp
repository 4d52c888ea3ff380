// pushgrasp-learn end to end: push/grasp with few trials, info --row, compare --json keys,
// shards + merge = one run, same seed = same counts, errors exit 2.

#include "pushgrasp/learning/compare.hpp"
#include "pushgrasp/messaging/files.hpp"
#include "pushgrasp/messaging/log_file.hpp"

#include "pushgrasp/action_outcome_t.hpp"

#include "pushgrasp/core/util.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
using nlohmann::json;
using namespace pushgrasp;

namespace {

const fs::path kBin = fs::path(PUSHGRASP_BIN_DIR) / "pushgrasp-learn";
// one folder per test process: ctest runs the test cases in parallel
const fs::path kDir = fs::path(PUSHGRASP_BINARY_DIR) / "test-tmp" / ("learn-" + std::to_string(::getpid()));

struct Run {
  int code = -1;
  std::string out, err;
};

Run run(const std::string& args) {
  fs::create_directories(kDir);
  const auto out = kDir / "stdout.txt", err = kDir / "stderr.txt";
  const std::string cmd = kBin.string() + " " + args + " >" + out.string() + " 2>" + err.string();
  const int status = std::system(cmd.c_str());
  Run r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = core::readFile(out);
  r.err = core::readFile(err);
  return r;
}

std::string path(const std::string& name) { return (kDir / name).string(); }

/// An executed push outcome of the SSL box (height `dz`), encoded as on the wire.
std::string sslOutcome(int action, int part, double dz = 0.10) {
  pushgrasp::action_outcome_t o{};
  o.task_id = 1;
  o.action_index = action;
  o.class_name = "SSL";
  o.dims[0] = 0.03;
  o.dims[1] = 0.03;
  o.dims[2] = dz;
  o.part = static_cast<std::int16_t>(part);
  o.cell = 4;
  std::string data(static_cast<std::size_t>(o.getEncodedSize()), '\0');
  o.encode(data.data(), 0, static_cast<int>(data.size()));
  return data;
}

bool sameCounts(const learning::PushModel& a, const learning::PushModel& b) {
  for (int c = 0; c < learning::kCanonical; ++c)
    for (int p = 0; p < a.parts(); ++p)
      for (int o = 0; o < learning::kOutcomes; ++o)
        if (a.count(c, p, o) != b.count(c, p, o)) return false;
  return true;
}

}  // namespace

TEST_CASE("learn push/info/compare/merge on the SSL box", "[cli]") {
  // two engines, 2 trials per row
  for (const std::string e : {"bullet", "ode"}) {
    const auto r = run("push --class SSL --engine " + e + " --trials 2 --threads 2 --seed 4 --quiet --json --out " +
                       path("ssl-" + e + ".pgmodel"));
    INFO(r.err);
    REQUIRE(r.code == 0);
    const auto j = json::parse(r.out);
    CHECK(j["trials"] == 112);  // 56 rows x 2
    CHECK(j["engine"] == e);
  }
  const auto b = messaging::loadPushModel(path("ssl-bullet.pgmodel"));
  CHECK(b.provenance.engine == "bullet");
  CHECK(b.provenance.seed == 4);
  CHECK(b.trials(36, 0) >= 1);

  SECTION("info --row prints the fig. 6 row") {
    const auto r = run("info " + path("ssl-bullet.pgmodel") + " --row 36,0 --json");
    REQUIRE(r.code == 0);
    const auto j = json::parse(r.out);
    CHECK(j["row"]["ori"] == 36);
    CHECK(j["row"]["part"] == 0);
    CHECK(j["row"]["outcomes"].size() >= 1);
    CHECK(j["push"]["class"] == "SSL");
    const auto t = run("info " + path("ssl-bullet.pgmodel") + " --row 36,0");
    CHECK(t.out.find("row ori 36, part 0") != std::string::npos);
  }
  SECTION("compare --json has the issue's keys") {
    const auto r = run("compare " + path("ssl-bullet.pgmodel") + " " + path("ssl-ode.pgmodel") + " --json");
    REQUIRE(r.code == 0);
    const auto j = json::parse(r.out);
    CHECK(j["rows"].size() == 56);
    CHECK(j["modal_agreement"].get<double>() >= 0);
    CHECK(j["modal_agreement"].get<double>() <= 1);
    CHECK(j["mean_tv"].get<double>() >= 0);
    const auto self = json::parse(run("compare " + path("ssl-bullet.pgmodel") + " " + path("ssl-bullet.pgmodel") + " --json").out);
    CHECK(self["modal_agreement"] == 1.0);
    CHECK(self["mean_tv"] == 0.0);
  }
  SECTION("the same seed gives the same model whatever the threads; shards merge to it") {
    REQUIRE(run("push --class SSL --engine bullet --trials 2 --threads 1 --seed 4 --quiet --out " + path("t1.pgmodel")).code == 0);
    REQUIRE(run("push --class SSL --engine bullet --trials 2 --seed 4 --quiet --shard 0/2 --out " + path("s0.pgmodel")).code == 0);
    REQUIRE(run("push --class SSL --engine bullet --trials 2 --seed 4 --quiet --shard 1/2 --out " + path("s1.pgmodel")).code == 0);
    REQUIRE(run("merge --out " + path("merged.pgmodel") + " " + path("s0.pgmodel") + " " + path("s1.pgmodel")).code == 0);
    CHECK(sameCounts(b, messaging::loadPushModel(path("t1.pgmodel"))));
    CHECK(sameCounts(b, messaging::loadPushModel(path("merged.pgmodel"))));
    const auto other = messaging::loadPushModel(path("s0.pgmodel"));
    CHECK_FALSE(sameCounts(b, other));
    // a model is never added to itself, nor a shard twice, nor half a set called complete
    for (const std::string& bad : {path("s0.pgmodel") + " " + path("s0.pgmodel"),
                                   path("s0.pgmodel") + " " + path("s1.pgmodel") + " " + path("s1.pgmodel"),
                                   path("s0.pgmodel")}) {
      const auto m = run("merge --out " + path("bad.pgmodel") + " " + bad);
      INFO(bad << ": " << m.err);
      CHECK(m.code == 2);
      CHECK(m.err.rfind("error: merge: ", 0) == 0);
    }
    fs::copy_file(path("t1.pgmodel"), path("t1-copy.pgmodel"), fs::copy_options::overwrite_existing);
    const auto copy = run("merge --out " + path("bad.pgmodel") + " " + path("t1.pgmodel") + " " + path("t1-copy.pgmodel"));
    CHECK(copy.code == 2);
    CHECK(copy.err.find("are the same model") != std::string::npos);
    CHECK_FALSE(fs::exists(path("bad.pgmodel")));
  }
  SECTION("an experience file with a damaged header or a cut-short last entry: every loss is counted") {
    // 14 outcomes of one pushable part, written as the executor writes them
    const auto base = messaging::loadPushModel(path("ssl-bullet.pgmodel"));
    int part = 0;
    while (!base.pushable(0, part)) ++part;
    std::string log;
    std::vector<std::size_t> starts;
    for (int i = 0; i < 14; ++i) {
      messaging::LogEvent ev;
      ev.eventnum = i;
      ev.channel = "PUSHGRASP_ACTION_OUTCOME";
      ev.data = sslOutcome(i, part);
      starts.push_back(log.size());
      log += messaging::encodeLogEvent(ev);
    }
    std::string flipped = log;
    flipped[starts[1]] ^= 0x01;  // one bit of entry 2's sync word
    core::writeFileAtomic(kDir / "flip.lcmlog", flipped);
    const auto f = run("experience " + path("flip.lcmlog") + " --model " + path("ssl-bullet.pgmodel") + " --out " +
                       path("exp.pgmodel"));
    INFO(f.err);
    CHECK(f.code == 0);
    CHECK(f.out.find("13 outcomes learned, 1 skipped") != std::string::npos);
    CHECK(f.out.find("1 corrupt stretch(es)") != std::string::npos);
    core::writeFileAtomic(kDir / "cut.lcmlog", log.substr(0, log.size() - 5));
    const auto c = run("experience " + path("cut.lcmlog") + " --model " + path("ssl-bullet.pgmodel") + " --out " +
                       path("exp.pgmodel"));
    CHECK(c.out.find("13 outcomes learned, 1 skipped") != std::string::npos);
    CHECK(c.out.find("the last entry cut short") != std::string::npos);
  }
  SECTION("compare MODEL EXPERIENCE: the outcomes counted per row against the model; a damaged log or another object's, exit 2") {
    const auto base = messaging::loadPushModel(path("ssl-bullet.pgmodel"));
    int part = 0;
    while (!base.pushable(0, part) || base.trials(0, part) <= 0) ++part;
    // 10 pushes of one row that all ended in the centre cell, unturned; another channel in between
    const auto outcomeLog = [&](double dz, int n) {
      std::string log;
      for (int i = 0; i < n; ++i) {
        log += messaging::encodeLogEvent({i, 0, "PUSHGRASP_ACTION_OUTCOME", sslOutcome(i, part, dz)});
        log += messaging::encodeLogEvent({i, 0, "PUSHGRASP_EXEC_STATUS", "not an outcome"});
      }
      return log;
    };
    const std::string log = outcomeLog(0.10, 10);
    core::writeFileAtomic(kDir / "outcomes.lcmlog", log);
    const auto r = run("compare " + path("ssl-bullet.pgmodel") + " " + path("outcomes.lcmlog") + " --json");
    INFO(r.err);
    REQUIRE(r.code == 0);
    const auto j = json::parse(r.out);
    CHECK(j["push_outcomes"] == 10);
    CHECK(j["grasp_outcomes"] == 0);
    REQUIRE(j["rows"].size() == 1);
    const auto& row = j["rows"][0];
    CHECK(row["ori"] == 0);
    CHECK(row["part"] == part);
    CHECK(row["outcomes"] == 10.0);
    // a point mass at (cell 4, ori 0) against the model's row: TV = 1 - its frequency there
    const double freq = base.count(0, part, 4 * 72) / base.trials(0, part);
    CHECK(row["tv"].get<double>() == Approx(1 - freq));
    CHECK(row["modal_agree"] == (learning::modalOutcome(base, 0, part) == 4 * 72));
    CHECK(j["weighted_tv"].get<double>() == Approx(1 - freq));
    CHECK(row["sampling_tv"].get<double>() >= 0);
    CHECK(row["sampling_tv"].get<double>() <= 1);
    // the text table says the same
    const auto t = run("compare " + path("ssl-bullet.pgmodel") + " " + path("outcomes.lcmlog"));
    CHECK(t.code == 0);
    CHECK(t.out.find("10 push outcomes in 1 rows") != std::string::npos);
    // a damaged log (one bit of the second event's sync word), a cut-short one, another object's
    std::string flipped = log;
    flipped[messaging::encodeLogEvent({0, 0, "PUSHGRASP_ACTION_OUTCOME", std::string()}).size()] ^= 0x01;
    core::writeFileAtomic(kDir / "flip2.lcmlog", flipped);
    core::writeFileAtomic(kDir / "cut2.lcmlog", log.substr(0, log.size() - 5));
    core::writeFileAtomic(kDir / "other.lcmlog", outcomeLog(0.05, 3));
    core::writeFileAtomic(kDir / "none.lcmlog", messaging::encodeLogEvent({0, 0, "PUSHGRASP_EXEC_STATUS", "x"}));
    for (const std::string bad : {"flip2", "cut2", "other", "none"}) {
      const auto b = run("compare " + path("ssl-bullet.pgmodel") + " " + path(bad + ".lcmlog"));
      INFO(bad << ": " << b.err);
      CHECK(b.code == 2);
      CHECK(b.err.rfind("error: ", 0) == 0);
      CHECK(std::count(b.err.begin(), b.err.end(), '\n') == 1);
      CHECK(b.out.empty());
    }
    CHECK(run("compare " + path("ssl-bullet.pgmodel") + " " + path("other.lcmlog")).err.find("other object") != std::string::npos);
  }
}

TEST_CASE("learn merge joins only all the shards of one run", "[cli]") {
  for (const std::string k : {"0", "1"})
    REQUIRE(run("push --class SSL --trials 1 --seed 4 --quiet --shard " + k + "/2 --out " + path("m" + k + ".pgmodel")).code == 0);
  REQUIRE(run("push --class SSL --trials 1 --seed 5 --quiet --shard 1/2 --out " + path("other1.pgmodel")).code == 0);
  REQUIRE(run("push --class SSL --trials 1 --seed 4 --quiet --shard 1/3 --out " + path("third1.pgmodel")).code == 0);
  REQUIRE(run("push --class SSL --trials 1 --seed 4 --quiet --out " + path("whole.pgmodel")).code == 0);
  CHECK(run("merge --out " + path("ok.pgmodel") + " " + path("m1.pgmodel") + " " + path("m0.pgmodel")).code == 0);
  CHECK(run("merge --out " + path("pool.pgmodel") + " " + path("whole.pgmodel") + " " + path("ok.pgmodel")).code == 0);
  const std::pair<std::string, std::string> bad[] = {
      {path("m0.pgmodel"), "shard 1/2 is missing"},
      {path("m0.pgmodel") + " " + path("m0.pgmodel"), "is given twice"},
      {path("m0.pgmodel") + " " + path("other1.pgmodel"), "seed 5"},
      {path("m0.pgmodel") + " " + path("third1.pgmodel"), "1/3"},
      {path("m0.pgmodel") + " " + path("whole.pgmodel"), "do not mix"}};
  for (const auto& [inputs, words] : bad) {
    const auto r = run("merge --out " + path("refused.pgmodel") + " " + inputs);
    INFO(inputs << ": " << r.err);
    CHECK(r.code == 2);
    CHECK(r.err.rfind("error: merge: ", 0) == 0);
    CHECK(r.err.find(words) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  }
  CHECK_FALSE(fs::exists(path("refused.pgmodel")));
}

TEST_CASE("learn grasp writes a grasp model", "[cli]") {
  const auto r = run("grasp --class SSS --engine ode --trials 1 --quiet --json --out " + path("sss-grasp.pgmodel"));
  INFO(r.err);
  REQUIRE(r.code == 0);
  const auto j = json::parse(r.out);
  CHECK(j["trials"] == 6 * 6 * 4);  // canonical orientations x parts x rolls
  const auto g = messaging::loadGraspModel(path("sss-grasp.pgmodel"));
  double trials = 0;
  for (int c = 0; c < 6; ++c)
    for (int p = 0; p < g.parts(); ++p)
      for (int k = 0; k < 4; ++k) trials += g.trials(12 * c, p, k);
  CHECK(trials == 144);
  CHECK_THROWS_AS(messaging::loadPushModel(path("sss-grasp.pgmodel")), std::invalid_argument);
}

TEST_CASE("learn push and grasp write their sections of one model file, keeping the other", "[cli]") {
  // the one rule: <model_dir>/<CLASS>.pgmodel holds both models; push and grasp each update theirs
  const std::string f = path("sss-both.pgmodel");
  fs::remove(f);
  REQUIRE(run("grasp --class SSS --engine ode --trials 1 --quiet --out " + f).code == 0);
  const auto p = run("push --class SSS --engine ode --trials 1 --quiet --json --out " + f);
  INFO(p.err);
  REQUIRE(p.code == 0);
  CHECK(json::parse(p.out)["kept"] == "grasp");
  const auto s = messaging::modelSections(f);
  CHECK(s.push);
  CHECK(s.grasp);
  // a file of another object is replaced whole
  const auto o = run("grasp --class SSL --engine ode --trials 1 --quiet --json --out " + f);
  REQUIRE(o.code == 0);
  CHECK(json::parse(o.out)["kept"] == "");
  CHECK_FALSE(messaging::modelSections(f).push);
  CHECK(messaging::loadGraspModel(f).dims().z == Approx(0.10));
}

TEST_CASE("learn reports bad input as one error line and exit 2", "[cli]") {
  for (const std::string args : {"push --class XYZ --trials 1", "push --trials 1", "push --class SSL --engine havok",
                                 "push --class SSL --shard 2/2", "info /nonexistent.pgmodel", "frobnicate",
                                 "push --class SSL --trials 1 --seed -1", "push --class SSL --trials 1 --seed 1e23",
                                 "push --class SSL --trials 1 --threads -5", "push --class SSL --config /dev/zero",
                                 "push --class SSL --trials 1 --yaw-spread 5", "push --class SSL --world moon --trials 1",
                                 "push --class SSL --world point --trials 1 --yaw-spread 20",
                                 "push --class SSL --world arm --trials 1 --yaw-spread -5"}) {
    const auto r = run(args);
    INFO(args << ": " << r.err);
    CHECK(r.code == 2);
    CHECK(r.err.rfind("error: ", 0) == 0);
  }
  core::writeFileAtomic(kDir / "junk.pgmodel", "not a model");
  const auto r = run("info " + path("junk.pgmodel"));
  CHECK(r.code == 2);
  CHECK(r.err.find("junk.pgmodel") != std::string::npos);
  CHECK(run("--help").code == 0);
}

TEST_CASE("learn push --world arm: the push model learned with the arm's own hand", "[cli]") {
  const auto r = run("push --class SSL --world arm --trials 1 --seed 2 --quiet --json --out " + path("ssl-arm.pgmodel"));
  INFO(r.err);
  REQUIRE(r.code == 0);
  const auto j = json::parse(r.out);
  CHECK(j["world"] == "arm");
  CHECK(j["trials"] == 56);  // 56 rows x 1
  CHECK(j["counted"].get<long>() + j["fell_off"].get<long>() + j["refused"].get<long>() + j["world_refused"].get<long>() == 56);
  CHECK(j["counted"].get<long>() > 28);
  CHECK(j["trials_per_s"].get<double>() > 0);
  const auto m = messaging::loadPushModel(path("ssl-arm.pgmodel"));
  CHECK(m.provenance.engine == "bullet+arm");
  CHECK(m.provenance.seed == 2);
  double total = 0;
  for (int c = 0; c < learning::kCanonical; ++c)
    for (int p = 0; p < m.parts(); ++p) total += m.trials(12 * c, p);
  CHECK(total == j["counted"].get<double>());
  // an engine the arm world does not run in, shards: one error line, exit 2, no file
  for (const std::string bad : {"--engine ode --trials 1", "--trials 1 --shard 0/2"}) {
    const auto b = run("push --class SSL --world arm " + bad + " --quiet --out " + path("bad-arm.pgmodel"));
    INFO(bad << ": " << b.err);
    if (bad.find("ode") != std::string::npos && b.code == 0) {  // ODE's arm world: learned there
      CHECK(messaging::loadPushModel(path("bad-arm.pgmodel")).provenance.engine == "ode+arm");
      fs::remove(path("bad-arm.pgmodel"));
      continue;
    }
    CHECK(b.code == 2);
    CHECK(b.err.rfind("error: ", 0) == 0);
    CHECK(std::count(b.err.begin(), b.err.end(), '\n') == 1);
    CHECK_FALSE(fs::exists(path("bad-arm.pgmodel")));
  }
}
