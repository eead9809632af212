#pragma once
// Internal to cablelash::report: reading optional values out of the JSON files of a run
// (params, metrics, metadata) by a path of keys, where a missing key is not an error.
#include <initializer_list>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "cablelash/core/format.hpp"

namespace cablelash::report::detail {

/// The node at `keys` below `doc`, or null where any key is missing.
inline const nlohmann::json* node_at(const nlohmann::json& doc, std::initializer_list<const char*> keys) {
  const nlohmann::json* node = &doc;
  for (const char* k : keys) {
    if (!node->is_object() || !node->contains(k)) return nullptr;
    node = &(*node)[k];
  }
  return node;
}

/// The number at `keys`, if there is one.
inline std::optional<double> num_at(const nlohmann::json& doc, std::initializer_list<const char*> keys) {
  const nlohmann::json* node = node_at(doc, keys);
  if (node == nullptr || !node->is_number()) return std::nullopt;
  return node->get<double>();
}

/// The string at `keys` (a number as the messages print it), or `fallback`.
inline std::string str_at(const nlohmann::json& doc, std::initializer_list<const char*> keys,
                          const std::string& fallback = "") {
  const nlohmann::json* node = node_at(doc, keys);
  if (node == nullptr) return fallback;
  if (node->is_string()) return node->get<std::string>();
  if (node->is_number()) return message_number(node->get<double>());
  return fallback;
}

/// A run's metric by its name without a unit: "max_error_deg" where it is in degrees, else
/// "max_error" (evaluate's metrics and the sweep summary's rows name a unit that is not
/// deg in "units": label_metric_units). Reading only the "_deg" key gave a run in mm no
/// error at all (issue 28).
inline std::optional<double> metric_at(const nlohmann::json& metrics, const std::string& name) {
  if (auto v = num_at(metrics, {(name + "_deg").c_str()})) return v;
  return num_at(metrics, {name.c_str()});
}

/// The unit of a metrics object's errors: deg for "max_error_deg", else its "units.error".
inline std::string error_unit_at(const nlohmann::json& metrics) {
  if (num_at(metrics, {"max_error_deg"})) return "deg";
  return str_at(metrics, {"units", "error"}, "deg");
}

}  // namespace cablelash::report::detail
