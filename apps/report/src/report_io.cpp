#include "report_io.hpp"

#include "pushgrasp/core/util.hpp"
#include "pushgrasp/messaging/files.hpp"

#include <fstream>
#include <stdexcept>
#include <system_error>

namespace pushgrasp::report {

namespace {
void mustExist(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw std::invalid_argument("cannot read " + file.string() + ": no such file");
}
}  // namespace

planning::Plan readPlan(const std::filesystem::path& file) {
  mustExist(file);
  return messaging::loadPlan(file);
}

reachability::ReachMap readReachMap(const std::filesystem::path& file) {
  mustExist(file);
  return messaging::loadReachMap(file);
}

learning::PushModel readPushModel(const std::filesystem::path& file) {
  mustExist(file);
  return messaging::loadPushModel(file);
}

void prepareOutDir(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::invalid_argument("--out " + dir.string() + ": " + ec.message());
  if (!std::filesystem::is_directory(dir, ec))
    throw std::invalid_argument("--out " + dir.string() + ": not a directory");
  // probe: can a file be created there?
  const std::filesystem::path probe = dir / ".pushgrasp-report-probe";
  {
    std::ofstream f(probe);
    if (!f) throw std::invalid_argument("--out " + dir.string() + ": not writable");
  }
  std::filesystem::remove(probe, ec);
}

std::filesystem::path writePng(const std::filesystem::path& dir, std::string_view name,
                               const std::string& png_bytes) {
  const std::filesystem::path p = dir / std::string(name);
  core::writeFileAtomic(p, png_bytes);
  return p;
}

}  // namespace pushgrasp::report
