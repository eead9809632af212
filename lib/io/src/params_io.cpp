#include "cablelash/io/params_io.hpp"

#include <cmath>

#include "cablelash/core/backlash_model.hpp"

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/io/file_io.hpp"
#include "cablelash/io/json_reader.hpp"
#include "cablelash/core/version.hpp"

namespace cablelash {

nlohmann::json params_to_json(const ParamsFile& file) {
  file.params.validate("parameters");
  nlohmann::json doc;
  doc["schema_version"] = kParamsSchemaVersion;
  doc["model"] = "backlash";
  doc["m"] = file.params.m;
  doc["c_r"] = file.params.c_r;
  doc["c_l"] = file.params.c_l;
  doc["units"] = {{"input", file.input_unit},
                  {"output", file.output_unit},
                  {"m", file.output_unit + "/" + file.input_unit},
                  {"c_r", file.input_unit},
                  {"c_l", file.input_unit}};
  doc["tool"] = {{"name", "cablelash"}, {"version", kVersion}};
  return doc;
}

namespace {

double required_number(const nlohmann::json& doc, const char* key, const std::string& where) {
  if (!doc.contains(key)) throw DataError(where + ": " + key + ": missing");
  const auto& v = doc.at(key);
  if (!v.is_number()) throw DataError(where + ": " + key + ": must be a number, got " + v.dump());
  return v.get<double>();
}

void check_header(const nlohmann::json& doc, const std::string& where) {
  if (!doc.is_object()) throw DataError(where + ": must be a JSON object");
  if (doc.contains("schema_version")) {
    const auto& s = doc.at("schema_version");
    if (!s.is_number_integer() || s.get<int>() != kParamsSchemaVersion)
      throw DataError(where + ": schema_version: expected " + std::to_string(kParamsSchemaVersion) +
                      ", got " + s.dump());
  }
}

std::vector<double> required_numbers(const nlohmann::json& doc, const char* key, const std::string& where) {
  if (!doc.contains(key)) throw DataError(where + ": " + key + ": missing");
  const auto& a = doc.at(key);
  if (!a.is_array()) throw DataError(where + ": " + key + ": must be an array of numbers, got " + a.dump());
  std::vector<double> out;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!a[i].is_number())
      throw DataError(where + ": " + key + "[" + std::to_string(i) + "]: must be a number, got " + a[i].dump());
    out.push_back(a[i].get<double>());
  }
  return out;
}

void read_units(const nlohmann::json& doc, std::string& input, std::string& output) {
  if (doc.contains("units") && doc.at("units").is_object()) {
    const auto& u = doc.at("units");
    if (u.contains("input") && u.at("input").is_string()) input = u.at("input").get<std::string>();
    if (u.contains("output") && u.at("output").is_string()) output = u.at("output").get<std::string>();
  }
}

PiParams pi_from_json(const nlohmann::json& doc, const std::string& where) {
  PiParams p;
  p.thresholds = required_numbers(doc, "thresholds", where);
  p.weights = required_numbers(doc, "weights", where);
  p.linear_gain = required_number(doc, "linear_gain", where);
  p.offset = required_number(doc, "offset", where);
  p.validate(where);
  if (doc.contains("standard_errors") && doc.at("standard_errors").is_object()) {
    const auto& e = doc.at("standard_errors");
    for (const char* key : {"thresholds", "weights"})
      if (e.contains(key)) {
        const auto values = required_numbers(e, key, where + ": standard_errors");
        if (values.size() != p.thresholds.size())
          throw DataError(where + ": standard_errors." + key + ": " + std::to_string(values.size()) +
                          " values, must have one per threshold (" + std::to_string(p.thresholds.size()) + ")");
      }
  }
  return p;
}

}  // namespace

ParamsFile params_from_json(const nlohmann::json& doc, const std::string& where) {
  check_header(doc, where);
  if (doc.contains("model") && doc.at("model") == "pi")
    throw DataError(where + ": model: \"pi\" is a Prandtl-Ishlinskii model; this needs a backlash (m, c_r, c_l)");
  if (doc.contains("model") && doc.at("model") != "backlash")
    throw DataError(where + ": model: expected \"backlash\" or \"pi\", got " + doc.at("model").dump());
  ParamsFile file;
  file.params.m = required_number(doc, "m", where);
  file.params.c_r = required_number(doc, "c_r", where);
  file.params.c_l = required_number(doc, "c_l", where);
  file.params.validate(where);
  read_units(doc, file.input_unit, file.output_unit);
  return file;
}

std::shared_ptr<const HysteresisModel> ModelFile::model() const {
  if (const auto* b = backlash()) return std::make_shared<BacklashModel>(*b);
  if (const auto* p = pi()) return std::make_shared<PiModel>(*p);
  throw DataError("variant: \"rate\": the rate-dependent PI needs the samples' period here, which this use does not have");
}

std::shared_ptr<const HysteresisModel> ModelFile::model_at(double sample_period_s) const {
  if (const auto* r = rate_pi()) return std::make_shared<RatePiModel>(*r, sample_period_s);
  return model();
}

std::shared_ptr<const HysteresisModel> ModelFile::at_zero_rate() const {
  if (const auto* r = rate_pi()) return std::make_shared<PiModel>(r->pi);
  return model();
}

std::shared_ptr<const HysteresisModel> ModelFile::model_over(std::span<const double> t, std::string_view what) const {
  const RatePiParams* r = rate_pi();
  if (!r) return model();
  return std::make_shared<RatePiModel>(*r, rate_period_over(*r, t, what));
}

std::variant<BacklashParams, PiParams> classical_params(const ModelFile& file) {
  if (const auto* b = file.backlash()) return *b;
  if (const auto* p = file.pi()) return *p;
  throw DataError("variant: \"rate\" (a rate-dependent PI) is not taken here: this needs a backlash or a classical PI");
}

nlohmann::json model_to_json(const ModelFile& file) {
  if (const auto* b = file.backlash()) return params_to_json(ParamsFile{*b, file.input_unit, file.output_unit});
  const RatePiParams* rate = file.rate_pi();
  if (rate) rate->validate("parameters");
  const PiParams& p = rate ? rate->pi : *file.pi();
  p.validate("parameters");
  nlohmann::json doc;
  doc["schema_version"] = kParamsSchemaVersion;
  doc["model"] = "pi";
  if (rate) doc["variant"] = "rate";
  doc["thresholds"] = p.thresholds;
  doc["weights"] = p.weights;
  doc["linear_gain"] = p.linear_gain;
  doc["offset"] = p.offset;
  const std::string ratio = file.output_unit + "/" + file.input_unit;
  doc["units"] = {{"input", file.input_unit},   {"output", file.output_unit}, {"thresholds", file.input_unit},
                  {"weights", ratio},           {"linear_gain", ratio},        {"offset", file.output_unit}};
  if (rate) {
    doc["rate_gain"] = rate->rate_gain;
    doc["rate_scale"] = rate->rate_scale;
    doc["rate_window_s"] = rate->rate_window_s;
    doc["units"]["rate_gain"] = "1";
    doc["units"]["rate_scale"] = file.input_unit + "/s";
    doc["units"]["rate_window_s"] = "s";
  }
  doc["tool"] = {{"name", "cablelash"}, {"version", kVersion}};
  require_finite_numbers(doc, "parameters");
  return doc;
}

ModelFile model_from_json(const nlohmann::json& doc, const std::string& where, PiVariants accepted) {
  check_header(doc, where);
  ModelFile file;
  if (doc.contains("model") && doc.at("model") == "pi") {
    if (doc.contains("variant")) {
      const auto& variant = doc.at("variant");
      if (variant != "rate")
        throw DataError(where + ": variant: expected \"rate\" (or no variant: the classical PI), got " + variant.dump());
      if (accepted != PiVariants::rate)
        throw DataError(where + ": variant: \"rate\" (a rate-dependent PI) is not taken here: this needs a backlash "
                        "or a classical PI (no \"variant\")");
      RatePiParams r;
      r.pi = pi_from_json(doc, where);
      r.rate_gain = required_number(doc, "rate_gain", where);
      r.rate_scale = required_number(doc, "rate_scale", where);
      r.rate_window_s = required_number(doc, "rate_window_s", where);
      r.validate(where);
      file.params = r;
      read_units(doc, file.input_unit, file.output_unit);
      return file;
    }
    file.params = pi_from_json(doc, where);
    read_units(doc, file.input_unit, file.output_unit);
    return file;
  }
  const ParamsFile b = params_from_json(doc, where);
  file.params = b.params;
  file.input_unit = b.input_unit;
  file.output_unit = b.output_unit;
  return file;
}

ModelFile read_model_file(const std::string& path, PiVariants accepted) {
  const std::string text = read_file(path);
  return model_from_json(parse_json_strict(text, path), path, accepted);
}

ParamsFile read_params_file(const std::string& path) {
  const std::string text = read_file(path);
  return params_from_json(parse_json_strict(text, path), path);
}

void require_finite_numbers(const nlohmann::json& doc, const std::string& where) {
  // Walk the tree with its JSON pointer so the message says which value is bad.
  auto walk = [&](auto&& self, const nlohmann::json& node, const std::string& pointer) -> void {
    if (node.is_number_float() && !std::isfinite(node.get<double>()))
      throw DataError(where + ": " + (pointer.empty() ? "/" : pointer) + ": value is not finite");
    if (node.is_object())
      for (auto it = node.begin(); it != node.end(); ++it) self(self, it.value(), pointer + "/" + it.key());
    if (node.is_array())
      for (std::size_t i = 0; i < node.size(); ++i) self(self, node[i], pointer + "/" + std::to_string(i));
  };
  walk(walk, doc, "");
}

}  // namespace cablelash
