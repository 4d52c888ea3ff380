#pragma once
// Strict readers of one parameter value given as text (`--set`, plan requests), shared by the
// planner's and the policy's parameters; `section` names them in errors ("planner", "policy").

#include <cmath>
#include <stdexcept>
#include <string>

namespace pushgrasp::planning::detail {

/// A finite number spelled exactly; throws std::invalid_argument naming `section` and `name`.
inline double toNumber(const std::string& section, const std::string& name, const std::string& value) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != value.size() || !std::isfinite(v))
    throw std::invalid_argument(section + " parameter " + name + ": expected a number, got '" + value + "'");
  return v;
}

/// An integer of at most 1e9 in magnitude, as toNumber.
inline int toInt(const std::string& section, const std::string& name, const std::string& value) {
  const double v = toNumber(section, name, value);
  if (v != std::floor(v) || std::abs(v) > 1e9)
    throw std::invalid_argument(section + " parameter " + name + ": expected an integer, got '" + value + "'");
  return static_cast<int>(v);
}

/// Throws "<section>.<field>: <what>, got '<value>'" unless `ok`.
inline void need(bool ok, const std::string& section, const std::string& field, double value, const std::string& what) {
  if (!ok) throw std::invalid_argument(section + "." + field + ": " + what + ", got '" + std::to_string(value) + "'");
}

}  // namespace pushgrasp::planning::detail
