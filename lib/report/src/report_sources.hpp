#pragma once
// Internal to cablelash::report: what each input was made from, the mixed-inputs check and
// the source labels of rows (--allow-mixed).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cablelash/io/provenance_json.hpp"

namespace cablelash::report::detail {

/// What each input was made from (its recorded hashes), for the mixed-inputs check and
/// the source labels.
struct Source {
  std::string path;
  Provenance p;
};

/// DataError when two sources name different parameters (or scenarios), unless allowed.
/// Returns whether the inputs are mixed.
bool check_mixed(const std::vector<Source>& sources, bool allow);

/// "params 1a2b3c4d, scenario laprotek (5e6f7a8b)": a row's source where inputs are mixed.
std::string source_label(const nlohmann::json* doc);

}  // namespace cablelash::report::detail
