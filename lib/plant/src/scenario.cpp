// Scenario files: strict JSON reading (unknown keys are errors) and the bundled scenarios.
#include "cablelash/plant/scenario.hpp"

#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

#include "cablelash/core/error.hpp"
#include "cablelash/core/provenance.hpp"
#include "cablelash/io/field_json.hpp"
#include "cablelash/io/file_io.hpp"
#include "cablelash/io/json_reader.hpp"
#include "cablelash/core/trajectory.hpp"
#include "scenario_bundled.hpp"

namespace cablelash {

namespace {

using nlohmann::json;


/// The sections of a scenario that are not parameter structs of their own.
const FieldTable<Scenario>& top_fields() {
  static const FieldTable<Scenario> table{
      "",
      {{"name", &Scenario::name, "-", Rule::any(), "short name"},
       {"description", &Scenario::description, "-", Rule::any(), "what it models and how it was calibrated"}}};
  return table;
}
const FieldTable<Scenario>& command_fields() {
  static const FieldTable<Scenario> table{
      "command",
      {{"trajectory", &Scenario::command, "deg", Rule::any(), "motor command as a trajectory spec"},
       {"duration_s", &Scenario::duration_s, "s", Rule::above(0), "simulated time"}}};
  return table;
}
const FieldTable<Scenario>& log_fields() {
  static const FieldTable<Scenario> table{
      "log", {{"rate_hz", &Scenario::log_rate_hz, "Hz", Rule::above(0), "log sample rate"}}};
  return table;
}

/// Whether the dotted scenario key names a text field (a string or an enum's spelling).
template <class S>
bool table_has_text_key(const FieldTable<S>& table, const std::string& key) {
  for (const auto& f : table.fields)
    if (table.name(f.key) == key)
      return std::holds_alternative<std::string S::*>(f.member) || std::holds_alternative<TextMember<S>>(f.member);
  return false;
}
bool is_text_key(const std::string& key);

/// Reads the section `key` of `doc` (if there) through `table` into `s`.
template <class S>
void read_section(const json& doc, const char* key, S& s, const FieldTable<S>& table, const std::string& where) {
  const auto it = doc.find(key);
  if (it != doc.end()) read_fields_json(*it, s, table, where);
}

}  // namespace

const FieldTable<SensorSettings>& sensor_settings_fields() {
  using S = SensorSettings;
  static const FieldTable<S> table{
      "sensors",
      {{"motor_resolution_deg", &S::motor_resolution_deg, "deg", Rule::at_least(0),
        "motor encoder step (0: not quantized)"},
       {"output_resolution_deg", &S::output_resolution_deg, "deg", Rule::at_least(0),
        "output encoder step (0: not quantized)"},
       {"noise_std_deg", &S::noise_std_deg, "deg", Rule::at_least(0), "noise standard deviation on both angles"},
       {"seed", &S::seed, "-", Rule::at_least(0), "seed of the noise generator"}}};
  return table;
}

CheckResult SensorSettings::check(const std::string& prefix) const {
  return check_fields(*this, sensor_settings_fields(), prefix);
}

void SensorSettings::validate(const std::string& prefix) const { throw_if(check(prefix)); }

namespace {
bool is_text_key(const std::string& key) {
  return table_has_text_key(top_fields(), key) || table_has_text_key(command_fields(), key) ||
         table_has_text_key(log_fields(), key) || table_has_text_key(cable_plant_fields(), key) ||
         table_has_text_key(sensor_settings_fields(), key) || table_has_text_key(cvode_settings_fields(), key);
}
}  // namespace

CheckResult Scenario::check() const {
  if (auto p = plant.check("plant.")) return p;
  if (auto p = solver.check("solver.")) return p;
  if (auto p = sensors.check("sensors.")) return p;
  if (auto p = check_fields(*this, command_fields(), "command.")) return p;
  if (auto p = check_fields(*this, log_fields(), "log.")) return p;
  try {
    (void)parse_trajectory(command);
  } catch (const FieldError& e) {
    return Problem{"command.trajectory", e.problem().value, e.problem().rule};
  }
  return std::nullopt;
}

void Scenario::validate(const std::string& where) const {
  if (auto p = check()) throw FieldError(*p, where);
}

Scenario scenario_from_json(const nlohmann::json& doc, const std::string& where) {
  if (!doc.is_object()) throw FieldError(Problem{"the document", "", "must be an object"}, where);
  Scenario s;
  for (const auto& [key, value] : doc.items()) {
    static const std::set<std::string> sections{"schema_version", "plant", "command", "log", "sensors", "solver"};
    if (!sections.contains(key) && !top_fields().find(key))
      throw FieldError(Problem{key, "", "unknown key; keys are: name, description, schema_version, plant, command, "
                                        "log, sensors, solver"},
                       where);
  }
  if (const auto it = doc.find("schema_version"); it != doc.end()) {
    if (!it->is_number_integer()) throw FieldError(Problem{"schema_version", "", "must be an integer"}, where);
    if (it->get<long>() != kScenarioSchemaVersion)
      throw FieldError(Problem{"schema_version", it->dump(), "must be " + std::to_string(kScenarioSchemaVersion)},
                       where);
  }
  json top = json::object();
  for (const auto& f : top_fields().fields)
    if (doc.contains(f.key)) top[f.key] = doc.at(f.key);
  read_fields_json(top, s, top_fields(), where);
  read_section(doc, "plant", s.plant, cable_plant_fields(), where);
  read_section(doc, "command", s, command_fields(), where);
  read_section(doc, "log", s, log_fields(), where);
  read_section(doc, "sensors", s.sensors, sensor_settings_fields(), where);
  read_section(doc, "solver", s.solver, cvode_settings_fields(), where);
  s.validate(where);
  return s;
}

nlohmann::json scenario_to_json(const Scenario& s) {
  json doc = fields_to_json(s, top_fields());
  doc["schema_version"] = kScenarioSchemaVersion;
  doc["plant"] = fields_to_json(s.plant, cable_plant_fields());
  doc["command"] = fields_to_json(s, command_fields());
  doc["log"] = fields_to_json(s, log_fields());
  doc["sensors"] = fields_to_json(s.sensors, sensor_settings_fields());
  doc["solver"] = fields_to_json(s.solver, cvode_settings_fields());
  return doc;
}

std::vector<std::string> scenario_keys() {
  std::vector<std::string> keys;
  auto add = [&](const auto& table) {
    for (const auto& f : table.fields) keys.push_back(table.name(f.key));
  };
  add(top_fields());
  add(cable_plant_fields());
  add(command_fields());
  add(log_fields());
  add(sensor_settings_fields());
  add(cvode_settings_fields());
  return keys;
}

std::string scenario_keys_markdown() {
  const Scenario defaults;
  std::string out =
      "# Scenario keys\n\n"
      "Every key of a scenario file (`data/scenarios/*.json`), as `cablelash simulate --set KEY=VALUE` "
      "addresses it. Generated from the field tables in `lib/plant/` by `cablelash_scenario_keys` "
      "(`cmake --build build --target update-scenario-keys`); the test `ScenarioKeys.DocsMatchTheFieldTables` "
      "fails when this file and the tables differ. Units: SI for the plant, degrees for angles in the "
      "command and the sensors. A default is what a key takes when a file leaves it out; the bundled "
      "scenarios set their own values.\n";
  auto section = [&](const char* title, const auto& table, const auto& values) {
    out += std::string("\n## ") + title + "\n\n" + fields_markdown(table, values);
  };
  section("Top level", top_fields(), defaults);
  section("plant: the cable-conduit drive", cable_plant_fields(), defaults.plant);
  section("command: the motor command", command_fields(), defaults);
  section("log: sampling", log_fields(), defaults);
  section("sensors: the encoders", sensor_settings_fields(), defaults.sensors);
  section("solver: CVODE", cvode_settings_fields(), defaults.solver);
  return out;
}

std::vector<std::string> bundled_scenario_names() { return {"laprotek", "polymer"}; }

std::string bundled_scenario_text(const std::string& name) {
  if (name == "laprotek") return std::string(detail::kLaprotekScenario);
  if (name == "polymer") return std::string(detail::kPolymerScenario);
  return "";
}

std::string scenario_hash(const Scenario& scenario) { return content_hash(scenario_to_json(scenario).dump()); }

std::string bundled_scenario_of(const Scenario& scenario) {
  const std::string h = scenario_hash(scenario);
  for (const std::string& name : bundled_scenario_names())
    if (scenario.name == name && scenario_hash(load_scenario(name)) == h) return name;
  return "";
}

void apply_scenario_override(nlohmann::json& doc, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw FieldError(Problem{"overrides", "\"" + assignment + "\"", "must be KEY=VALUE, e.g. plant.mu=0.2"});
  }
  const std::string key = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  json value = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (value.is_discarded() || value.is_object() || value.is_array() || value.is_null()) value = text;
  // A text field keeps the text as written ("--set name=2" names the scenario "2").
  if (is_text_key(key)) value = text;
  json* node = &doc;
  std::size_t start = 0;
  while (true) {
    const auto dot = key.find('.', start);
    const std::string part = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (part.empty())
      throw FieldError(Problem{"overrides", "\"" + assignment + "\"", "must not have an empty key component"});
    if (!node->is_object())
      throw FieldError(Problem{"overrides", "\"" + assignment + "\"", key.substr(0, start) + " is not an object"});
    if (dot == std::string::npos) {
      (*node)[part] = value;
      return;
    }
    if (!node->contains(part)) (*node)[part] = json::object();
    node = &(*node)[part];
    start = dot + 1;
  }
}

namespace {
/// A key set twice (`--set plant.mu=0.2 --set plant.mu=0.3`), or a key and one inside it
/// (`plant=...` and `plant.mu=...`), is refused before any is applied: the later one won
/// silently (issue 28). Malformed assignments are left to apply_scenario_override.
void require_distinct_override_keys(const std::vector<std::string>& overrides) {
  std::vector<std::pair<std::string, const std::string*>> seen;  // key, its assignment
  for (const std::string& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0) continue;
    const std::string key = o.substr(0, eq);
    for (const auto& [k, first] : seen) {
      const auto within = [](const std::string& outer, const std::string& inner) {
        return inner.size() > outer.size() && inner.compare(0, outer.size() + 1, outer + ".") == 0;
      };
      if (k == key)
        throw FieldError(Problem{"overrides", "\"" + o + "\"",
                                 "sets " + key + " twice (also \"" + *first + "\"); give each key once"});
      if (within(k, key) || within(key, k))
        throw FieldError(Problem{"overrides", "\"" + o + "\"",
                                 "sets " + key + ", which overlaps \"" + *first + "\" (one key inside the other); give each key once"});
    }
    seen.emplace_back(key, &o);
  }
}
}  // namespace

Scenario load_scenario(const std::string& name_or_path, const std::vector<std::string>& overrides) {
  require_distinct_override_keys(overrides);
  std::string text = bundled_scenario_text(name_or_path);
  std::string where = name_or_path;
  if (text.empty()) {
    std::error_code ec;
    if (!std::filesystem::exists(name_or_path, ec)) {
      std::string names;
      for (const auto& n : bundled_scenario_names()) names += (names.empty() ? "" : ", ") + n;
      throw InputError("scenario \"" + name_or_path + "\" is neither a bundled scenario (" + names +
                       ") nor a file");
    }
    text = read_file(name_or_path);
  } else {
    where = "scenario " + name_or_path;
  }
  json doc = parse_json_strict(text, where);
  for (const std::string& o : overrides) apply_scenario_override(doc, o);
  return scenario_from_json(doc, where);
}

}  // namespace cablelash
