// YAML configuration: the validating reader and the sections core owns (table, objects, the
// top-level file). Every error names the file, the dotted key and the offending value.

#include "pushgrasp/core/config.hpp"

#include "pushgrasp/core/util.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <system_error>


namespace pushgrasp::core {

namespace {

// flow-style text of a node: scalars as written, [a, b] and {k: v}; stops once the text is long
// enough for a message (an alias bomb is never expanded here)
void render(const YAML::Node& n, std::string& out) {
  if (!n.IsDefined() || n.IsNull() || out.size() > 100) return;
  if (n.IsScalar()) {
    out += n.Scalar();
  } else if (n.IsSequence()) {
    out += '[';
    bool first = true;
    for (const auto& e : n) {
      if (out.size() > 100) break;
      if (!first) out += ", ";
      first = false;
      render(e, out);
    }
    out += ']';
  } else if (n.IsMap()) {
    out += '{';
    bool first = true;
    for (const auto& kv : n) {
      if (out.size() > 100) break;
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

std::string joinKey(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

// the document's shape: every key a plain scalar, no key twice in a map, at most
// kMaxConfigNodes nodes with aliases expanded (the walk stops at the limit)
void checkTree(const YAML::Node& n, const std::string& path, const std::string& name, std::size_t& budget) {
  if (budget == 0) {
    throw std::invalid_argument(name + ": " + (path.empty() ? std::string("the document") : path) +
                                ": more than " + std::to_string(kMaxConfigNodes) +
                                " YAML nodes with aliases expanded (an alias bomb?)");
  }
  --budget;
  if (n.IsMap()) {
    std::set<std::string> keys;
    for (const auto& kv : n) {
      const std::string line = std::to_string(kv.first.Mark().line + 1);
      if (!kv.first.IsScalar()) {
        throw std::invalid_argument(name + ":" + line + ": " + (path.empty() ? "the document" : path) +
                                    ": a key must be a plain name");
      }
      const std::string p = joinKey(path, kv.first.Scalar());
      if (!keys.insert(kv.first.Scalar()).second) throw std::invalid_argument(name + ":" + line + ": " + p + ": duplicate key");
      checkTree(kv.second, p, name, budget);
    }
  } else if (n.IsSequence()) {
    std::size_t i = 0;
    for (const auto& e : n) checkTree(e, path + "[" + std::to_string(i++) + "]", name, budget);
  }
}

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

}  // namespace

// --- ConfigReader ----------------------------------------------------------------------------

struct ConfigReader::Seen {
  std::set<std::string> read;     // dotted paths of the keys an accessor read (or found with has)
  std::set<std::string> entered;  // sections opened with child() / list(), and list elements
  std::set<std::string> asked;    // every key asked for, present or not (for suggestions)
};

ConfigReader::ConfigReader(YAML::Node node, std::filesystem::path file, std::string prefix,
                           std::shared_ptr<Seen> seen)
    : node_(std::move(node)), file_(std::move(file)), prefix_(std::move(prefix)), seen_(std::move(seen)) {}

ConfigReader ConfigReader::load(const std::filesystem::path& file) {
  // a regular file of bounded size (no device, FIFO or folder; nothing read without limit)
  return parse(readFile(file, kMaxConfigBytes), file.string());
}

ConfigReader ConfigReader::parse(const std::string& text, const std::string& name) {
  if (text.size() > kMaxConfigBytes) {
    throw std::invalid_argument(name + ": " + std::to_string(text.size()) + " bytes, more than the limit of " +
                                std::to_string(kMaxConfigBytes));
  }
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw std::invalid_argument(name + ":" + std::to_string(e.mark.line + 1) + ":" +
                                std::to_string(e.mark.column + 1) + ": malformed YAML: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(name + ": malformed YAML: " + e.msg);
  }
  std::size_t budget = kMaxConfigNodes;
  checkTree(root, "", name, budget);
  if (root.IsNull()) {
    root = YAML::Node(YAML::NodeType::Map);
  } else if (!root.IsMap()) {
    throw std::invalid_argument(name + ": expected a YAML map at the top level, got '" +
                                valueText(root) + "'");
  }
  return ConfigReader(root, std::filesystem::path(name), "", std::make_shared<Seen>());
}

std::string ConfigReader::full(const std::string& key) const { return joinKey(prefix_, key); }

YAML::Node ConfigReader::get(const std::string& key) const {
  if (!has(key)) {
    // a required key that is missing beside a near one no loader read: that one is the typo
    if (node_.IsMap()) {
      for (const auto& kv : node_) {
        const std::string k = kv.first.Scalar();
        const std::size_t d = editDistance(k, key);
        if (k != key && d <= 2 && 3 * d <= key.size() && !seen_->read.count(full(k)))
          throw std::invalid_argument(file_.string() + ": " + full(k) + ": unknown key (did you mean '" + key + "'?)");
      }
    }
    fail(key, "missing required key");
  }
  return node_[key];
}

bool ConfigReader::has(const std::string& key) const {
  seen_->asked.insert(full(key));
  if (!node_.IsMap()) return false;
  const YAML::Node& n = node_;
  if (!n[key].IsDefined()) return false;
  seen_->read.insert(full(key));
  return true;
}

void ConfigReader::checkAllRead() const { checkNode(node_, prefix_); }

void ConfigReader::checkNode(const YAML::Node& n, const std::string& path) const {
  if (n.IsMap()) {
    for (const auto& kv : n) {
      const std::string key = kv.first.Scalar();
      const std::string p = joinKey(path, key);
      if (!seen_->read.count(p)) {
        // the nearest key this loader knows at the same place
        const std::string base = path.empty() ? "" : path + ".";
        std::string best;
        std::size_t best_d = 3;
        for (auto it = seen_->asked.lower_bound(base); it != seen_->asked.end() && it->rfind(base, 0) == 0; ++it) {
          const std::string name = it->substr(base.size());
          if (name.find_first_of(".[") != std::string::npos) continue;
          const std::size_t d = editDistance(name, key);
          if (d < best_d) {
            best_d = d;
            best = name;
          }
        }
        throw std::invalid_argument(file_.string() + ": " + p + ": unknown key" +
                                    (best.empty() ? std::string() : " (did you mean '" + best + "'?)"));
      }
      if (seen_->entered.count(p)) checkNode(kv.second, p);
    }
  } else if (n.IsSequence()) {
    std::size_t i = 0;
    for (const auto& e : n) {
      const std::string p = path + "[" + std::to_string(i++) + "]";
      if (seen_->entered.count(p)) checkNode(e, p);
    }
  }
}

void ConfigReader::fail(const std::string& key, const std::string& what) const {
  std::string msg = file_.string() + ": " + full(key) + ": " + what;
  if (node_.IsMap() && node_[key].IsDefined()) {
    const YAML::Node& n = node_;
    msg += ", got '" + valueText(n[key]) + "'";
  }
  throw std::invalid_argument(msg);
}

ConfigReader ConfigReader::child(const std::string& key) const {
  const YAML::Node n = get(key);
  if (!n.IsMap()) fail(key, "expected a map");
  seen_->entered.insert(full(key));
  return ConfigReader(n, file_, full(key), seen_);
}

std::vector<ConfigReader> ConfigReader::list(const std::string& key) const {
  const YAML::Node n = get(key);
  if (!n.IsSequence()) fail(key, "expected a list of maps");
  const std::string base = full(key);
  seen_->entered.insert(base);
  std::vector<ConfigReader> out;
  std::size_t i = 0;
  for (const auto& e : n) {
    const std::string p = base + "[" + std::to_string(i++) + "]";
    if (!e.IsMap()) {
      throw std::invalid_argument(file_.string() + ": " + p + ": expected a map, got '" + valueText(e) + "'");
    }
    seen_->entered.insert(p);
    out.push_back(ConfigReader(e, file_, p, seen_));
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

std::uint64_t ConfigReader::seed(const std::string& key) const {
  const YAML::Node n = get(key);
  const std::string what = "expected a seed, an integer in [0, 18446744073709551615]";
  if (!n.IsScalar()) fail(key, what);
  const std::string& text = n.Scalar();
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size()) fail(key, what);
  return v;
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

std::vector<std::string> ConfigReader::strings(const std::string& key) const {
  const YAML::Node n = get(key);
  const std::string what = "expected a list of strings";
  if (!n.IsSequence()) fail(key, what);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsScalar()) fail(key, what);
    out.push_back(n[i].Scalar());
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
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("PUSHGRASP_CONFIG"); env != nullptr && *env != '\0') return fs::path(env);
  // beside the running program: <prefix>/bin/../share/pushgrasp/config (an install, or the build
  // tree, where share/pushgrasp/config links to the checkout's config/), symlinks resolved so
  // that the file's relative paths are read from its real folder
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path candidate = exe.parent_path() / ".." / "share" / "pushgrasp" / "config" / "pushgrasp.yaml";
    if (fs::exists(candidate, ec)) {
      const fs::path real = fs::canonical(candidate, ec);
      if (!ec) return real;
    }
  }
  return fs::path("config") / "pushgrasp.yaml";  // a checkout's working directory
}

TableConfig loadTableConfig(const ConfigReader& r) {
  const ConfigReader t = r.child("table");
  TableConfig c;
  // upper bounds: a table top a robot arm can serve, cells no finer than 5 mm
  const auto bounded = [&t](const char* key, double lo, double hi) {
    const double v = t.positive(key);
    if (v < lo || v > hi) t.fail(key, "expected a number in [" + fmt(lo) + ", " + fmt(hi) + "]");
    return v;
  };
  c.size_x_m = bounded("size_x_m", 0.01, kMaxTableSizeM);
  c.size_y_m = bounded("size_y_m", 0.01, kMaxTableSizeM);
  c.thickness_m = bounded("thickness_m", 1e-3, 1.0);
  c.max_height_m = bounded("max_height_m", 1e-3, 3.0);
  c.cell_size_m = bounded("cell_size_m", kMinCellSizeM, 1.0);
  c.push_length_m = bounded("push_length_m", 1e-3, 1.0);
  c.D_m = bounded("D_m", 1e-3, 1.0);
  // cross-field checks
  if (c.cell_size_m > std::min(c.size_x_m, c.size_y_m)) {
    t.fail("cell_size_m", "must not exceed the table size (" + fmt(c.size_x_m) + " x " +
                              fmt(c.size_y_m) + " m)");
  }
  if (c.max_height_m + 1e-9 < c.cell_size_m) {
    t.fail("max_height_m", "must be at least one cell (cell_size_m = " + fmt(c.cell_size_m) + ")");
  }
  const double cells = static_cast<double>(c.nx()) * c.ny() * c.nz();
  if (cells > static_cast<double>(kMaxGridCells)) {
    t.fail("cell_size_m", "makes a grid of " + fmt(cells) + " cells (" + std::to_string(c.nx()) + " x " +
                              std::to_string(c.ny()) + " x " + std::to_string(c.nz()) + "), more than " +
                              std::to_string(kMaxGridCells));
  }
  t.checkAllRead();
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
      if (!(v > 0) || v > 1.0) o.fail("dims_m", "expected three sides in (0, 1] metres");
    }
    s.dims = canonicalDims(d[0], d[1], d[2]);
    const ObjectClass actual = classify(s.dims, D);
    if (actual != s.cls) {
      o.fail("class", "does not match dims_m (table I with D = " + fmt(D) + " m gives " +
                          className(actual) + ")");
    }
    s.mass_kg = o.positive("mass_kg");
    if (s.mass_kg > 100) o.fail("mass_kg", "expected a mass in (0, 100] kg");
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
  // $PUSHGRASP_DATA_DIR moves generated data elsewhere (an installed, read-only prefix)
  if (const char* env = std::getenv("PUSHGRASP_DATA_DIR"); env != nullptr && *env != '\0') c.data_dir = env;
  // default map: <data_dir>/<robot name>.pgmap, so a second robot never overwrites the first's
  std::filesystem::path map_file;
  if (r.has("map_file")) {
    map_file = r.string("map_file");
  } else {
    const ConfigReader robot = ConfigReader::load(c.robot_file);
    if (!robot.has("robot")) r.fail("map_file", "not given, and " + c.robot_file.string() + " has no robot.name to name it after");
    const ConfigReader section = robot.child("robot");
    const std::string name = section.string("name");
    const bool safe = !name.empty() && name.find("..") == std::string::npos &&
                      std::all_of(name.begin(), name.end(), [](char ch) {
                        return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.';
                      });
    if (!safe) section.fail("name", "expected letters, digits, '_', '-' or '.' (it names the default map file)");
    map_file = name + ".pgmap";
  }
  const std::filesystem::path model_dir(r.string("model_dir"));
  c.map_file = (map_file.is_absolute() ? map_file : c.data_dir / map_file).lexically_normal();
  c.model_dir = (model_dir.is_absolute() ? model_dir : c.data_dir / model_dir).lexically_normal();
  // table and objects live in their own files (each with a top-level `table:` / `objects:` key)
  const ConfigReader table = ConfigReader::load(existing("table"));
  c.table = loadTableConfig(table);
  table.checkAllRead();
  const ConfigReader objects = ConfigReader::load(existing("objects"));
  c.objects = loadObjects(objects, c.table.D_m);
  objects.checkAllRead();
  r.checkAllRead();  // a key no loader read (a typo) is refused with its path
  return c;
}

std::filesystem::path modelFile(const Config& cfg, ObjectClass cls) {
  return cfg.model_dir / (className(cls) + ".pgmodel");
}

std::string missingModelMessage(const std::filesystem::path& file, ObjectClass cls) {
  const std::string c = className(cls);
  if (file.filename() == c + ".pgmodel") {
    const std::string dir = file.parent_path().empty() ? "." : file.parent_path().string();
    return "no model at " + file.string() + " (make it with: pushgrasp-learn all --class " + c + " --out-dir " + dir + ")";
  }
  return "no model at " + file.string() + " (make it with: pushgrasp-learn push --class " + c + " --out " +
         file.string() + " && pushgrasp-learn grasp --class " + c + " --out " + file.string() + ")";
}

std::string missingMapMessage(const std::filesystem::path& file) {
  return "no map at " + file.string() + " (make it with: pushgrasp-reach build --out " + file.string() + ")";
}

}  // namespace pushgrasp::core
