// What the report's inputs were made from (report_sources.hpp).
#include "report_sources.hpp"

#include "cablelash/core/error.hpp"
#include "cablelash/io/provenance_json.hpp"
#include "json_at.hpp"

namespace cablelash::report::detail {

static std::string short_hash(const std::string& h) { return h.substr(0, 8); }

bool check_mixed(const std::vector<Source>& sources, bool allow) {
  bool mixed = false;
  auto check = [&](const char* what, std::string Provenance::*key) {
    const Source* first = nullptr;
    for (const Source& s : sources) {
      if ((s.p.*key).empty()) continue;
      if (!first) {
        first = &s;
      } else if (s.p.*key != first->p.*key) {
        mixed = true;
        if (!allow)
          throw DataError("report: " + first->path + " and " + s.path + " were made from different " + what + " (" +
                          std::string(what == std::string("parameters") ? "params_hash " : "scenario_hash ") +
                          first->p.*key + " and " + s.p.*key +
                          "); give --allow-mixed to report them side by side, each row labelled with its source");
      }
    }
  };
  check("parameters", &Provenance::params_hash);
  check("scenarios", &Provenance::scenario_hash);
  return mixed;
}

std::string source_label(const nlohmann::json* doc) {
  if (!doc) return "–";
  const Provenance p = provenance_from_json(*doc);
  std::string scenario = str_at(*doc, {"scenario", "name"});
  std::string out = p.params_hash.empty() ? "params –" : "params " + short_hash(p.params_hash);
  out += ", scenario " + (scenario.empty() ? std::string("–") : scenario);
  if (!p.scenario_hash.empty()) out += " " + short_hash(p.scenario_hash);
  if (!p.bundled_scenario.empty()) out += " (bundled)";
  return out;
}

}  // namespace cablelash::report::detail
