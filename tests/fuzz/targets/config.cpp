// The YAML config loaders: core::ConfigReader::parse, the table and objects sections,
// planning::loadPlannerParams, physics::parseLearnerConfig, and kinematics::makeRobot's robot
// section (with the small test arm's URDF).
#include "../fuzz_common.hpp"

#include "pushgrasp/core/config.hpp"
#include "pushgrasp/kinematics/robot.hpp"
#include "pushgrasp/physics/settings.hpp"
#include "pushgrasp/planning/params.hpp"

#include <fstream>
#include <iterator>
#include <stdexcept>

#ifndef PUSHGRASP_SOURCE_DIR
#error "PUSHGRASP_SOURCE_DIR must be defined"
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace core = pushgrasp::core;
  static const std::string urdf = [] {
    std::ifstream in(PUSHGRASP_SOURCE_DIR "/tests/data/test_arm.urdf");
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }();
  static const core::TableConfig table = [] {
    return core::loadTableConfig(core::ConfigReader::load(PUSHGRASP_SOURCE_DIR "/config/table.yaml"));
  }();
  const std::string text(reinterpret_cast<const char*>(data), size);
  core::ConfigReader r = [&] {
    try {
      return core::ConfigReader::parse(text, "fuzz.yaml");
    } catch (const std::exception&) {
      return core::ConfigReader::parse("{}", "empty.yaml");
    }
  }();
  try {
    const core::TableConfig t = core::loadTableConfig(r);
    (void)core::loadObjects(r, t.D_m);
  } catch (const std::exception&) {
  }
  try {
    (void)core::loadObjects(r, table.D_m);
  } catch (const std::exception&) {
  }
  try {
    (void)pushgrasp::planning::loadPlannerParams(r);
  } catch (const std::exception&) {
  }
  try {
    (void)pushgrasp::physics::parseLearnerConfig(text, "fuzz.yaml");
  } catch (const std::exception&) {
  }
  try {
    (void)pushgrasp::kinematics::makeRobot(r.child("robot"), urdf, "test_arm.urdf", table);
  } catch (const std::exception&) {
  }
  return 0;
}
