#include "cablelash/io/provenance_json.hpp"

#include <filesystem>

#include "cablelash/core/error.hpp"
#include "cablelash/core/provenance.hpp"
#include "cablelash/io/file_io.hpp"
#include "cablelash/io/json_reader.hpp"

namespace cablelash {

std::string params_hash(const ParamsFile& file) {
  // Numbers are dumped in shortest round-trip form, so a file read back hashes the same.
  const nlohmann::json values = {{"model", "backlash"},         {"m", file.params.m},
                                 {"c_r", file.params.c_r},      {"c_l", file.params.c_l},
                                 {"input", file.input_unit},    {"output", file.output_unit}};
  return content_hash(values.dump());
}

std::string params_hash(const ModelFile& file) {
  if (const BacklashParams* b = file.backlash()) return params_hash(ParamsFile{*b, file.input_unit, file.output_unit});
  const RatePiParams* rate = file.rate_pi();
  const PiParams& p = rate ? rate->pi : *file.pi();
  nlohmann::json values = {{"model", "pi"},          {"thresholds", p.thresholds},  {"weights", p.weights},
                           {"linear_gain", p.linear_gain}, {"offset", p.offset},
                           {"input", file.input_unit}, {"output", file.output_unit}};
  if (rate) {  // the classical PI's hash is unchanged; the variant's numbers are in its own
    values["variant"] = "rate";
    values["rate_gain"] = rate->rate_gain;
    values["rate_scale"] = rate->rate_scale;
    values["rate_window_s"] = rate->rate_window_s;
  }
  return content_hash(values.dump());
}

nlohmann::json provenance_to_json(const Provenance& p, bool with_invocation) {
  nlohmann::json doc = nlohmann::json::object();
  if (const auto& inv = invocation(); inv && with_invocation) {
    doc["argv"] = inv->argv;
    doc["cwd"] = inv->cwd;
  }
  doc["params_hash"] = p.params_hash;
  doc["scenario_hash"] = p.scenario_hash;
  doc["bundled_scenario"] = p.bundled_scenario;
  return doc;
}

Provenance provenance_from_json(const nlohmann::json& doc) {
  Provenance p;
  if (!doc.is_object() || !doc.contains("provenance") || !doc["provenance"].is_object()) return p;
  const nlohmann::json& pr = doc["provenance"];
  auto str = [&](const char* k) { return pr.contains(k) && pr[k].is_string() ? pr[k].get<std::string>() : std::string(); };
  p.params_hash = str("params_hash");
  p.scenario_hash = str("scenario_hash");
  p.bundled_scenario = str("bundled_scenario");
  return p;
}

Provenance log_provenance(const std::string& log) {
  Provenance p;
  std::error_code ec;
  const std::string meta = log + ".meta.json";
  if (log == "-" || !std::filesystem::is_regular_file(meta, ec)) return p;
  try {
    const Provenance from = provenance_from_json(parse_json_strict(read_file(meta), meta));
    p.scenario_hash = from.scenario_hash;
    p.bundled_scenario = from.bundled_scenario;
  } catch (const Error&) {
    // Unreadable metadata is not this log's: recorded without a scenario.
  }
  return p;
}

std::string provenance_comment(const nlohmann::json& provenance) { return "provenance: " + provenance.dump(); }

}  // namespace cablelash
