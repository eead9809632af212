// Scenario files: strict JSON reading (unknown keys are errors) and the bundled scenarios.
#include "cablelash/plant/scenario.hpp"

#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "cablelash/core/error.hpp"
#include "cablelash/io/file_io.hpp"
#include "cablelash/io/json_reader.hpp"
#include "cablelash/core/trajectory.hpp"
#include "scenario_bundled.hpp"

namespace cablelash {

namespace {

using nlohmann::json;

std::string prefix_of(const std::string& where) { return where.empty() ? "" : where + ": "; }

/// Reads one JSON object field by field; whatever is left unread at the end is an unknown
/// key. Keys are named "<section>.<key>" in messages.
class ObjectReader {
 public:
  ObjectReader(const json& doc, std::string where, std::string section)
      : doc_(doc), where_(std::move(where)), section_(std::move(section)) {
    if (!doc_.is_object()) throw DataError(where_ + (section_.empty() ? "the document" : section_) + ": must be an object");
  }

  void number(const char* key, double& out) {
    if (const json* v = take(key)) {
      if (!v->is_number()) throw DataError(where_ + name(key) + ": must be a number");
      out = v->get<double>();
    }
  }
  void integer(const char* key, long& out) {
    if (const json* v = take(key)) {
      if (!v->is_number_integer()) throw DataError(where_ + name(key) + ": must be an integer");
      out = v->get<long>();
    }
  }
  void boolean(const char* key, bool& out) {
    if (const json* v = take(key)) {
      if (!v->is_boolean()) throw DataError(where_ + name(key) + ": must be true or false");
      out = v->get<bool>();
    }
  }
  void string(const char* key, std::string& out) {
    if (const json* v = take(key)) {
      if (!v->is_string()) throw DataError(where_ + name(key) + ": must be a string");
      out = v->get<std::string>();
    }
  }
  const json* object(const char* key) { return take(key); }

  [[nodiscard]] std::string name(const std::string& key) const {
    return section_.empty() ? key : section_ + "." + key;
  }

  /// Throws for the first key nobody read.
  void finish() const {
    for (const auto& [key, value] : doc_.items()) {
      if (!seen_.contains(key)) throw DataError(where_ + name(key) + ": unknown key");
    }
  }

 private:
  const json* take(const char* key) {
    seen_.insert(key);
    const auto it = doc_.find(key);
    return it == doc_.end() ? nullptr : &*it;
  }

  const json& doc_;
  std::string where_;
  std::string section_;
  std::set<std::string> seen_;
};

void read_plant(const json& doc, const std::string& where, CablePlantParams& p) {
  ObjectReader r(doc, where, "plant");
  r.number("J_m", p.J_m);
  r.number("b_m", p.b_m);
  r.number("r_m", p.r_m);
  r.number("tau_max", p.tau_max);
  r.number("Kp", p.Kp);
  r.number("Ki", p.Ki);
  r.number("Kd", p.Kd);
  r.number("J_o", p.J_o);
  r.number("b_o", p.b_o);
  r.number("r_o", p.r_o);
  r.number("k_L", p.k_L);
  r.number("L", p.L);
  r.number("EA", p.EA);
  r.number("rho", p.rho);
  r.number("zeta_c", p.zeta_c);
  r.number("T0", p.T0);
  long n = p.N;
  r.integer("N", n);
  if (n < 2 || n > 10000) throw DataError(where + "plant.N: must be in 2..10000, got " + std::to_string(n));
  p.N = static_cast<int>(n);
  r.number("Phi", p.Phi);
  r.number("mu", p.mu);
  r.number("v_s", p.v_s);
  r.number("eps_T", p.eps_T);
  r.number("visco_alpha", p.visco_alpha);
  r.number("visco_tau", p.visco_tau);
  std::string law = to_string(p.friction);
  r.string("friction", law);
  p.friction = parse_friction_law(law, where + "plant.friction");
  r.number("lugre_z0", p.lugre_z0);
  r.number("lugre_tau", p.lugre_tau);
  r.finish();
}

void read_solver(const json& doc, const std::string& where, CvodeSettings& s) {
  ObjectReader r(doc, where, "solver");
  r.number("rtol", s.rtol);
  r.number("atol", s.atol);
  long order = s.max_order;
  r.integer("max_order", order);
  if (order < 1 || order > 5) throw DataError(where + "solver.max_order: must be in 1..5, got " + std::to_string(order));
  s.max_order = static_cast<int>(order);
  r.number("max_step", s.max_step);
  r.integer("max_steps", s.max_steps);
  r.boolean("stability_limit_detection", s.stability_limit_detection);
  r.number("nonlin_conv_coef", s.nonlin_conv_coef);
  r.integer("lsetup_frequency", s.lsetup_frequency);
  r.integer("jac_eval_frequency", s.jac_eval_frequency);
  long iters = s.max_nonlin_iters;
  r.integer("max_nonlin_iters", iters);
  if (iters < 0 || iters > 1000) {
    throw DataError(where + "solver.max_nonlin_iters: must be in 0..1000, got " + std::to_string(iters));
  }
  s.max_nonlin_iters = static_cast<int>(iters);
  r.finish();
}

void read_sensors(const json& doc, const std::string& where, SensorSettings& s) {
  ObjectReader r(doc, where, "sensors");
  r.number("motor_resolution_deg", s.motor_resolution_deg);
  r.number("output_resolution_deg", s.output_resolution_deg);
  r.number("noise_std_deg", s.noise_std_deg);
  long seed = static_cast<long>(s.seed);
  r.integer("seed", seed);
  if (seed < 0) throw DataError(where + "sensors.seed: must be >= 0, got " + std::to_string(seed));
  s.seed = static_cast<std::uint64_t>(seed);
  r.finish();
}

}  // namespace

void SensorSettings::validate(const std::string& prefix) const {
  auto check = [&](const char* key, double v) {
    if (!(std::isfinite(v) && v >= 0.0)) throw DataError(prefix + key + ": must be >= 0, got " + message_number(v));
  };
  check("motor_resolution_deg", motor_resolution_deg);
  check("output_resolution_deg", output_resolution_deg);
  check("noise_std_deg", noise_std_deg);
}

void Scenario::validate(const std::string& where) const {
  const std::string p = prefix_of(where);
  plant.validate(p + "plant.");
  solver.validate(p + "solver.");
  sensors.validate(p + "sensors.");
  if (!(std::isfinite(duration_s) && duration_s > 0.0)) {
    throw DataError(p + "command.duration_s: must be > 0, got " + message_number(duration_s));
  }
  if (!(std::isfinite(log_rate_hz) && log_rate_hz > 0.0)) {
    throw DataError(p + "log.rate_hz: must be > 0, got " + message_number(log_rate_hz));
  }
  try {
    (void)parse_trajectory(command);
  } catch (const Error& e) {
    throw DataError(p + "command.trajectory: " + e.what());
  }
}

Scenario scenario_from_json(const nlohmann::json& doc, const std::string& where) {
  const std::string p = prefix_of(where);
  Scenario s;
  ObjectReader top(doc, p, "");
  long schema = kScenarioSchemaVersion;
  top.integer("schema_version", schema);
  if (schema != kScenarioSchemaVersion) {
    throw DataError(p + "schema_version: must be " + std::to_string(kScenarioSchemaVersion) +
                    ", got " + std::to_string(schema));
  }
  top.string("name", s.name);
  top.string("description", s.description);
  if (const json* plant = top.object("plant")) read_plant(*plant, p, s.plant);
  if (const json* command = top.object("command")) {
    ObjectReader r(*command, p, "command");
    r.string("trajectory", s.command);
    r.number("duration_s", s.duration_s);
    r.finish();
  }
  if (const json* log = top.object("log")) {
    ObjectReader r(*log, p, "log");
    r.number("rate_hz", s.log_rate_hz);
    r.finish();
  }
  if (const json* sensors = top.object("sensors")) read_sensors(*sensors, p, s.sensors);
  if (const json* solver = top.object("solver")) read_solver(*solver, p, s.solver);
  top.finish();
  s.validate(where);
  return s;
}

nlohmann::json scenario_to_json(const Scenario& s) {
  const CablePlantParams& q = s.plant;
  json plant = {{"J_m", q.J_m},     {"b_m", q.b_m},         {"r_m", q.r_m},
                {"tau_max", q.tau_max}, {"Kp", q.Kp},     {"Ki", q.Ki},
                {"Kd", q.Kd},       {"J_o", q.J_o},         {"b_o", q.b_o},
                {"r_o", q.r_o},     {"k_L", q.k_L},         {"L", q.L},
                {"EA", q.EA},       {"rho", q.rho},         {"zeta_c", q.zeta_c},
                {"T0", q.T0},       {"N", q.N},             {"Phi", q.Phi},
                {"mu", q.mu},       {"v_s", q.v_s},         {"eps_T", q.eps_T},
                {"visco_alpha", q.visco_alpha}, {"visco_tau", q.visco_tau},
                {"friction", to_string(q.friction)}, {"lugre_z0", q.lugre_z0},
                {"lugre_tau", q.lugre_tau}};
  return {{"schema_version", kScenarioSchemaVersion},
          {"name", s.name},
          {"description", s.description},
          {"plant", plant},
          {"command", {{"trajectory", s.command}, {"duration_s", s.duration_s}}},
          {"log", {{"rate_hz", s.log_rate_hz}}},
          {"sensors",
           {{"motor_resolution_deg", s.sensors.motor_resolution_deg},
            {"output_resolution_deg", s.sensors.output_resolution_deg},
            {"noise_std_deg", s.sensors.noise_std_deg},
            {"seed", s.sensors.seed}}},
          {"solver",
           {{"rtol", s.solver.rtol},
            {"atol", s.solver.atol},
            {"max_order", s.solver.max_order},
            {"max_step", s.solver.max_step},
            {"max_steps", s.solver.max_steps},
            {"stability_limit_detection", s.solver.stability_limit_detection},
            {"nonlin_conv_coef", s.solver.nonlin_conv_coef},
            {"lsetup_frequency", s.solver.lsetup_frequency},
            {"jac_eval_frequency", s.solver.jac_eval_frequency},
            {"max_nonlin_iters", s.solver.max_nonlin_iters}}}};
}

std::vector<std::string> bundled_scenario_names() { return {"laprotek", "polymer"}; }

std::string bundled_scenario_text(const std::string& name) {
  if (name == "laprotek") return std::string(detail::kLaprotekScenario);
  if (name == "polymer") return std::string(detail::kPolymerScenario);
  return "";
}

void apply_scenario_override(nlohmann::json& doc, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw UsageError("--set " + assignment + ": expected KEY=VALUE, e.g. plant.mu=0.2");
  }
  const std::string key = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  json value = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (value.is_discarded() || value.is_object() || value.is_array() || value.is_null()) value = text;
  json* node = &doc;
  std::size_t start = 0;
  while (true) {
    const auto dot = key.find('.', start);
    const std::string part = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (part.empty()) throw UsageError("--set " + assignment + ": empty key component");
    if (!node->is_object()) throw UsageError("--set " + assignment + ": " + key.substr(0, start) + " is not an object");
    if (dot == std::string::npos) {
      (*node)[part] = value;
      return;
    }
    if (!node->contains(part)) (*node)[part] = json::object();
    node = &(*node)[part];
    start = dot + 1;
  }
}

Scenario load_scenario(const std::string& name_or_path, const std::vector<std::string>& overrides) {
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
