// YAML configuration: the validating reader and the sections core owns (table, objects, the
// top-level file). Every error names the file, the dotted key and the offending value.

#include "pushgrasp/core/config.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <system_error>

#ifndef PUSHGRASP_SOURCE_DIR
#error "PUSHGRASP_SOURCE_DIR must be defined (libs/core/CMakeLists.txt)"
#endif

namespace pushgrasp::core {

namespace {

// flow-style text of a node: scalars as written, [a, b] and {k: v}
void render(const YAML::Node& n, std::string& out) {
  if (!n.IsDefined() || n.IsNull()) return;
  if (n.IsScalar()) {
    out += n.Scalar();
  } else if (n.IsSequence()) {
    out += '[';
    for (std::size_t i = 0; i < n.size(); ++i) {
      if (i > 0) out += ", ";
      render(n[i], out);
    }
    out += ']';
  } else if (n.IsMap()) {
    out += '{';
    bool first = true;
    for (const auto& kv : n) {
      if (!first) out += ", ";
      first = false;
      render(kv.first, out);
      out += ": ";
      render(kv.second, out);
    }
    out += '}';
  }
}

// a short text of a node for messages
std::string valueText(const YAML::Node& n) {
  std::string s;
  render(n, s);
  if (s.size() > 80) s = s.substr(0, 77) + "...";
  return s;
}

std::string fmt(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

bool scalarNumber(const YAML::Node& n, double& out) {
  if (!n.IsScalar()) return false;
  try {
    out = n.as<double>();
  } catch (const YAML::Exception&) {
    return false;
  }
  return true;
}

}  // namespace

// --- ConfigReader ----------------------------------------------------------------------------

ConfigReader::ConfigReader(YAML::Node node, std::filesystem::path file, std::string prefix)
    : node_(std::move(node)), file_(std::move(file)), prefix_(std::move(prefix)) {}

ConfigReader ConfigReader::load(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::error_code ec;
  if (!in || std::filesystem::is_directory(file, ec)) {
    const bool exists = std::filesystem::exists(file, ec);
    throw std::invalid_argument("cannot read " + file.string() + ": " +
                                (exists ? "not a readable file" : "no such file"));
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), file.string());
}

ConfigReader ConfigReader::parse(const std::string& text, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw std::invalid_argument(name + ":" + std::to_string(e.mark.line + 1) + ":" +
                                std::to_string(e.mark.column + 1) + ": malformed YAML: " + e.msg);
  }
  if (root.IsNull()) {
    root = YAML::Node(YAML::NodeType::Map);
  } else if (!root.IsMap()) {
    throw std::invalid_argument(name + ": expected a YAML map at the top level, got '" +
                                valueText(root) + "'");
  }
  return ConfigReader(root, std::filesystem::path(name), "");
}

YAML::Node ConfigReader::get(const std::string& key) const {
  if (!has(key)) fail(key, "missing required key");
  return node_[key];
}

bool ConfigReader::has(const std::string& key) const {
  if (!node_.IsMap()) return false;
  const YAML::Node& n = node_;
  return n[key].IsDefined();
}

void ConfigReader::fail(const std::string& key, const std::string& what) const {
  const std::string full = prefix_.empty() ? key : prefix_ + "." + key;
  std::string msg = file_.string() + ": " + full + ": " + what;
  if (has(key)) {
    const YAML::Node& n = node_;
    msg += ", got '" + valueText(n[key]) + "'";
  }
  throw std::invalid_argument(msg);
}

ConfigReader ConfigReader::child(const std::string& key) const {
  const YAML::Node n = get(key);
  if (!n.IsMap()) fail(key, "expected a map");
  return ConfigReader(n, file_, prefix_.empty() ? key : prefix_ + "." + key);
}

std::vector<ConfigReader> ConfigReader::list(const std::string& key) const {
  const YAML::Node n = get(key);
  if (!n.IsSequence()) fail(key, "expected a list of maps");
  const std::string base = prefix_.empty() ? key : prefix_ + "." + key;
  std::vector<ConfigReader> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string p = base + "[" + std::to_string(i) + "]";
    if (!n[i].IsMap()) {
      throw std::invalid_argument(file_.string() + ": " + p + ": expected a map, got '" +
                                  valueText(n[i]) + "'");
    }
    out.push_back(ConfigReader(n[i], file_, p));
  }
  return out;
}

double ConfigReader::number(const std::string& key) const {
  double v = 0;
  if (!scalarNumber(get(key), v)) fail(key, "expected a number");
  if (!std::isfinite(v)) fail(key, "expected a finite number");
  return v;
}

double ConfigReader::number(const std::string& key, double min, double max) const {
  double v = 0;
  const std::string range = "expected a number in [" + fmt(min) + ", " + fmt(max) + "]";
  if (!scalarNumber(get(key), v) || !(v >= min && v <= max)) fail(key, range);
  return v;
}

double ConfigReader::positive(const std::string& key) const {
  double v = 0;
  if (!scalarNumber(get(key), v) || !(v > 0) || !std::isfinite(v)) {
    fail(key, "expected a positive number");
  }
  return v;
}

int ConfigReader::integer(const std::string& key, int min, int max) const {
  const YAML::Node n = get(key);
  const std::string what = "expected an integer in [" + std::to_string(min) + ", " +
                           std::to_string(max) + "]";
  long long v = 0;
  if (!n.IsScalar()) fail(key, what);
  try {
    v = n.as<long long>();
  } catch (const YAML::Exception&) {
    fail(key, what);
  }
  if (v < min || v > max) fail(key, what);
  return static_cast<int>(v);
}

bool ConfigReader::boolean(const std::string& key) const {
  const YAML::Node n = get(key);
  if (!n.IsScalar()) fail(key, "expected true or false");
  try {
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    fail(key, "expected true or false");
  }
}

std::string ConfigReader::string(const std::string& key) const {
  const YAML::Node n = get(key);
  if (!n.IsScalar() || n.Scalar().empty()) fail(key, "expected a non-empty string");
  return n.Scalar();
}

std::vector<double> ConfigReader::numbers(const std::string& key, std::size_t count) const {
  const YAML::Node n = get(key);
  const std::string what = "expected a list of " + std::to_string(count) + " finite numbers";
  if (!n.IsSequence() || n.size() != count) fail(key, what);
  std::vector<double> out;
  for (std::size_t i = 0; i < count; ++i) {
    double v = 0;
    if (!scalarNumber(n[i], v) || !std::isfinite(v)) fail(key, what);
    out.push_back(v);
  }
  return out;
}

std::filesystem::path ConfigReader::path(const std::string& key) const {
  const std::filesystem::path p(string(key));
  if (p.is_absolute()) return p.lexically_normal();
  return std::filesystem::absolute(file_.parent_path() / p).lexically_normal();
}

// --- sections ----------------------------------------------------------------------------------

int TableConfig::nx() const {
  return std::max(1, static_cast<int>(std::ceil(size_x_m / cell_size_m - 1e-9)));
}
int TableConfig::ny() const {
  return std::max(1, static_cast<int>(std::ceil(size_y_m / cell_size_m - 1e-9)));
}
int TableConfig::nz() const {
  return std::max(1, static_cast<int>(std::floor(max_height_m / cell_size_m + 1e-9)));
}

const ObjectSpec& Config::object(ObjectClass c) const {
  for (const ObjectSpec& o : objects) {
    if (o.cls == c) return o;
  }
  throw std::invalid_argument(file.string() + ": objects: no object of class " + className(c));
}

std::filesystem::path defaultConfigPath() {
  if (const char* env = std::getenv("PUSHGRASP_CONFIG"); env != nullptr && *env != '\0') {
    return std::filesystem::path(env);
  }
  return std::filesystem::path(PUSHGRASP_SOURCE_DIR) / "config" / "pushgrasp.yaml";
}

TableConfig loadTableConfig(const ConfigReader& r) {
  const ConfigReader t = r.child("table");
  TableConfig c;
  c.size_x_m = t.positive("size_x_m");
  c.size_y_m = t.positive("size_y_m");
  c.thickness_m = t.positive("thickness_m");
  c.max_height_m = t.positive("max_height_m");
  c.cell_size_m = t.positive("cell_size_m");
  c.push_length_m = t.positive("push_length_m");
  c.D_m = t.positive("D_m");
  // cross-field checks
  if (c.cell_size_m > std::min(c.size_x_m, c.size_y_m)) {
    t.fail("cell_size_m", "must not exceed the table size (" + fmt(c.size_x_m) + " x " +
                              fmt(c.size_y_m) + " m)");
  }
  if (c.max_height_m + 1e-9 < c.cell_size_m) {
    t.fail("max_height_m", "must be at least one cell (cell_size_m = " + fmt(c.cell_size_m) + ")");
  }
  return c;
}

std::vector<ObjectSpec> loadObjects(const ConfigReader& r, double D) {
  std::vector<ObjectSpec> out;
  std::set<std::string> names;
  for (const ConfigReader& o : r.list("objects")) {
    ObjectSpec s;
    s.name = o.string("name");
    if (!names.insert(s.name).second) o.fail("name", "duplicate object name");
    try {
      s.cls = classFromName(o.string("class"));
    } catch (const std::invalid_argument&) {
      o.fail("class", "unknown object class (expected one of SSS SSM SSL SMM SML MMM SLL MML MLL LLL)");
    }
    const std::vector<double> d = o.numbers("dims_m", 3);
    for (double v : d) {
      if (!(v > 0)) o.fail("dims_m", "expected three positive sides in metres");
    }
    s.dims = canonicalDims(d[0], d[1], d[2]);
    const ObjectClass actual = classify(s.dims, D);
    if (actual != s.cls) {
      o.fail("class", "does not match dims_m (table I with D = " + fmt(D) + " m gives " +
                          className(actual) + ")");
    }
    s.mass_kg = o.positive("mass_kg");
    s.friction = o.number("friction", 0.0, 10.0);
    for (const ObjectSpec& prev : out) {
      if (prev.cls == s.cls) o.fail("class", "a second object of class " + className(s.cls));
    }
    out.push_back(s);
  }
  if (out.empty()) r.fail("objects", "expected at least one object");
  std::sort(out.begin(), out.end(),
            [](const ObjectSpec& a, const ObjectSpec& b) { return a.cls < b.cls; });
  return out;
}

Config loadConfig(const std::filesystem::path& file) {
  const ConfigReader r = ConfigReader::load(file);
  Config c;
  c.file = std::filesystem::absolute(file).lexically_normal();
  // the files other libraries read: they must exist
  auto existing = [&r](const std::string& key) {
    const std::filesystem::path p = r.path(key);
    std::error_code ec;
    if (!std::filesystem::is_regular_file(p, ec)) r.fail(key, "no such file " + p.string());
    return p;
  };
  c.robot_file = existing("robot");
  c.planner_file = existing("planner");
  c.learner_file = existing("learner");
  // data locations; map_file and model_dir are relative to data_dir unless absolute
  c.data_dir = r.path("data_dir");
  const std::filesystem::path map_file(r.string("map_file"));
  const std::filesystem::path model_dir(r.string("model_dir"));
  c.map_file = (map_file.is_absolute() ? map_file : c.data_dir / map_file).lexically_normal();
  c.model_dir = (model_dir.is_absolute() ? model_dir : c.data_dir / model_dir).lexically_normal();
  // table and objects live in their own files (each with a top-level `table:` / `objects:` key)
  c.table = loadTableConfig(ConfigReader::load(existing("table")));
  c.objects = loadObjects(ConfigReader::load(existing("objects")), c.table.D_m);
  return c;
}

}  // namespace pushgrasp::core
