#include "cablelash/io/params_io.hpp"

#include <cmath>

#include "cablelash/core/error.hpp"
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

}  // namespace

ParamsFile params_from_json(const nlohmann::json& doc, const std::string& where) {
  if (!doc.is_object()) throw DataError(where + ": must be a JSON object");
  if (doc.contains("schema_version")) {
    const auto& s = doc.at("schema_version");
    if (!s.is_number_integer() || s.get<int>() != kParamsSchemaVersion)
      throw DataError(where + ": schema_version: expected " + std::to_string(kParamsSchemaVersion) +
                      ", got " + s.dump());
  }
  if (doc.contains("model") && doc.at("model") != "backlash")
    throw DataError(where + ": model: expected \"backlash\", got " + doc.at("model").dump());
  ParamsFile file;
  file.params.m = required_number(doc, "m", where);
  file.params.c_r = required_number(doc, "c_r", where);
  file.params.c_l = required_number(doc, "c_l", where);
  file.params.validate(where);
  if (doc.contains("units") && doc.at("units").is_object()) {
    const auto& u = doc.at("units");
    if (u.contains("input") && u.at("input").is_string()) file.input_unit = u.at("input").get<std::string>();
    if (u.contains("output") && u.at("output").is_string()) file.output_unit = u.at("output").get<std::string>();
  }
  return file;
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
