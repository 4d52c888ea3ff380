// Config loading and validation: every error names file, key and value.

#include "pushgrasp/core/config.hpp"
#include "pushgrasp/core/util.hpp"

#include "test_helpers.hpp"

#include <catch2/catch.hpp>

#include <sys/stat.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>

using namespace pushgrasp::core;
namespace fs = std::filesystem;

namespace {


const char* kTable = R"(table:
  size_x_m: 0.30
  size_y_m: 0.30
  thickness_m: 0.03
  max_height_m: 0.18
  cell_size_m: 0.03
  push_length_m: 0.03
  D_m: 0.03
)";

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no std::invalid_argument)";
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto k = s.find(from);
  REQUIRE(k != std::string::npos);
  return s.replace(k, from.size(), to);
}

TableConfig table(const std::string& text) {
  return loadTableConfig(ConfigReader::parse(text, "config/table.yaml"));
}

}  // namespace

TEST_CASE("table section: defaults reproduce section V (10 x 10 x 6 = 600 cells)", "[config]") {
  const TableConfig t = table(kTable);
  CHECK(t.size_x_m == 0.30);
  CHECK(t.push_length_m == 0.03);
  CHECK(t.D_m == 0.03);
  CHECK(t.nx() == 10);
  CHECK(t.ny() == 10);
  CHECK(t.nz() == 6);
  CHECK(t.nx() * t.ny() * t.nz() == 600);
  // the struct's defaults are the same setup
  const TableConfig d;
  CHECK(d.nx() * d.ny() * d.nz() == 600);
  // a table that is not a multiple of the cell is covered: 31 cm -> 11 cells
  CHECK(table(replaced(kTable, "size_x_m: 0.30", "size_x_m: 0.31")).nx() == 11);
}

TEST_CASE("config errors name file, key and value", "[config]") {
  // wrong type
  CHECK(errorOf([] { table(replaced(kTable, "size_x_m: 0.30", "size_x_m: wide")); }) ==
        "config/table.yaml: table.size_x_m: expected a positive number, got 'wide'");
  CHECK(errorOf([] { table(replaced(kTable, "size_x_m: 0.30", "size_x_m: [1, 2]")); }) ==
        "config/table.yaml: table.size_x_m: expected a positive number, got '[1, 2]'");
  // missing key
  CHECK(errorOf([] { table(replaced(kTable, "  size_y_m: 0.30\n", "")); }) ==
        "config/table.yaml: table.size_y_m: missing required key");
  CHECK(errorOf([] { table("other: 1\n"); }) == "config/table.yaml: table: missing required key");
  CHECK(errorOf([] { table("table: 3\n"); }) == "config/table.yaml: table: expected a map, got '3'");
  // negative size, zero, NaN
  CHECK(errorOf([] { table(replaced(kTable, "size_x_m: 0.30", "size_x_m: -0.3")); }) ==
        "config/table.yaml: table.size_x_m: expected a positive number, got '-0.3'");
  CHECK(errorOf([] { table(replaced(kTable, "cell_size_m: 0.03", "cell_size_m: 0")); }) ==
        "config/table.yaml: table.cell_size_m: expected a positive number, got '0'");
  CHECK(errorOf([] { table(replaced(kTable, "D_m: 0.03", "D_m: .nan")); }) ==
        "config/table.yaml: table.D_m: expected a positive number, got '.nan'");
  // cross-field
  CHECK_THAT(errorOf([] { table(replaced(kTable, "max_height_m: 0.18", "max_height_m: 0.01")); }),
             Catch::StartsWith("config/table.yaml: table.max_height_m: must be at least one cell") &&
                 Catch::EndsWith("got '0.01'"));
}

TEST_CASE("objects: the repo's example objects, one per class", "[config]") {
  const fs::path file = fs::path(PUSHGRASP_SOURCE_DIR) / "config" / "objects.yaml";
  const auto objects = loadObjects(ConfigReader::load(file), kDefaultD);
  REQUIRE(objects.size() == kNumObjectClasses);
  for (int i = 0; i < kNumObjectClasses; ++i) {
    const ObjectSpec& o = objects[i];
    INFO(o.name);
    CHECK(static_cast<int>(o.cls) == i);
    CHECK(classify(o.dims) == o.cls);
    CHECK(o.dims.x <= o.dims.y);
    CHECK(o.dims.y <= o.dims.z);
    CHECK(o.mass_kg > 0);
    CHECK(o.friction > 0);
  }
  // the paper's SSL is 3 x 3 x 10 cm
  CHECK(objects[2].dims.x == Approx(0.03));
  CHECK(objects[2].dims.y == Approx(0.03));
  CHECK(objects[2].dims.z == Approx(0.10));
  // and the repo's table file is section V
  const TableConfig t = loadTableConfig(ConfigReader::load(fs::path(PUSHGRASP_SOURCE_DIR) / "config" / "table.yaml"));
  CHECK(t.nx() * t.ny() * t.nz() == 600);
  CHECK(t.push_length_m == Approx(0.03));
  CHECK(t.max_height_m == Approx(0.18));
}

TEST_CASE("objects: errors name file, key and value", "[config]") {
  const std::string good =
      "objects:\n"
      "  - {name: stick, class: SSL, dims_m: [0.03, 0.10, 0.03], mass_kg: 0.05, friction: 0.5}\n"
      "  - {name: cube, class: SSS, dims_m: [0.02, 0.02, 0.02], mass_kg: 0.01, friction: 0.4}\n";
  auto load = [](const std::string& text) {
    return loadObjects(ConfigReader::parse(text, "config/objects.yaml"), kDefaultD);
  };
  const auto objects = load(good);
  REQUIRE(objects.size() == 2);
  CHECK(objects[0].name == "cube");  // sorted in class order
  CHECK(objects[1].name == "stick");
  CHECK(objects[1].dims.z == 0.10);

  CHECK(errorOf([&] { load(replaced(good, "class: SSL", "class: XYZ")); }) ==
        "config/objects.yaml: objects[0].class: unknown object class (expected one of SSS SSM SSL SMM "
        "SML MMM SLL MML MLL LLL), got 'XYZ'");
  CHECK(errorOf([&] { load(replaced(good, "class: SSL", "class: SSM")); }) ==
        "config/objects.yaml: objects[0].class: does not match dims_m (table I with D = 0.03 m gives "
        "SSL), got 'SSM'");
  CHECK(errorOf([&] { load(replaced(good, "[0.02, 0.02, 0.02]", "[0.02, -0.02, 0.02]")); }) ==
        "config/objects.yaml: objects[1].dims_m: expected three sides in (0, 1] metres, got "
        "'[0.02, -0.02, 0.02]'");
  CHECK(errorOf([&] { load(replaced(good, "[0.02, 0.02, 0.02]", "[0.02, 0.02]")); }) ==
        "config/objects.yaml: objects[1].dims_m: expected a list of 3 finite numbers, got '[0.02, 0.02]'");
  CHECK(errorOf([&] { load(replaced(good, "mass_kg: 0.01", "mass_kg: heavy")); }) ==
        "config/objects.yaml: objects[1].mass_kg: expected a positive number, got 'heavy'");
  CHECK(errorOf([&] { load(replaced(good, ", friction: 0.4", "")); }) ==
        "config/objects.yaml: objects[1].friction: missing required key");
  CHECK(errorOf([&] { load(replaced(good, "friction: 0.4", "friction: 11")); }) ==
        "config/objects.yaml: objects[1].friction: expected a number in [0, 10], got '11'");
  CHECK(errorOf([&] { load(replaced(good, "name: cube", "name: stick")); }) ==
        "config/objects.yaml: objects[1].name: duplicate object name, got 'stick'");
  CHECK(errorOf([&] { load(replaced(good, "class: SSS, dims_m: [0.02, 0.02, 0.02]",
                                    "class: SSL, dims_m: [0.02, 0.02, 0.12]")); }) ==
        "config/objects.yaml: objects[1].class: a second object of class SSL, got 'SSL'");
  CHECK(errorOf([&] { load("objects: 3\n"); }) ==
        "config/objects.yaml: objects: expected a list of maps, got '3'");
  CHECK(errorOf([&] { load("objects:\n  - 3\n"); }) ==
        "config/objects.yaml: objects[0]: expected a map, got '3'");
}

TEST_CASE("malformed YAML and missing files", "[config]") {
  CHECK_THAT(errorOf([] { ConfigReader::parse("table: [1, 2\n", "config/table.yaml"); }),
             Catch::StartsWith("config/table.yaml:") && Catch::Contains("malformed YAML"));
  CHECK_THAT(errorOf([] { ConfigReader::parse("a: 1\n a: b: c\n", "x.yaml"); }),
             Catch::StartsWith("x.yaml:2:") && Catch::Contains("malformed YAML"));
  CHECK(errorOf([] { ConfigReader::parse("- 1\n- 2\n", "x.yaml"); }) ==
        "x.yaml: expected a YAML map at the top level, got '[1, 2]'");
  CHECK(errorOf([] { ConfigReader::load("/nonexistent/pushgrasp.yaml"); }) ==
        "cannot read /nonexistent/pushgrasp.yaml: no such file");
  test::TempDir dir("core_config_");
  const fs::path bad = dir.write("bad.yaml", "table: {size_x_m: 0.3\n");
  CHECK_THAT(errorOf([&] { ConfigReader::load(bad); }),
             Catch::StartsWith(bad.string() + ":") && Catch::Contains("malformed YAML"));
}

TEST_CASE("ConfigReader accessors", "[config]") {
  const ConfigReader r = ConfigReader::parse(
      "a: {n: 2.5, i: 7, f: 3.5, b: true, s: hello, v: [1, 2, 3], p: sub/file.txt, neg: -1,\n"
      "    inf: .inf, no: off}\nl: [{x: 1}, {x: 2}]\n",
      "/cfg/top.yaml");
  const ConfigReader a = r.child("a");
  CHECK(a.prefix() == "a");
  CHECK(a.file() == "/cfg/top.yaml");
  CHECK(a.has("n"));
  CHECK_FALSE(a.has("zzz"));
  CHECK(a.number("n") == 2.5);
  CHECK(a.number("n", 0, 3) == 2.5);
  CHECK(a.number("neg") == -1);
  CHECK(a.positive("n") == 2.5);
  CHECK(a.integer("i", 0, 10) == 7);
  CHECK(a.boolean("b"));
  CHECK_FALSE(a.boolean("no"));
  CHECK(a.string("s") == "hello");
  CHECK(a.numbers("v", 3) == std::vector<double>{1, 2, 3});
  CHECK(a.path("p") == fs::path("/cfg/sub/file.txt"));
  const auto l = r.list("l");
  REQUIRE(l.size() == 2);
  CHECK(l[1].prefix() == "l[1]");
  CHECK(l[1].number("x") == 2);

  CHECK(errorOf([&] { a.number("inf"); }) == "/cfg/top.yaml: a.inf: expected a finite number, got '.inf'");
  CHECK(errorOf([&] { a.number("n", 3, 4); }) == "/cfg/top.yaml: a.n: expected a number in [3, 4], got '2.5'");
  CHECK(errorOf([&] { a.integer("f", 0, 10); }) == "/cfg/top.yaml: a.f: expected an integer in [0, 10], got '3.5'");
  CHECK(errorOf([&] { a.integer("i", 0, 5); }) == "/cfg/top.yaml: a.i: expected an integer in [0, 5], got '7'");
  CHECK(a.seed("i") == 7);
  const ConfigReader seeds = ConfigReader::parse(
      "top: 18446744073709551615\nover: 18446744073709551616\nneg: -1\nfrac: 1.5\nplus: +3\nhex: 0x10\nlist: [1]\n",
      "/cfg/seeds.yaml");
  CHECK(seeds.seed("top") == 18446744073709551615ull);
  const std::string why = "expected a seed, an integer in [0, 18446744073709551615], got ";
  CHECK(errorOf([&] { seeds.seed("over"); }) == "/cfg/seeds.yaml: over: " + why + "'18446744073709551616'");
  CHECK(errorOf([&] { seeds.seed("neg"); }) == "/cfg/seeds.yaml: neg: " + why + "'-1'");
  CHECK(errorOf([&] { seeds.seed("frac"); }) == "/cfg/seeds.yaml: frac: " + why + "'1.5'");
  CHECK(errorOf([&] { seeds.seed("plus"); }) == "/cfg/seeds.yaml: plus: " + why + "'+3'");
  CHECK(errorOf([&] { seeds.seed("hex"); }) == "/cfg/seeds.yaml: hex: " + why + "'0x10'");
  CHECK(errorOf([&] { seeds.seed("list"); }) == "/cfg/seeds.yaml: list: " + why + "'[1]'");
  CHECK(errorOf([&] { a.boolean("s"); }) == "/cfg/top.yaml: a.s: expected true or false, got 'hello'");
  CHECK(errorOf([&] { a.string("v"); }) == "/cfg/top.yaml: a.v: expected a non-empty string, got '[1, 2, 3]'");
  CHECK(errorOf([&] { a.positive("neg"); }) == "/cfg/top.yaml: a.neg: expected a positive number, got '-1'");
  CHECK(errorOf([&] { a.numbers("v", 2); }) == "/cfg/top.yaml: a.v: expected a list of 2 finite numbers, got '[1, 2, 3]'");
  CHECK(errorOf([&] { a.child("n"); }) == "/cfg/top.yaml: a.n: expected a map, got '2.5'");
  CHECK(errorOf([&] { a.fail("s", "too polite"); }) == "/cfg/top.yaml: a.s: too polite, got 'hello'");
  CHECK(errorOf([&] { l[0].number("y"); }) == "/cfg/top.yaml: l[0].y: missing required key");
}

TEST_CASE("loadConfig: the top-level file and the files it names", "[config]") {
  test::TempDir dir("core_config_");
  // the repo's own pushgrasp.yaml, table.yaml and objects.yaml with stand-in robot/planner/learner
  const fs::path src = fs::path(PUSHGRASP_SOURCE_DIR) / "config";
  for (const char* f : {"pushgrasp.yaml", "table.yaml", "objects.yaml"}) fs::copy_file(src / f, dir.path / f);
  for (const char* f : {"planner.yaml", "learner.yaml"}) dir.write(f, "x: 1\n");
  dir.write("robot.yaml", "robot: {name: standin_arm}\n");
  const Config c = loadConfig(dir.path / "pushgrasp.yaml");
  CHECK(c.file == (dir.path / "pushgrasp.yaml").lexically_normal());
  CHECK(c.robot_file == dir.path / "robot.yaml");
  CHECK(c.planner_file == dir.path / "planner.yaml");
  CHECK(c.learner_file == dir.path / "learner.yaml");
  CHECK(c.data_dir == (dir.path / ".." / "build" / "data").lexically_normal());
  CHECK(c.map_file == c.data_dir / "standin_arm.pgmap");  // the default: <data_dir>/<robot name>.pgmap
  CHECK(c.model_dir == c.data_dir / "models");
  CHECK(c.table.nx() * c.table.ny() * c.table.nz() == 600);
  CHECK(c.objects.size() == 10);
  CHECK(c.object(ObjectClass::SSL).dims.z == Approx(0.10));
  CHECK(className(c.object(ObjectClass::LLL).cls) == "LLL");

  // a named file that does not exist
  fs::remove(dir.path / "planner.yaml");
  CHECK(errorOf([&] { loadConfig(dir.path / "pushgrasp.yaml"); }) ==
        (dir.path / "pushgrasp.yaml").string() + ": planner: no such file " +
            (dir.path / "planner.yaml").string() + ", got 'planner.yaml'");
  dir.write("planner.yaml", "x: 1\n");
  // an error inside a named file names that file
  dir.write("table.yaml", replaced(kTable, "max_height_m: 0.18", "max_height_m: high"));
  CHECK(errorOf([&] { loadConfig(dir.path / "pushgrasp.yaml"); }) ==
        (dir.path / "table.yaml").string() + ": table.max_height_m: expected a positive number, got 'high'");
  // an object without its class
  Config partial = c;
  partial.objects.erase(partial.objects.begin());
  CHECK_THAT(errorOf([&] { partial.object(ObjectClass::SSS); }), Catch::Contains("no object of class SSS"));
}

TEST_CASE("defaultConfigPath: $PUSHGRASP_CONFIG, else the source tree", "[config]") {
  const char* old = std::getenv("PUSHGRASP_CONFIG");
  const std::string saved = old ? old : "";
  ::unsetenv("PUSHGRASP_CONFIG");
  CHECK(defaultConfigPath() == fs::path(PUSHGRASP_SOURCE_DIR) / "config" / "pushgrasp.yaml");
  ::setenv("PUSHGRASP_CONFIG", "/tmp/other.yaml", 1);
  CHECK(defaultConfigPath() == fs::path("/tmp/other.yaml"));
  if (old) {
    ::setenv("PUSHGRASP_CONFIG", saved.c_str(), 1);
  } else {
    ::unsetenv("PUSHGRASP_CONFIG");
  }
}

TEST_CASE("the repository's config/pushgrasp.yaml loads and is section V", "[config]") {
  const fs::path file = fs::path(PUSHGRASP_SOURCE_DIR) / "config" / "pushgrasp.yaml";
  const Config c = loadConfig(file);
  CHECK(c.robot_file.filename() == "robot.yaml");
  CHECK(c.planner_file.filename() == "planner.yaml");
  CHECK(c.learner_file.filename() == "learner.yaml");
  CHECK(c.data_dir == (fs::path(PUSHGRASP_SOURCE_DIR) / "build" / "data").lexically_normal());
  CHECK(c.map_file == c.data_dir / "iCubLisboa01.pgmap");
  CHECK(c.model_dir == c.data_dir / "models");
  CHECK(c.table.nx() == 10);
  CHECK(c.table.ny() == 10);
  CHECK(c.table.nz() == 6);
  CHECK(c.table.D_m == Approx(0.03));
  CHECK(c.table.push_length_m == Approx(0.03));
  CHECK(c.objects.size() == 10);
}

// --- limits of the reader (issue 19, causes 8, 9, 10; issue 12's unknown keys) ------------------

TEST_CASE("an unknown key anywhere is refused with its path", "[config][keys]") {
  const ConfigReader r = ConfigReader::parse(
      "robot:\n  name: arm\n  reach: {restarts: 1, restrats: 2}\n  seeds: [{joints_deg: [1]}]\n", "robot.yaml");
  const ConfigReader robot = r.child("robot");
  (void)robot.string("name");
  const ConfigReader reach = robot.child("reach");
  (void)reach.integer("restarts", 0, 10);
  (void)reach.has("center_rounds");  // an optional key, absent
  // the section `seeds` was only tested with has(): it counts as read as a whole
  CHECK(robot.has("seeds"));
  CHECK(errorOf([&] { r.checkAllRead(); }) == "robot.yaml: robot.reach.restrats: unknown key (did you mean 'restarts'?)");
  (void)reach.integer("restrats", 0, 10);
  CHECK_NOTHROW(r.checkAllRead());
  // at the top level, in a list element, with no near key
  const ConfigReader t = ConfigReader::parse("table: {a: 1}\ntabel: 2\n", "t.yaml");
  (void)t.child("table").number("a");
  CHECK(errorOf([&] { t.checkAllRead(); }) == "t.yaml: tabel: unknown key (did you mean 'table'?)");
  const ConfigReader o = ConfigReader::parse("objects:\n  - {name: a, mas_kg: 1}\n", "o.yaml");
  for (const auto& e : o.list("objects")) (void)e.string("name");
  CHECK(errorOf([&] { o.checkAllRead(); }) == "o.yaml: objects[0].mas_kg: unknown key");
}

TEST_CASE("the shipped table and objects files have no unknown key, a typo is refused by loadConfig", "[config][keys]") {
  CHECK_NOTHROW(loadConfig(fs::path(PUSHGRASP_SOURCE_DIR) / "config" / "pushgrasp.yaml"));
  test::TempDir dir("core_config_");
  for (const char* f : {"pushgrasp.yaml", "robot.yaml", "planner.yaml", "learner.yaml", "objects.yaml"})
    fs::copy_file(fs::path(PUSHGRASP_SOURCE_DIR) / "config" / f, dir.path / f);
  dir.write("table.yaml", replaced(kTable, "  D_m: 0.03\n", "  D_m: 0.03\n  cel_size_m: 0.02\n"));
  CHECK(errorOf([&] { loadConfig(dir.path / "pushgrasp.yaml"); }) ==
        (dir.path / "table.yaml").string() + ": table.cel_size_m: unknown key (did you mean 'cell_size_m'?)");
  dir.write("table.yaml", kTable);
  std::ofstream(dir.path / "pushgrasp.yaml", std::ios::app) << "map_fle: x.pgmap\n";
  CHECK(errorOf([&] { loadConfig(dir.path / "pushgrasp.yaml"); }) ==
        (dir.path / "pushgrasp.yaml").string() + ": map_fle: unknown key (did you mean 'map_file'?)");
}

TEST_CASE("duplicate keys are refused with their line", "[config][limits]") {
  CHECK(errorOf([] { ConfigReader::parse("table:\n  size_x_m: 0.3\n  size_x_m: 0.5\n", "t.yaml"); }) ==
        "t.yaml:3: table.size_x_m: duplicate key");
  CHECK(errorOf([] { ConfigReader::parse("a: 1\nb: 2\na: 3\n", "t.yaml"); }) == "t.yaml:3: a: duplicate key");
}

TEST_CASE("an alias bomb is refused at once, naming the file and key", "[config][limits]") {
  // nine levels of nine aliases: 9^9 = 387 million nodes when expanded
  // (built by appends: GCC 12 -Wrestrict misfires on "literal" + string)
  std::string bomb = "a0: &a0 [x, x, x, x, x, x, x, x, x]\n";
  std::vector<std::string> lines{bomb};
  for (int i = 1; i <= 9; ++i) {
    std::string line;
    line.append("a").append(std::to_string(i)).append(": &a").append(std::to_string(i)).append(" [");
    for (int k = 0; k < 9; ++k) line.append(k ? ", " : "").append("*a").append(std::to_string(i - 1));
    line.append("]\n");
    lines.push_back(line);
    bomb += line;
  }
  const auto t0 = std::chrono::steady_clock::now();
  CHECK_THAT(errorOf([&] { ConfigReader::parse(bomb, "bomb.yaml"); }),
             Catch::StartsWith("bomb.yaml: a") && Catch::Contains("more than 100000 YAML nodes with aliases expanded"));
  // inside the objects list too (the loader never sees it): anchors of 74,000 nodes in all, then
  // a list naming the largest twice
  std::string small;
  for (int i = 0; i <= 4; ++i) small += lines[static_cast<std::size_t>(i)];
  CHECK_THAT(errorOf([&] { ConfigReader::parse(small + "objects: [*a4, *a4]\n", "objects.yaml"); }),
             Catch::StartsWith("objects.yaml: objects[") && Catch::Contains("YAML nodes"));
  // an error message about a big value renders only its beginning
  std::string wide = "v: [";
  for (int i = 0; i < 20000; ++i) wide.append(i ? ", 1" : "1");
  const ConfigReader w = ConfigReader::parse(wide + "]\n", "w.yaml");
  CHECK(errorOf([&] { (void)w.number("v"); }).size() < 200);
  CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(5));  // generous: it takes milliseconds
}

TEST_CASE("a config that is a device, a FIFO or too big is refused without reading it", "[config][limits]") {
  CHECK(errorOf([] { ConfigReader::load("/dev/zero"); }) ==
        "cannot read /dev/zero: not a regular file (a device, FIFO or socket)");
  test::TempDir dir("core_config_");
  const fs::path fifo = dir.path / "fifo.yaml";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  CHECK_THAT(errorOf([&] { ConfigReader::load(fifo); }), Catch::EndsWith("not a regular file (a device, FIFO or socket)"));
  const fs::path big = dir.write("big.yaml", "a: '" + std::string(kMaxConfigBytes, 'x') + "'\n");
  CHECK_THAT(errorOf([&] { ConfigReader::load(big); }), Catch::Contains("more than the limit of 1048576"));
}

TEST_CASE("table quantities have upper bounds, the grid has a size limit", "[config][limits]") {
  CHECK_THAT(errorOf([] { table(replaced(kTable, "size_x_m: 0.30", "size_x_m: 1.0e9")); }),
             Catch::StartsWith("config/table.yaml: table.size_x_m: expected a number in [0.01, 10]"));
  CHECK_THAT(errorOf([] { table(replaced(kTable, "cell_size_m: 0.03", "cell_size_m: 0.0001")); }),
             Catch::StartsWith("config/table.yaml: table.cell_size_m: expected a number in [0.005, 1]"));
  // 10 x 10 m in 5 mm cells, 3 m high: 4 billion cells
  const std::string huge = replaced(replaced(replaced(replaced(kTable, "size_x_m: 0.30", "size_x_m: 10"), "size_y_m: 0.30",
                                                      "size_y_m: 10"), "cell_size_m: 0.03", "cell_size_m: 0.005"),
                                    "max_height_m: 0.18", "max_height_m: 3");
  CHECK_THAT(errorOf([&] { table(huge); }), Catch::Contains("cells (2000 x 2000 x 600), more than 200000"));
  CHECK_THAT(errorOf([] { table(replaced(kTable, "max_height_m: 0.18", "max_height_m: 1e300")); }),
             Catch::Contains("table.max_height_m: expected a number in"));
}
