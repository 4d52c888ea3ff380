#pragma once
// YAML configuration: a validating reader every library uses for its own section, and the
// sections core owns (table, objects, the top-level file that names the others).
//
// Every error is a std::invalid_argument whose message names file, key and value, e.g.
//   "config/table.yaml: table.size_m: expected a positive number, got '-0.3'".

#include "pushgrasp/core/object.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace pushgrasp::core {

/// Limits of a YAML document: its size, and its nodes counted with every alias expanded (an
/// "alias bomb" of a few lines is refused at once, naming the file and key).
inline constexpr std::size_t kMaxConfigBytes = 1u << 20;
inline constexpr std::size_t kMaxConfigNodes = 100000;

/// A node of a YAML file plus where it came from, with typed, validated accessors.
///
/// The reader remembers which keys its loader read (every accessor, `has` included, marks its
/// key). `checkAllRead()` then refuses the first key of the document the loader never read:
/// "FILE: robot.reach.restrats: unknown key (did you mean 'restarts'?)". A section the loader
/// entered (`child`, `list`) is checked key by key; one it only tested with `has` or read as a
/// value counts as read as a whole.
class ConfigReader {
 public:
  /// Loads and parses a regular file of at most kMaxConfigBytes. Throws std::invalid_argument
  /// for a missing, special or oversized file, bad YAML, duplicate keys or too many nodes.
  static ConfigReader load(const std::filesystem::path& file);
  /// Parses text (for tests); `name` stands in for the file name in messages.
  static ConfigReader parse(const std::string& text, const std::string& name);

  /// Throws std::invalid_argument for the first key below this node that no accessor read.
  /// Every loader of a whole file calls it on the file's root when it is done.
  void checkAllRead() const;

  bool has(const std::string& key) const;
  ConfigReader child(const std::string& key) const;  // must be a map
  std::vector<ConfigReader> list(const std::string& key) const;  // must be a sequence of maps
  double number(const std::string& key) const;
  double number(const std::string& key, double min, double max) const;  // inclusive range
  double positive(const std::string& key) const;                         // > 0
  int integer(const std::string& key, int min, int max) const;
  /// A random seed: any integer in [0, 2^64 - 1], as the apps' --seed takes.
  std::uint64_t seed(const std::string& key) const;
  bool boolean(const std::string& key) const;
  std::string string(const std::string& key) const;
  std::vector<double> numbers(const std::string& key, std::size_t count) const;  // fixed length
  std::vector<std::string> strings(const std::string& key) const;  // a list of scalars
  /// A path relative to the file's folder, made absolute.
  std::filesystem::path path(const std::string& key) const;
  /// Throws the standard message for `key` with the offending value (for custom checks).
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

  const std::filesystem::path& file() const { return file_; }
  const std::string& prefix() const { return prefix_; }  // dotted key path of this node

 private:
  struct Seen;  // the keys read and the sections entered, shared by a document's readers
  ConfigReader(YAML::Node node, std::filesystem::path file, std::string prefix, std::shared_ptr<Seen> seen);
  YAML::Node get(const std::string& key) const;
  std::string full(const std::string& key) const;
  void checkNode(const YAML::Node& n, const std::string& path) const;
  YAML::Node node_;
  std::filesystem::path file_;
  std::string prefix_;
  std::shared_ptr<Seen> seen_;
};

/// Bounds of the table section: a side of at most 10 m, cells of at least 5 mm, and a grid of at
/// most this many cells (the paper's table has 600).
inline constexpr double kMaxTableSizeM = 10.0;
inline constexpr double kMinCellSizeM = 0.005;
inline constexpr long kMaxGridCells = 200000;

/// The table and its grid (section II-A, V-B). World frame W: a table corner, x and y along
/// the edges, z up, table top at z = 0.
struct TableConfig {
  double size_x_m = 0.30;       // table top extent along W x
  double size_y_m = 0.30;       // along W y
  double thickness_m = 0.03;    // table top slab (for collision and physics)
  double max_height_m = 0.18;   // gripper height covered by the reach maps
  double cell_size_m = 0.03;    // grid cell (x, y, z)
  double push_length_m = 0.03;  // push length = local grid cell size
  double D_m = kDefaultD;       // object discretization constant
  int nx() const;  // cells along x
  int ny() const;
  int nz() const;  // max_height / cell size
};

/// One example object per class (config/objects.yaml).
struct ObjectSpec {
  std::string name;
  ObjectClass cls = ObjectClass::SSL;
  ObjectDims dims;        // canonical (sorted) dims, m
  double mass_kg = 0.1;
  double friction = 0.5;  // object-table Coulomb coefficient
};

/// config/pushgrasp.yaml: names the other files and the data locations.
struct Config {
  std::filesystem::path file;         // the top-level file itself
  std::filesystem::path robot_file;   // config/robot.yaml (libs/kinematics reads it)
  std::filesystem::path planner_file; // config/planner.yaml (libs/planning reads it)
  std::filesystem::path learner_file; // config/learner.yaml (libs/physics + apps/learn read it)
  std::filesystem::path data_dir;     // generated maps, models, logs, reports
  std::filesystem::path map_file;     // default reach map (.pgmap): map_file, else <data_dir>/<robot.name>.pgmap
  std::filesystem::path model_dir;    // default models (<class>.pgmodel)
  TableConfig table;
  std::vector<ObjectSpec> objects;    // one per class, in class order
  const ObjectSpec& object(ObjectClass c) const;  // throws if missing
};

/// The default top-level config: $PUSHGRASP_CONFIG if set, else share/pushgrasp/config/pushgrasp.yaml
/// beside the running program's bin/ folder (an install prefix, or the build tree, which links
/// it to the checkout's config/), else config/pushgrasp.yaml in the working directory.
std::filesystem::path defaultConfigPath();
/// Loads and validates the top-level config with its table and objects sections. Paths are
/// relative to the file's folder; map_file and model_dir relative to data_dir. The robot,
/// planner, learner, table and objects files must exist. Throws std::invalid_argument.
Config loadConfig(const std::filesystem::path& file);
/// The `table:` map of `r` (r is the document holding the key, e.g. config/table.yaml);
/// every field required and positive. Throws std::invalid_argument.
TableConfig loadTableConfig(const ConfigReader& r);
/// The `objects:` list of `r` (the document holding the key, e.g. config/objects.yaml), sorted
/// in class order; each class must agree with its dims under table I with constant D, at most
/// one object per class. Throws std::invalid_argument.
std::vector<ObjectSpec> loadObjects(const ConfigReader& r, double D);

/// The one rule for model files: <model_dir>/<CLASS>.pgmodel holds the push and the grasp model
/// of one object class (what pushgrasp-plan, -exec and -learn serve load by default).
std::filesystem::path modelFile(const Config& cfg, ObjectClass cls);
/// "no model at FILE (make it with: ...)", the command writing exactly FILE with both sections.
std::string missingModelMessage(const std::filesystem::path& file, ObjectClass cls);
/// "no map at FILE (make it with: pushgrasp-reach build --out FILE)".
std::string missingMapMessage(const std::filesystem::path& file);

}  // namespace pushgrasp::core
