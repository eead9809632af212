// The ζ/ω sweep: grid, runs, the table and its journal, shards, merge, summary (sweep.hpp).
#include "cablelash/eval/sweep.hpp"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <regex>
#include <set>
#include <sstream>
#include <tuple>

#include <fcntl.h>
#include <unistd.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "cablelash/core/error.hpp"
#include "cablelash/core/provenance.hpp"
#include "cablelash/core/problem.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/core/version.hpp"
#include "cablelash/io/file_io.hpp"
#include "cablelash/io/provenance_json.hpp"
#include "cablelash/plant/scenario.hpp"
#include "cablelash/plant/simulate.hpp"

namespace cablelash {

// ---------------------------------------------------------------- grid, shards, settings

Spacing parse_spacing(const std::string& name) {
  if (name == "lin") return Spacing::lin;
  if (name == "log") return Spacing::log;
  throw UsageError("spacing: expected lin or log, got \"" + name + "\"");
}

std::string to_string(Spacing spacing) { return spacing == Spacing::lin ? "lin" : "log"; }

namespace {

bool parse_double(std::string_view text, double& x) {
  const char* b = text.data();
  const char* e = b + text.size();
  if (b != e && *b == '+') ++b;
  const auto r = std::from_chars(b, e, x);
  return b != e && r.ec == std::errc() && r.ptr == e && std::isfinite(x);
}

template <class Int>
bool parse_int(std::string_view text, Int& x) {
  const auto r = std::from_chars(text.data(), text.data() + text.size(), x);
  return !text.empty() && r.ec == std::errc() && r.ptr == text.data() + text.size();
}

std::vector<std::string_view> split(std::string_view text, char sep) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t p = text.find(sep, start);
    parts.push_back(text.substr(start, p == std::string_view::npos ? std::string_view::npos : p - start));
    if (p == std::string_view::npos) break;
    start = p + 1;
  }
  return parts;
}

}  // namespace

GridAxis GridAxis::parse(const std::string& text, const std::string& name) {
  const auto parts = split(text, ':');
  GridAxis a;
  if (parts.size() != 3 || !parse_double(parts[0], a.lo) || !parse_double(parts[1], a.hi) || !parse_int(parts[2], a.n))
    throw UsageError(name + ": expected LO:HI:N (two numbers and a count), got \"" + text + "\"");
  return a;
}

void GridAxis::validate(const std::string& name, Spacing spacing) const {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo > 0.0))
    throw UsageError(name + ": LO must be a finite number > 0, got " + message_number(lo));
  if (!(hi >= lo)) throw UsageError(name + ": HI must be >= LO, got " + message_number(hi) + " < " + message_number(lo));
  if (n < 1 || n > 100000) throw UsageError(name + ": N must be in [1, 100000], got " + std::to_string(n));
  if (n == 1 && hi != lo) throw UsageError(name + ": N = 1 needs LO = HI");
  (void)spacing;  // both spacings need lo > 0 here: ζ and ω are positive
}

std::vector<double> GridAxis::values(Spacing spacing) const {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double f = n == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(n - 1);
    v[i] = spacing == Spacing::lin ? lo + (hi - lo) * f : lo * std::exp(std::log(hi / lo) * f);
  }
  v.back() = hi;
  v.front() = lo;
  return v;
}

Shard Shard::parse(const std::string& text) {
  const auto parts = split(text, '/');
  Shard s;
  if (parts.size() != 2 || !parse_int(parts[0], s.index) || !parse_int(parts[1], s.count) || s.count < 1 ||
      s.index >= s.count)
    throw UsageError("shard: expected I/N with 0 <= I < N, got \"" + text + "\"");
  return s;
}

std::optional<Shard> Shard::from_slurm_environment(const std::function<const char*(const char*)>& getenv) {
  const char* id = getenv("SLURM_ARRAY_TASK_ID");
  const char* count = getenv("SLURM_ARRAY_TASK_COUNT");
  if (id == nullptr && count == nullptr) return std::nullopt;
  // One without the other: a job script mistake; running the whole sweep in every task
  // would repeat the same work N times.
  if (id == nullptr || count == nullptr)
    throw UsageError(std::string(id == nullptr ? "SLURM_ARRAY_TASK_COUNT" : "SLURM_ARRAY_TASK_ID") + " is set but " +
                     (id == nullptr ? "SLURM_ARRAY_TASK_ID" : "SLURM_ARRAY_TASK_COUNT") +
                     " is not: set both (a Slurm array job does) or give --shard I/N");
  auto number = [&](const char* name, const char* text) {
    long x = 0;
    if (!parse_int(std::string_view(text), x))
      throw UsageError(std::string(name) + ": expected an integer, got \"" + text + "\"");
    return x;
  };
  const long task = number("SLURM_ARRAY_TASK_ID", id);
  const long n = number("SLURM_ARRAY_TASK_COUNT", count);
  const char* min_text = getenv("SLURM_ARRAY_TASK_MIN");
  const char* step_text = getenv("SLURM_ARRAY_TASK_STEP");
  const long min = min_text != nullptr ? number("SLURM_ARRAY_TASK_MIN", min_text) : 0;
  const long step = step_text != nullptr ? number("SLURM_ARRAY_TASK_STEP", step_text) : 1;
  if (n < 1 || step < 1 || task < min || (task - min) % step != 0 || (task - min) / step >= n)
    throw UsageError("SLURM_ARRAY_TASK_ID " + std::to_string(task) + " (min " + std::to_string(min) + ", step " +
                     std::to_string(step) + ", count " + std::to_string(n) + ") is not a shard of the array");
  return Shard{static_cast<std::size_t>((task - min) / step), static_cast<std::size_t>(n)};
}

std::string Shard::to_string() const { return std::to_string(index) + "/" + std::to_string(count); }

std::vector<double> parse_forgetting_axis(const std::string& text, const std::string& name, Spacing spacing) {
  std::vector<double> values;
  auto in_range = [&](double x) {
    if (!(x > 0.0 && x <= 1.0)) throw UsageError(name + ": a forgetting factor must be in (0, 1], got " + message_number(x));
  };
  if (text.find(':') != std::string::npos) {
    const GridAxis a = GridAxis::parse(text, name);
    in_range(a.lo);
    in_range(a.hi);
    a.validate(name, spacing);
    if (spacing == Spacing::lin) return a.values(Spacing::lin);
    if (!(a.hi < 1.0)) throw UsageError(name + ": log spacing (of the memory 1/(1 - lambda)) needs HI < 1, got 1");
    // A constant ratio of memories: 1 − λ log-spaced from 1 − LO down to 1 − HI.
    values = GridAxis{1.0 - a.hi, 1.0 - a.lo, a.n}.values(Spacing::log);
    std::reverse(values.begin(), values.end());
    for (double& x : values) x = 1.0 - x;
    values.front() = a.lo;
    values.back() = a.hi;
    return values;
  }
  for (std::string_view part : split(text, ',')) {
    double x = 0.0;
    if (!parse_double(part, x))
      throw UsageError(name + ": expected a comma-separated list of forgetting factors or LO:HI:N, got \"" + text + "\"");
    in_range(x);
    values.push_back(x);
  }
  return values;
}

void AdaptiveSweep::validate() const {
  options.validate();
  drift.validate();
  if (forgetting.empty()) throw UsageError("forgetting: the lambda axis needs at least one value");
  if (forgetting.size() > 100000) throw UsageError("forgetting: at most 100000 values, got " + std::to_string(forgetting.size()));
  std::set<double> seen;
  for (double x : forgetting) {
    if (!(std::isfinite(x) && x > 0.0 && x <= 1.0))
      throw UsageError("forgetting: a forgetting factor must be in (0, 1], got " + message_number(x));
    if (!seen.insert(x).second) throw UsageError("forgetting: " + message_number(x) + " is given twice");
  }
}

void SweepSettings::validate() const {
  setup.validate();
  zeta.validate("zeta", spacing);
  omega.validate("omega", spacing);
  for (double k : zhou_k)
    if (!(std::isfinite(k) && k > 0.0)) throw UsageError("zhou k: must be a finite number > 0, got " + message_number(k));
  if (adaptive) {
    adaptive->validate();
    if (inverse_is_pi(setup))
      throw UsageError("adaptive: the online RLS estimates a backlash's m, c_r, c_l; the inverse is a PI model: run "
                       "the sweep without --adaptive rls");
    if (adaptive->drift.kind != BacklashDrift::Kind::none && setup.plant != PlantKind::backlash)
      throw UsageError("drift: only the backlash plant drifts by a model; the cable plant relaxes by its own physics");
  }
  if (!plants.empty()) {
    if (adaptive) throw UsageError("plants: a sweep over many plants runs the fixed inverse; not with --adaptive rls");
    if (setup.plant_model) throw UsageError("plants: give the plant models as the list, not setup.plant_model too");
    for (const PlantModel& p : plants) {
      EvaluationSetup on = setup;
      on.plant_model = p;
      on.validate();
    }
  }
}

nlohmann::json settings_json(const SweepSettings& s) {
  const EvaluationSetup& e = s.setup;
  // The desired samples enter through a hash of their bytes: a file's path may differ
  // between machines, its numbers may not.
  std::uint64_t h = 14695981039346656037ull;  // the FNV-1a 64 offset basis
  auto mix = [&h](const std::vector<double>& v) {
    for (double x : v) {
      unsigned char bytes[sizeof(double)];
      std::memcpy(bytes, &x, sizeof x);
      for (unsigned char b : bytes) h = (h ^ b) * 1099511628211ull;
    }
  };
  mix(e.t);
  mix(e.u_d);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  nlohmann::json doc = {
      {"tool", "cablelash sweep"},
      {"version", kVersion},
      {"plant", to_string(e.plant)},
      {"scenario", scenario_to_json(e.scenario)},
      {"desired", {{"source", s.desired_source}, {"samples", e.t.size()}, {"t_first_s", e.t.front()},
                   {"t_last_s", e.t.back()}, {"samples_hash", hex}}},
      {"settle_s", e.settle_s},
      {"grid", {{"zeta", {{"lo", s.zeta.lo}, {"hi", s.zeta.hi}, {"n", s.zeta.n}}},
                {"omega_rad_s", {{"lo", s.omega.lo}, {"hi", s.omega.hi}, {"n", s.omega.n}}},
                {"spacing", to_string(s.spacing)}}},
      {"baselines", {{"none", s.baseline_none}, {"exact", s.baseline_exact}, {"zhou_k_s_per_deg", s.zhou_k}}}};
  // The inverse's model in its units; a sweep in degrees of a backlash keeps its settings
  // (and hash) as before models and units were recorded.
  const bool degrees = e.input_unit == "deg" && e.output_unit == "deg";
  if (!degrees) {
    doc["units"] = {{"input", e.input_unit}, {"output", e.output_unit}};
    doc["baselines"].erase("zhou_k_s_per_deg");
    doc["baselines"]["zhou_k_s_per_output_unit"] = s.zhou_k;
  }
  if (inverse_is_pi(e)) {
    doc["model"] = "pi";
    doc["pi"] = to_json(inverse_model_params(e));
  } else {
    doc[degrees ? "backlash_deg" : "backlash"] = {{"m", e.backlash.m}, {"c_r", e.backlash.c_r}, {"c_l", e.backlash.c_l}};
  }
  auto plant_json = [](const PlantModel& p) {
    return nlohmann::json{{"file", std::filesystem::path(p.file).filename().string()},
                          {"params_hash", p.hash},
                          {"params", to_json(p.params)}};
  };
  if (e.plant_model) doc["plant_model"] = plant_json(*e.plant_model);
  if (!s.plants.empty()) {
    doc["plants"] = nlohmann::json::array();
    for (const PlantModel& p : s.plants) doc["plants"].push_back(plant_json(p));
  }
  if (e.plant == PlantKind::backlash) {
    doc["backlash_plant"] = {{"load_inertia_kg_m2", e.load.inertia},
                             {"coulomb_torque_Nm", e.load.coulomb_torque},
                             {"integrator", e.integrator.exponential ? "exponential" : "rk4"},
                             {"switch_steps", e.integrator.switch_steps}};
  if (e.actuator_model) {
    const ActuatorModel& m = *e.actuator_model;
    doc["actuator_model"] = {{"model", kActuatorModelName}, {"kp", m.kp},           {"ki", m.ki},
                             {"kd", m.kd},                  {"accel_limit", m.accel_limit},
                             {"viscous", m.viscous},        {"coulomb", m.coulomb},
                             {"load_width", m.load_width},  {"dead_time", m.dead_time}};
  }
  // Only a servo run has it: other sweeps keep their settings (and hash).
  if (e.servo) doc["servo"] = e.servo->describe();
  }
  if (s.adaptive) {
    // Only what an adaptive sweep has: a sweep without it keeps its settings (and hash).
    const AdaptiveOptions& o = s.adaptive->options;
    const BacklashDrift& d = s.adaptive->drift;
    doc["grid"]["lambda"] = s.adaptive->forgetting;
    doc["adaptive"] = {
        {"mode", "rls"},
        {"initial_deg", {{"m", o.initial.m}, {"c_r", o.initial.c_r}, {"c_l", o.initial.c_l}}},
        {"initial_covariance", o.initial_covariance},
        {"update_rate_hz", o.update_rate_hz},
        {"window_s", o.window_s},
        {"threshold_deg_s", o.threshold},
        {"relative_threshold", o.relative_threshold},
        {"guard", {{"min_updates", o.min_updates}, {"max_offset_rate_deg_s", o.max_offset_rate_deg_s},
                   {"max_slope_rate_per_s", o.max_slope_rate_per_s}, {"max_condition", o.max_condition}}},
        {"drift", d.kind == BacklashDrift::Kind::none
                      ? nlohmann::json("none")
                      : nlohmann::json{{"kind", "relaxation"}, {"alpha", d.alpha}, {"tau_s", d.tau_s},
                                       {"reference_s", d.reference_s}, {"step_s", d.step_s}}},
        {"baselines", "fixed inverse of backlash_deg, RLS off"}};
  }
  return doc;
}

std::string settings_hash(const nlohmann::json& settings) { return content_hash(settings.dump()); }

std::vector<SweepPoint> sweep_points(const SweepSettings& s) {
  std::vector<SweepPoint> points;
  auto add = [&points](SweepPoint p) {
    p.run = points.size();
    points.push_back(p);
  };
  if (s.baseline_none) add({0, InverseKind::none, 0, 0, 0, -1, -1});
  if (s.baseline_exact) add({0, InverseKind::exact, 0, 0, 0, -1, -1});
  for (double k : s.zhou_k) add({0, InverseKind::zhou, k, 0, 0, -1, -1});
  const std::vector<double> zs = s.zeta.values(s.spacing), ws = s.omega.values(s.spacing);
  // λ outermost: each λ is a whole ζ × ω grid (a sweep without it: one pass, no λ).
  const std::vector<double> lambdas = s.adaptive ? s.adaptive->forgetting : std::vector<double>{0.0};
  for (std::size_t l = 0; l < lambdas.size(); ++l)
    for (std::size_t i = 0; i < zs.size(); ++i)
      for (std::size_t j = 0; j < ws.size(); ++j)
        add({0, InverseKind::smooth, 0, zs[i], ws[j], static_cast<long>(i), static_cast<long>(j), lambdas[l],
             s.adaptive ? static_cast<long>(l) : -1});
  if (s.plants.empty()) return points;
  // Every run on every plant, the plant outermost: each plant a whole table.
  std::vector<SweepPoint> all;
  all.reserve(points.size() * s.plants.size());
  for (std::size_t p = 0; p < s.plants.size(); ++p)
    for (SweepPoint q : points) {
      q.run = all.size();
      q.plant_index = static_cast<long>(p);
      all.push_back(q);
    }
  return all;
}

InverseOptions inverse_options(const SweepPoint& p) {
  InverseOptions o;
  o.kind = p.kind;
  if (p.kind == InverseKind::zhou) o.k = p.k;
  if (p.kind == InverseKind::smooth) {
    o.zeta = p.zeta;
    o.omega = p.omega;
  }
  return o;
}

SweepRow run_point(const SweepSettings& settings, const SweepPoint& point) {
  SweepRow row;
  row.point = point;
  auto fail = [&row](std::string status, const std::string& message) {
    row.status = std::move(status);
    row.message = message;
    std::replace(row.message.begin(), row.message.end(), '\n', ' ');
    row.metrics = {};
    row.adaptive.reset();
  };
  try {
    if (settings.adaptive) {
      // Baselines: the fixed inverse of the setup's backlash through the same loop (and
      // drift); grid points: online RLS with the point's λ.
      AdaptiveOptions o = settings.adaptive->options;
      o.rls = point.forgetting_index >= 0;
      if (o.rls) o.forgetting = point.forgetting;
      else o.initial = settings.setup.backlash;
      AdaptiveReport r = evaluate_adaptive(settings.setup, inverse_options(point), o, settings.adaptive->drift);
      row.metrics = r.run.metrics;
      if (o.rls) row.adaptive = r.stats;
    } else if (point.plant_index >= 0) {
      EvaluationSetup on = settings.setup;  // validated with each plant in settings.validate()
      on.plant_model = settings.plants.at(static_cast<std::size_t>(point.plant_index));
      row.metrics = evaluate_metrics(on, inverse_options(point), true);
    } else {
      row.metrics = evaluate_metrics(settings.setup, inverse_options(point), true);
    }
  } catch (const SolverError& e) {
    static const std::regex flag("CV_[A-Z_]+");
    std::smatch m;
    const std::string what = e.what();
    fail(std::regex_search(what, m, flag) ? m.str() : "solver", what);
  } catch (const DataError& e) {
    fail("invalid", e.what());
  } catch (const UsageError& e) {
    fail("invalid", e.what());
  } catch (const std::exception& e) {
    fail("error", e.what());
  }
  return row;
}

// ---------------------------------------------------------------- the table's text

namespace {

const std::vector<std::string> kSolverColumns = {
    "cvode_steps", "cvode_rhs_evals", "cvode_jac_evals", "cvode_lin_setups", "cvode_error_test_failures",
    "cvode_nonlinear_iterations", "cvode_nonlinear_conv_failures"};

// The adaptive sweep's columns: λ after the ζ/ω indices, the RLS counts and the final
// estimate after the metrics.
const std::vector<std::string> kLambdaColumns = {"lambda", "lambda_index"};
const std::vector<std::string> kAdaptiveColumns = {
    "rls_updates", "offered", "accepted", "held_warmup", "held_covariance", "held_invalid", "held_change",
    "covariance_resets", "final_m", "final_c_r_deg", "final_c_l_deg"};
constexpr std::size_t kAdaptiveCounts = 8;  // of kAdaptiveColumns, then the final estimate's 3

std::vector<std::string> columns(const TableLayout& layout) {
  // A "_deg" name only where the quantity is in degrees (mm in, deg out: a catheter).
  const bool out_deg = layout.output_unit == "deg", in_deg = layout.input_unit == "deg";
  std::vector<std::string> c = {"run", "inverse", out_deg ? "zhou_k_s_per_deg" : "zhou_k", "zeta", "omega_rad_s",
                                "zeta_index", "omega_index"};
  if (layout.adaptive) c.insert(c.end(), kLambdaColumns.begin(), kLambdaColumns.end());
  if (layout.plants) c.push_back("plant");
  c.insert(c.end(), {"status", out_deg ? "max_error_deg" : "max_error", out_deg ? "rms_error_deg" : "rms_error",
                     in_deg ? "max_tracking_deg" : "max_tracking", in_deg ? "peak_rate_deg_s" : "peak_rate",
                     "peak_torque_Nm", "saturation_fraction", "window_samples"});
  if (layout.adaptive) c.insert(c.end(), kAdaptiveColumns.begin(), kAdaptiveColumns.end());
  if (layout.plant == PlantKind::cable) c.insert(c.end(), kSolverColumns.begin(), kSolverColumns.end());
  c.push_back("message");
  return c;
}

std::string header_row(const TableLayout& layout) {
  std::string line;
  for (const std::string& c : columns(layout)) line += (line.empty() ? "" : ",") + c;
  return line + "\n";
}

std::string quoted(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

/// Fields of one line: plain fields, or "quoted" ones with "" for a quote.
bool split_fields(std::string_view line, std::vector<std::string>& fields) {
  fields.clear();
  std::size_t i = 0;
  for (;;) {
    std::string f;
    if (i < line.size() && line[i] == '"') {
      ++i;
      for (;;) {
        if (i >= line.size()) return false;
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            f += '"';
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        f += line[i++];
      }
      if (i < line.size() && line[i] != ',') return false;
    } else {
      const std::size_t p = line.find(',', i);
      f = std::string(line.substr(i, p == std::string_view::npos ? std::string_view::npos : p - i));
      i = p == std::string_view::npos ? line.size() : p;
    }
    fields.push_back(std::move(f));
    if (i >= line.size()) return true;
    ++i;  // the comma
  }
}

std::string units_line(const TableLayout& layout) {
  const std::string& iu = layout.input_unit;
  const std::string& ou = layout.output_unit;
  std::string plants = layout.plants ? "; plant [-]: the index into the settings' plants (from 0)" : "";
  if (iu != "deg" || ou != "deg")
    return "# units: zhou_k" + std::string(ou == "deg" ? "_s_per_deg" : "") + " [s/" + ou +
           "], zeta [-], omega_rad_s [rad/s], max_error" + (ou == "deg" ? "_deg" : "") + ", rms_error" +
           (ou == "deg" ? "_deg" : "") + " [" + ou + "] (the output's unit), max_tracking" +
           (iu == "deg" ? "_deg" : "") + " [" + iu + "], peak_rate" + (iu == "deg" ? "_deg_s" : "") + " [" + iu +
           "/s] (the drive's, in the input's unit), peak_torque_Nm [N m], saturation_fraction [-] (of the window's "
           "samples)" + plants + "; metrics over t >= settle_s; an empty cell is not applicable (or the run failed: "
           "status)\n";
  if (layout.plants)
    return "# units: zhou_k_s_per_deg [s/deg], zeta [-], omega_rad_s [rad/s], *_deg [deg], peak_rate_deg_s "
           "[deg/s], peak_torque_Nm [N m], saturation_fraction [-] (of the window's samples)" + plants +
           "; metrics over t >= settle_s; an empty cell is not applicable (or the run failed: status)\n";
  return "# units: zhou_k_s_per_deg [s/deg], zeta [-], omega_rad_s [rad/s], *_deg [deg], peak_rate_deg_s "
         "[deg/s], peak_torque_Nm [N m], saturation_fraction [-] (of the window's samples); metrics over t >= "
         "settle_s; an empty cell is not applicable (or the run failed: status)\n";
}

std::string adaptive_units_line() {
  return "# adaptive: lambda [-] forgetting factor per RLS update; rls_updates .. covariance_resets [-] counts "
         "(docs/adaptive.md); final_m [-], final_c_r_deg, final_c_l_deg [deg]: the inverse's estimate at the end; "
         "baselines: the fixed inverse of backlash_deg, RLS off\n";
}

}  // namespace

Provenance sweep_provenance(const nlohmann::json& settings) {
  Provenance p;
  try {
    ModelFile model;
    if (settings.contains("units")) {
      model.input_unit = settings.at("units").at("input").get<std::string>();
      model.output_unit = settings.at("units").at("output").get<std::string>();
    }
    if (settings.contains("pi")) {
      const nlohmann::json& pi = settings.at("pi");
      const PiParams classical{pi.at("thresholds").get<std::vector<double>>(),
                               pi.at("weights").get<std::vector<double>>(), pi.at("linear_gain").get<double>(),
                               pi.at("offset").get<double>()};
      if (pi.value("variant", "") == "rate")  // the rate PI hashes its rate's numbers too
        model.params = RatePiParams{classical, pi.at("rate_gain").get<double>(), pi.at("rate_scale").get<double>(),
                                    pi.at("rate_window_s").get<double>()};
      else
        model.params = classical;
    } else {
      const nlohmann::json& b = settings.contains("backlash") ? settings.at("backlash") : settings.at("backlash_deg");
      model.params = BacklashParams{b.at("m").get<double>(), b.at("c_r").get<double>(), b.at("c_l").get<double>()};
    }
    p.params_hash = params_hash(model);
    const Scenario scenario = scenario_from_json(settings.at("scenario"), "sweep settings: scenario");
    p.scenario_hash = scenario_hash(scenario);
    p.bundled_scenario = bundled_scenario_of(scenario);
  } catch (const std::exception& e) {
    throw DataError(std::string("sweep settings: ") + e.what());
  }
  return p;
}

std::string sweep_file_head(const nlohmann::json& settings, std::size_t runs, const std::optional<Shard>& shard) {
  std::string head = kSweepTableMarker;
  head += "# settings: " + settings.dump() + "\n";
  head += "# settings_hash: " + settings_hash(settings) + "\n";
  // Not part of the settings (a resumed or merged table keeps its hash): what it was made
  // from. The command line is in the summary only: shards and their merge are one table.
  head += "# provenance: " + provenance_to_json(sweep_provenance(settings), false).dump() + "\n";
  head += "# runs: " + std::to_string(runs) + "\n";
  if (shard && shard->count > 1) head += "# shard: " + shard->to_string() + "\n";
  const TableLayout layout = TableLayout::of(settings);
  head += units_line(layout);
  if (layout.adaptive) head += adaptive_units_line();
  head += header_row(layout);
  return head;
}

TableLayout TableLayout::of(const nlohmann::json& settings) {
  TableLayout layout;
  try {
    layout.plant = parse_plant_kind(settings.at("plant").get<std::string>());
  } catch (const std::exception&) {
    throw DataError("settings: no valid \"plant\"");
  }
  layout.adaptive = settings.contains("adaptive");
  layout.plants = settings.contains("plants");
  if (settings.contains("units")) {
    try {
      layout.input_unit = settings.at("units").at("input").get<std::string>();
      layout.output_unit = settings.at("units").at("output").get<std::string>();
    } catch (const std::exception&) {
      throw DataError("settings: \"units\" needs \"input\" and \"output\"");
    }
  }
  return layout;
}

std::string format_sweep_row(const SweepRow& row, const TableLayout& layout) {
  const SweepPoint& p = row.point;
  std::string line = std::to_string(p.run) + "," + to_string(p.kind) + ",";
  line += (p.kind == InverseKind::zhou ? format_number(p.k) : "") + ",";
  line += (p.kind == InverseKind::smooth ? format_number(p.zeta) : "") + ",";
  line += (p.kind == InverseKind::smooth ? format_number(p.omega) : "") + ",";
  line += (p.zeta_index >= 0 ? std::to_string(p.zeta_index) : "") + ",";
  line += (p.omega_index >= 0 ? std::to_string(p.omega_index) : "") + ",";
  if (layout.adaptive) {
    line += (p.forgetting_index >= 0 ? format_number(p.forgetting) : "") + ",";
    line += (p.forgetting_index >= 0 ? std::to_string(p.forgetting_index) : "") + ",";
  }
  if (layout.plants) line += (p.plant_index >= 0 ? std::to_string(p.plant_index) : "") + ",";
  line += row.status + ",";
  const EvaluationMetrics& m = row.metrics;
  const PlantKind plant = layout.plant;
  if (row.ok()) {
    for (double x : {m.max_error_deg, m.rms_error_deg, m.max_tracking_deg, m.peak_rate_deg_s, m.peak_torque_Nm,
                     m.saturation_fraction})
      line += format_number(x) + ",";
    line += std::to_string(m.window_samples) + ",";
    if (layout.adaptive) {
      if (row.adaptive) {
        const AdaptiveStats& a = *row.adaptive;
        for (std::size_t x : {a.rls_updates, a.offered, a.accepted, a.held_warmup, a.held_covariance, a.held_invalid,
                              a.held_change, a.covariance_resets})
          line += std::to_string(x) + ",";
        for (double x : {a.final_estimate.m, a.final_estimate.c_r, a.final_estimate.c_l}) line += format_number(x) + ",";
      } else {
        line += std::string(kAdaptiveColumns.size(), ',');
      }
    }
    if (plant == PlantKind::cable) {
      const CvodeStats s = m.solver.value_or(CvodeStats{});
      for (long x : {s.steps, s.rhs_evals, s.jac_evals, s.lin_setups, s.error_test_failures, s.nonlinear_iterations,
                     s.nonlinear_conv_failures})
        line += std::to_string(x) + ",";
    }
  } else {
    line += std::string(7 + (layout.adaptive ? kAdaptiveColumns.size() : 0) +
                            (plant == PlantKind::cable ? kSolverColumns.size() : 0),
                        ',');
  }
  line += quoted(row.message) + "\n";
  return line;
}

SweepFile read_sweep_file(const std::string& path, bool allow_torn_tail) {
  const std::string text = read_file(path);
  SweepFile f;
  f.path = path;
  std::size_t pos = 0, line_no = 0;
  bool have_header = false, have_hash = false, have_runs = false;
  std::vector<std::string> names, fields;
  auto bad = [&](const std::string& what) { return DataError(path + ":" + std::to_string(line_no) + ": " + what); };
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    ++line_no;
    if (nl == std::string::npos) {
      if (!allow_torn_tail) throw bad("the last line is incomplete (no line end): a sweep that was killed? (--resume)");
      f.torn_tail = true;
      break;
    }
    std::string_view line(text.data() + pos, nl - pos);
    if (line.ends_with('\r')) line.remove_suffix(1);  // a table that went through a CRLF editor or transfer
    pos = nl + 1;
    f.complete_bytes = pos;  // everything up to here is whole lines
    if (line.starts_with("#")) {
      if (have_header) throw bad("a comment line after the header row");
      if (line.starts_with("# settings: ")) {
        try {
          f.settings = nlohmann::json::parse(line.substr(12));
        } catch (const std::exception& e) {
          throw bad(std::string("settings: not valid JSON: ") + e.what());
        }
      } else if (line.starts_with("# settings_hash: ")) {
        f.hash = std::string(line.substr(17));
        have_hash = true;
      } else if (line.starts_with("# runs: ")) {
        if (!parse_int(line.substr(8), f.runs)) throw bad("runs: not a count");
        have_runs = true;
      } else if (line.starts_with("# provenance: ")) {
        try {
          f.provenance = nlohmann::json::parse(line.substr(14));
        } catch (const std::exception& e) {
          throw bad(std::string("provenance: not valid JSON: ") + e.what());
        }
      } else if (line.starts_with("# shard: ")) {
        f.shard = Shard::parse(std::string(line.substr(9)));
      }
      continue;
    }
    if (!have_header) {
      if (f.settings.is_null() || !have_hash || !have_runs)
        throw bad("not a cablelash sweep table (no '# settings:', '# settings_hash:' or '# runs:' line)");
      if (settings_hash(f.settings) != f.hash)
        throw bad("the settings do not match their hash " + f.hash + " (edited?)");
      try {
        f.layout = TableLayout::of(f.settings);
      } catch (const DataError& e) {
        throw bad(e.what());
      }
      if (std::string(line) + "\n" != header_row(f.layout)) throw bad("unexpected header row (columns)");
      names = columns(f.layout);
      have_header = true;
      continue;
    }
    if (!split_fields(line, fields) || fields.size() != names.size())
      throw bad("expected " + std::to_string(names.size()) + " fields, got a malformed row");
    SweepRow row;
    SweepPoint& p = row.point;
    auto number = [&](std::size_t i, double& x) {
      if (fields[i].empty()) return false;
      if (!parse_double(fields[i], x)) throw bad("'" + fields[i] + "' is not a number (column \"" + names[i] + "\")");
      return true;
    };
    auto count = [&](std::size_t i, auto& x) {
      if (fields[i].empty()) return false;
      if (!parse_int(fields[i], x)) throw bad("'" + fields[i] + "' is not a count (column \"" + names[i] + "\")");
      return true;
    };
    if (!count(0, p.run) || p.run >= f.runs) throw bad("run: missing or not below the run count");
    try {
      p.kind = parse_inverse_kind(fields[1]);
    } catch (const std::exception&) {
      throw bad("inverse: unknown \"" + fields[1] + "\"");
    }
    number(2, p.k);
    number(3, p.zeta);
    number(4, p.omega);
    count(5, p.zeta_index);
    count(6, p.omega_index);
    std::size_t c = 7;  // the next column
    if (f.layout.adaptive) {
      const bool has_lambda = number(c, p.forgetting);
      if (count(c + 1, p.forgetting_index) != has_lambda) throw bad("lambda and lambda_index: one without the other");
      c += 2;
    }
    if (f.layout.plants) {
      if (!count(c, p.plant_index) || p.plant_index >= static_cast<long>(f.settings.at("plants").size()))
        throw bad("plant: missing or not an index into the settings' plants");
      ++c;
    }
    row.status = fields[c++];
    if (row.status.empty()) throw bad("status: empty");
    if (row.ok()) {
      EvaluationMetrics& m = row.metrics;
      double* metric[] = {&m.max_error_deg, &m.rms_error_deg, &m.max_tracking_deg, &m.peak_rate_deg_s,
                          &m.peak_torque_Nm, &m.saturation_fraction};
      for (std::size_t i = 0; i < 6; ++i, ++c)
        if (!number(c, *metric[i])) throw bad("column \"" + names[c] + "\" is empty in an ok row");
      count(c++, m.window_samples);
      if (f.layout.adaptive) {
        AdaptiveStats a;
        std::size_t* counts[] = {&a.rls_updates, &a.offered, &a.accepted, &a.held_warmup, &a.held_covariance,
                                 &a.held_invalid, &a.held_change, &a.covariance_resets};
        double* estimate[] = {&a.final_estimate.m, &a.final_estimate.c_r, &a.final_estimate.c_l};
        std::size_t given = 0;
        for (std::size_t i = 0; i < kAdaptiveCounts; ++i) given += count(c++, *counts[i]) ? 1 : 0;
        for (double* x : estimate) given += number(c++, *x) ? 1 : 0;
        if (given != 0 && given != kAdaptiveColumns.size())
          throw bad("the RLS columns (rls_updates .. final_c_l_deg) are partly empty");
        if (given != 0) row.adaptive = a;
      }
      if (f.layout.plant == PlantKind::cable) {
        CvodeStats s;
        long* stat[] = {&s.steps, &s.rhs_evals, &s.jac_evals, &s.lin_setups, &s.error_test_failures,
                        &s.nonlinear_iterations, &s.nonlinear_conv_failures};
        for (std::size_t i = 0; i < 7; ++i) count(c++, *stat[i]);
        m.solver = s;
      }
    }
    row.message = fields.back();
    f.rows.push_back(std::move(row));
  }
  if (!have_header) {
    if (allow_torn_tail && !f.settings.is_null()) return f;  // killed while writing the head
    throw DataError(path + ": not a cablelash sweep table (no header row)");
  }
  return f;
}

std::string format_sweep_table(const nlohmann::json& settings, const std::vector<SweepRow>& rows) {
  const TableLayout layout = TableLayout::of(settings);
  std::string text;
  for (const SweepRow& r : rows) text += format_sweep_row(r, layout);
  return text;
}

// ---------------------------------------------------------------- running

namespace {

std::string whole_table(const nlohmann::json& settings, std::size_t runs, const std::optional<Shard>& shard,
                        const std::vector<SweepRow>& rows) {
  return sweep_file_head(settings, runs, shard) + format_sweep_table(settings, rows);
}

}  // namespace

SweepReport run_sweep(const SweepRequest& request) {
  OutputSet out;
  out.declare(request.output, "-o");
  SweepReport report = run_sweep(request, out);
  out.commit();
  return report;
}

SweepReport run_sweep(const SweepRequest& request, OutputSet& out) {
  const SweepSettings& settings = request.settings;
  settings.validate();
  if (request.shard.count < 1 || request.shard.index >= request.shard.count)
    throw UsageError("shard: " + request.shard.to_string() + " is not I/N with 0 <= I < N");
  if (request.output.empty()) throw UsageError("sweep: an output (-o) is needed");
  SweepReport report;
  report.settings = settings_json(settings);
  report.hash = settings_hash(report.settings);
  const std::vector<SweepPoint> points = sweep_points(settings);
  const TableLayout layout = TableLayout::of(report.settings);
  const std::optional<Shard> shard =
      request.shard.count > 1 ? std::optional<Shard>(request.shard) : std::nullopt;
  auto same_shard = [&](const std::optional<Shard>& s) {
    const Shard a = s.value_or(Shard{}), b = shard.value_or(Shard{});
    return a.index == b.index && a.count == b.count;
  };

  std::map<std::size_t, SweepRow> done;
  // A journal goes beside a file; stdout, devices and FIFOs get none (and cannot resume).
  const std::string journal_path = beside(request.output, ".partial");
  const bool to_stdout = journal_path.empty();
  Journal* journal = nullptr;
  if (to_stdout) {
    if (request.resume) throw FieldError(Problem{"resume", "", "needs an output file, not stdout or a device"});
    out.check();
  } else {
    journal = &out.journal(journal_path, "the journal (-o + .partial)", kSweepTableMarker);
    out.check();  // the journal with the outputs and inputs, before any run
    std::error_code ec;
    const bool have_journal = journal->exists();
    const bool have_output = std::filesystem::exists(request.output, ec);
    auto adopt = [&](const SweepFile& f, const std::string& what) {
      if (f.hash != report.hash)
        throw UsageError(what + " is of a different sweep (settings hash " + f.hash + ", this sweep " + report.hash +
                         "): remove it or run without resuming");
      if (!same_shard(f.shard))
        throw UsageError(what + " is shard " + f.shard.value_or(Shard{}).to_string() + ", this run is shard " +
                         request.shard.to_string());
      for (const SweepRow& r : f.rows) {
        if (!request.shard.holds(r.point.run))
          throw DataError(what + ": run " + std::to_string(r.point.run) + " is not in shard " + request.shard.to_string());
        done.emplace(r.point.run, r);  // a duplicate (same settings: same row) counts once
      }
    };
    if (request.resume && have_journal) {
      SweepFile f;
      try {
        f = read_sweep_file(journal_path, true);
      } catch (const DataError& e) {
        throw DataError(std::string(e.what()) + "; this journal cannot be resumed: delete " + journal_path +
                        " to start the sweep over");
      }
      if (f.settings.is_null() || f.complete_bytes == 0) {
        journal->start(sweep_file_head(report.settings, points.size(), shard));  // killed before its head
      } else {
        adopt(f, journal_path);
        if (f.torn_tail) report.torn_dropped = 1;
        journal->resume_at(f.complete_bytes);
      }
    } else {
      if (request.resume && have_output) adopt(read_sweep_file(request.output, false), request.output);
      journal->start(sweep_file_head(report.settings, points.size(), shard));
      // Rows of a finished table being resumed: carried into the new journal.
      for (const auto& [run, row] : done) journal->append(format_sweep_row(row, layout));
    }
  }
  report.resumed = done.size();

  std::vector<SweepPoint> pending;
  std::size_t mine = 0;
  for (const SweepPoint& p : points) {
    if (!request.shard.holds(p.run)) continue;
    ++mine;
    if (done.count(p.run) == 0) pending.push_back(p);
  }
  std::vector<SweepRow> fresh(pending.size());
  std::mutex mutex;
  std::size_t finished = done.size();
  std::exception_ptr write_error;
  const auto start = std::chrono::steady_clock::now();
  const int threads = request.threads == 0 ? tbb::task_arena::automatic : static_cast<int>(request.threads);
  tbb::task_arena arena(threads);
  report.threads = static_cast<unsigned>(arena.max_concurrency());
  if (request.progress) request.progress(finished, mine);
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, pending.size(), 1),
        [&](const tbb::blocked_range<std::size_t>& range) {
          for (std::size_t i = range.begin(); i != range.end(); ++i) {
            fresh[i] = run_point(settings, pending[i]);
            const std::string line = format_sweep_row(fresh[i], layout);
            std::lock_guard<std::mutex> lock(mutex);
            try {
              if (journal && !write_error) journal->append(line);
            } catch (...) {
              write_error = std::current_exception();
            }
            ++finished;
            if (request.progress) request.progress(finished, mine);
          }
        },
        tbb::simple_partitioner());
  });
  if (write_error) std::rethrow_exception(write_error);
  report.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report.ran = pending.size();
  // The rows in run order, one copy: `fresh` is in run order already (pending is), the
  // resumed ones are merged in (a grid's rows were held three times: 1.75 kB a row).
  if (done.empty()) {
    report.rows = std::move(fresh);
  } else {
    report.rows.reserve(done.size() + fresh.size());
    auto f = fresh.begin();
    for (auto& [run, row] : done) {
      for (; f != fresh.end() && f->point.run < run; ++f) report.rows.push_back(std::move(*f));
      report.rows.push_back(std::move(row));
    }
    for (; f != fresh.end(); ++f) report.rows.push_back(std::move(*f));
    done.clear();
  }
  fresh = {};

  out.set(request.output, whole_table(report.settings, points.size(), shard, report.rows));
  return report;  // the caller's commit puts the table in place and removes the journal
}

// ---------------------------------------------------------------- merge

MergeReport merge_sweep_files(const std::vector<std::string>& paths, const std::string& output) {
  OutputSet out;
  for (const std::string& p : paths) out.add_input(p, "the shard");
  out.declare(output, "-o");
  out.check();
  MergeReport report = merge_sweep_files(paths, output, out);
  out.commit();
  return report;
}

MergeReport merge_sweep_files(const std::vector<std::string>& paths, const std::string& output, OutputSet& out) {
  if (paths.empty()) throw UsageError("merge: no shard files given");
  std::vector<SweepFile> files;
  files.reserve(paths.size());
  for (const std::string& p : paths) files.push_back(read_sweep_file(p, false));
  const SweepFile& first = files.front();
  const std::size_t count = first.shard.value_or(Shard{}).count;
  std::map<std::size_t, std::string> shard_file;  // shard index -> file
  std::map<std::size_t, std::pair<SweepRow, std::string>> rows;
  for (const SweepFile& f : files) {
    if (f.hash != first.hash)
      throw DataError(f.path + ": a shard of a different sweep (settings hash " + f.hash + ", " + first.path +
                      " has " + first.hash + ")");
    const Shard s = f.shard.value_or(Shard{});
    if (s.count != count)
      throw DataError(f.path + ": shard " + s.to_string() + " of " + std::to_string(s.count) + " shards, " +
                      first.path + " is one of " + std::to_string(count));
    if (auto [it, fresh] = shard_file.emplace(s.index, f.path); !fresh)
      throw DataError(f.path + " and " + it->second + " are both shard " + s.to_string());
    for (const SweepRow& r : f.rows) {
      if (!s.holds(r.point.run))
        throw DataError(f.path + ": run " + std::to_string(r.point.run) + " does not belong to shard " + s.to_string());
      if (auto [it, fresh] = rows.emplace(r.point.run, std::make_pair(r, f.path)); !fresh)
        throw DataError("run " + std::to_string(r.point.run) + " is in " + it->second.second + " and in " + f.path +
                        " (duplicate grid point)");
    }
  }
  if (rows.size() != first.runs) {
    std::vector<std::size_t> missing;
    for (std::size_t r = 0; r < first.runs && missing.size() < 5; ++r)
      if (rows.count(r) == 0) missing.push_back(r);
    std::string msg = "merge: " + std::to_string(first.runs - rows.size()) + " of " + std::to_string(first.runs) +
                      " runs are missing (runs";
    for (std::size_t r : missing) msg += " " + std::to_string(r);
    msg += first.runs - rows.size() > missing.size() ? " ...)" : ")";
    std::string absent;
    for (std::size_t i = 0; i < count; ++i)
      if (shard_file.count(i) == 0) absent += (absent.empty() ? "" : ", ") + Shard{i, count}.to_string();
    msg += absent.empty() ? ": a shard file is incomplete" : "; shards not given: " + absent;
    throw DataError(msg);
  }
  MergeReport report;
  report.settings = first.settings;
  report.hash = first.hash;
  report.shards = files.size();
  for (auto& [run, entry] : rows) report.rows.push_back(std::move(entry.first));
  if (!output.empty()) out.set(output, whole_table(report.settings, first.runs, std::nullopt, report.rows));
  return report;
}

// ---------------------------------------------------------------- summary

bool SweepObjective::feasible(const EvaluationMetrics& m) const noexcept {
  if (max_saturation_fraction && m.saturation_fraction > *max_saturation_fraction) return false;
  if (max_rate_deg_s && m.peak_rate_deg_s > *max_rate_deg_s) return false;
  if (max_torque_Nm && m.peak_torque_Nm > *max_torque_Nm) return false;
  return true;
}

void SweepObjective::validate() const {
  auto check = [](const char* name, const std::optional<double>& x) {
    if (x && !(std::isfinite(*x) && *x >= 0.0))
      throw FieldError(number_problem(name, *x, "must be a finite number >= 0"));
  };
  check("max_saturation_fraction", max_saturation_fraction);
  check("max_rate_deg_s", max_rate_deg_s);
  check("max_torque_Nm", max_torque_Nm);
}

nlohmann::json to_json(const EvaluationMetrics& m) {
  nlohmann::json j = {{"max_error_deg", m.max_error_deg},     {"rms_error_deg", m.rms_error_deg},
                      {"max_tracking_deg", m.max_tracking_deg}, {"peak_rate_deg_s", m.peak_rate_deg_s},
                      {"peak_torque_Nm", m.peak_torque_Nm},   {"saturation_fraction", m.saturation_fraction},
                      {"window_samples", m.window_samples}};
  if (m.solver) j["solver"] = to_json(*m.solver);
  return j;
}

nlohmann::json to_json(const ModelParams& params) {
  if (const auto* b = std::get_if<BacklashParams>(&params))
    return {{"model", "backlash"}, {"m", b->m}, {"c_r", b->c_r}, {"c_l", b->c_l}};
  if (const auto* r = std::get_if<RatePiParams>(&params)) {
    nlohmann::json j = to_json(ModelParams{r->pi});
    j.update({{"variant", "rate"}, {"rate_gain", r->rate_gain}, {"rate_scale", r->rate_scale},
              {"rate_window_s", r->rate_window_s}});
    return j;
  }
  const PiParams& p = std::get<PiParams>(params);
  return {{"model", "pi"}, {"thresholds", p.thresholds}, {"weights", p.weights}, {"linear_gain", p.linear_gain},
          {"offset", p.offset}};
}

nlohmann::json to_json(const SweepRow& row) {
  const SweepPoint& p = row.point;
  nlohmann::json j = {{"run", p.run}, {"inverse", to_string(p.kind)}, {"status", row.status}};
  if (p.kind == InverseKind::zhou) j["zhou_k_s_per_deg"] = p.k;
  if (p.kind == InverseKind::smooth) {
    j["zeta"] = p.zeta;
    j["omega_rad_s"] = p.omega;
    j["zeta_index"] = p.zeta_index;
    j["omega_index"] = p.omega_index;
  }
  if (p.forgetting_index >= 0) {
    j["lambda"] = p.forgetting;
    j["lambda_index"] = p.forgetting_index;
  }
  if (p.plant_index >= 0) j["plant"] = p.plant_index;
  if (row.ok()) j["metrics"] = to_json(row.metrics);
  if (row.adaptive) {
    const AdaptiveStats& a = *row.adaptive;
    j["adaptive"] = {{"rls_updates", a.rls_updates}, {"offered", a.offered}, {"accepted", a.accepted},
                     {"held", {{"warmup", a.held_warmup}, {"covariance", a.held_covariance},
                               {"invalid", a.held_invalid}, {"change", a.held_change}}},
                     {"covariance_resets", a.covariance_resets},
                     {"final_estimate_deg", {{"m", a.final_estimate.m}, {"c_r", a.final_estimate.c_r},
                                             {"c_l", a.final_estimate.c_l}}}};
  }
  else j["message"] = row.message;
  return j;
}

nlohmann::json best_on_edge(const nlohmann::json& grid, const SweepPoint& best) {
  // An axis of one value is the user's choice, not an edge; otherwise the first or last
  // value of an axis means the optimum may lie beyond it.
  nlohmann::json edges = nlohmann::json::array();
  std::string where, widen;
  auto check = [&](const char* key, const char* flag, const char* symbol, const char* unit, long index, double value) {
    const nlohmann::json& a = grid.at(key);
    const long n = a.at("n").get<long>();
    if (n < 2 || (index != 0 && index != n - 1)) return;
    const bool low = index == 0;
    const std::string range = message_number(a.at("lo").get<double>()) + ":" + message_number(a.at("hi").get<double>()) +
                              ":" + std::to_string(n);
    edges.push_back({{"axis", key}, {"side", low ? "low" : "high"}, {"value", value}, {"flag", flag}, {"grid", range}});
    where += std::string(where.empty() ? "" : " and ") + (low ? "lower " : "upper ") + symbol + " edge";
    widen += std::string(widen.empty() ? "" : "; ") + "widen " + flag + " (now " + range + ") " +
             (low ? "below " : "above ") + message_number(value) + unit;
  };
  check("zeta", "--zeta", "ζ", "", best.zeta_index, best.zeta);
  check("omega_rad_s", "--omega", "ω", " rad/s", best.omega_index, best.omega);
  if (edges.empty()) return nullptr;
  return {{"edges", edges},
          {"message", "the best grid point (ζ " + message_number(best.zeta) + ", ω " + message_number(best.omega) +
                          " rad/s) lies on the grid's " + where + ": the optimum may lie beyond it; " + widen}};
}

void label_metric_units(nlohmann::json& m, const std::string& iu, const std::string& ou) {
  if (iu == "deg" && ou == "deg") return;
  const auto rename = [&](const char* from, const char* to, bool lies) {
    if (!lies || !m.contains(from)) return;
    m[to] = m[from];
    m.erase(from);
  };
  rename("max_error_deg", "max_error", ou != "deg");
  rename("rms_error_deg", "rms_error", ou != "deg");
  rename("max_tracking_deg", "max_tracking", iu != "deg");
  rename("peak_rate_deg_s", "peak_rate", iu != "deg");
  m["units"] = {{"error", ou}, {"tracking", iu}, {"rate", iu + "/s"}};
}

nlohmann::json summarize_sweep(const nlohmann::json& settings, const std::vector<SweepRow>& rows,
                               const SweepObjective& objective) {
  objective.validate();
  const TableLayout layout = TableLayout::of(settings);
  const std::string& iu = layout.input_unit;
  const std::string& ou = layout.output_unit;
  const std::string metric = std::string(objective.rms ? "rms_error" : "max_error") + (ou == "deg" ? "_deg" : "");
  auto limit = [](const std::optional<double>& x) { return x ? nlohmann::json(*x) : nlohmann::json(nullptr); };
  auto row_json = [&](const SweepRow& r) {
    nlohmann::json j = to_json(r);
    if (j.contains("metrics")) label_metric_units(j["metrics"], iu, ou);
    if (ou != "deg" && j.contains("zhou_k_s_per_deg")) {
      j["zhou_k_s_per_output_unit"] = j["zhou_k_s_per_deg"];
      j.erase("zhou_k_s_per_deg");
    }
    return j;
  };
  // A candidate is a run, or with many plants a point over all of them (feasible on
  // each, its value the worst plant's or the mean).
  const bool many = layout.plants;
  const nlohmann::json plants = many ? settings.at("plants") : nlohmann::json::array();
  const std::size_t n_plants = many ? plants.size() : 1;
  std::vector<std::vector<const SweepRow*>> groups;
  std::map<std::tuple<int, double, long, long, long>, std::size_t> group_of;
  std::size_t ok = 0;
  std::map<std::string, std::size_t> failures;
  for (const SweepRow& r : rows) {
    if (r.ok()) ++ok;
    else ++failures[r.status];
    if (!many) {
      groups.push_back({&r});
      continue;
    }
    const SweepPoint& p = r.point;
    const auto key = std::make_tuple(static_cast<int>(p.kind), p.k, p.zeta_index, p.omega_index, p.forgetting_index);
    const auto [it, fresh] = group_of.emplace(key, groups.size());
    if (fresh) groups.emplace_back(n_plants, nullptr);
    if (p.plant_index < 0 || static_cast<std::size_t>(p.plant_index) >= n_plants)
      throw DataError("sweep rows: run " + std::to_string(p.run) + " has no plant of the settings' plants");
    groups[it->second][static_cast<std::size_t>(p.plant_index)] = &r;
  }
  struct Outcome {
    bool complete = true;  // every plant's run is there and ok
    bool feasible = true;
    double value = 0.0;
    const SweepRow* decisive = nullptr;  // the worst plant's run (the run itself with one plant)
  };
  auto outcome = [&](const std::vector<const SweepRow*>& g) {
    Outcome o;
    double sum = 0.0, worst = 0.0;
    for (const SweepRow* r : g) {
      if (r == nullptr || !r->ok()) {
        o.complete = o.feasible = false;
        continue;
      }
      if (!objective.feasible(r->metrics)) o.feasible = false;
      const double v = objective.value(r->metrics);
      sum += v;
      if (o.decisive == nullptr || v > worst) {
        worst = v;
        o.decisive = r;
      }
    }
    o.feasible = o.feasible && o.complete;
    o.value = objective.mean_over_plants ? sum / static_cast<double>(g.size()) : worst;
    return o;
  };
  auto over_plants = [&](const std::vector<const SweepRow*>& g, const Outcome& o) {
    nlohmann::json each = nlohmann::json::array();
    for (std::size_t i = 0; i < g.size(); ++i) {
      nlohmann::json e = {{"plant", i}, {"file", plants.at(i).at("file")}, {"model", plants.at(i).at("params").at("model")}};
      if (g[i] == nullptr) {
        e["status"] = "missing";
      } else {
        e["status"] = g[i]->status;
        if (g[i]->ok()) {
          e["metrics"] = to_json(g[i]->metrics);
          label_metric_units(e["metrics"], iu, ou);
        } else {
          e["message"] = g[i]->message;
        }
      }
      each.push_back(std::move(e));
    }
    return nlohmann::json{{"objective", objective.mean_over_plants ? "mean" : "worst"},
                          {"metric", metric},
                          {"value", o.complete ? nlohmann::json(o.value) : nlohmann::json(nullptr)},
                          {"plants", each}};
  };
  const std::vector<const SweepRow*>* best = nullptr;
  Outcome best_outcome;
  std::size_t feasible = 0;
  for (const auto& g : groups) {
    const SweepRow* any = g.front() != nullptr ? g.front() : g.back();
    if (any == nullptr || any->point.kind != InverseKind::smooth) continue;
    const Outcome o = outcome(g);
    if (!o.feasible) continue;
    ++feasible;
    if (best == nullptr || o.value < best_outcome.value) {
      best = &g;
      best_outcome = o;
    }
  }
  nlohmann::json objective_json = {{"metric", metric},
                                   {"constraints", {{"max_saturation_fraction", limit(objective.max_saturation_fraction)},
                                                    {"max_rate_deg_s", limit(objective.max_rate_deg_s)},
                                                    {"max_torque_Nm", limit(objective.max_torque_Nm)}}}};
  if (many) objective_json["over_plants"] = objective.mean_over_plants ? "mean" : "worst";
  if (iu != "deg") {
    // The drive's rate limit is in the input's unit per second (mm/s for a tendon).
    nlohmann::json& c = objective_json["constraints"];
    c["max_rate"] = c["max_rate_deg_s"];
    c.erase("max_rate_deg_s");
    c["units"] = {{"max_rate", iu + "/s"}};
  }
  nlohmann::json doc = {
      {"schema_version", 1},
      {"settings_hash", settings_hash(settings)},
      {"settings", settings},
      {"provenance", provenance_to_json(sweep_provenance(settings))},
      {"objective", objective_json},
      {"counts", {{"runs", rows.size()}, {"ok", ok}, {"failed", rows.size() - ok}, {"failures", failures},
                  {"feasible_grid_points", feasible}}},
      {"best", nullptr},
      {"baselines", nlohmann::json::array()}};
  if (many) {
    doc["provenance"]["plant_params_hashes"] = nlohmann::json::array();
    for (const nlohmann::json& p : plants) doc["provenance"]["plant_params_hashes"].push_back(p.at("params_hash"));
  }
  // The grid's values, for heatmaps (row zeta_index, column omega_index of the table).
  try {
    const nlohmann::json& g = settings.at("grid");
    const Spacing spacing = parse_spacing(g.at("spacing").get<std::string>());
    auto axis = [&](const char* key) {
      const nlohmann::json& a = g.at(key);
      return GridAxis{a.at("lo").get<double>(), a.at("hi").get<double>(), a.at("n").get<std::size_t>()}.values(spacing);
    };
    doc["grid"] = {{"zeta", axis("zeta")}, {"omega_rad_s", axis("omega_rad_s")}, {"spacing", to_string(spacing)}};
    if (g.contains("lambda")) doc["grid"]["lambda"] = g.at("lambda").get<std::vector<double>>();
  } catch (const std::exception& e) {
    throw DataError(std::string("sweep settings: grid: ") + e.what());
  }
  if (best != nullptr) {
    doc["best"] = row_json(*best_outcome.decisive);
    if (many) doc["best"]["over_plants"] = over_plants(*best, best_outcome);
  }
  doc["best_on_edge"] =
      best != nullptr ? best_on_edge(settings.at("grid"), best_outcome.decisive->point) : nlohmann::json(nullptr);
  if (settings.contains("adaptive")) {
    // The best of each λ's ζ × ω grid: how much the forgetting factor matters.
    std::map<long, const SweepRow*> per_lambda;
    for (const SweepRow& r : rows) {
      if (!r.ok() || r.point.forgetting_index < 0 || !objective.feasible(r.metrics)) continue;
      const SweepRow*& b = per_lambda[r.point.forgetting_index];
      if (b == nullptr || objective.value(r.metrics) < objective.value(b->metrics)) b = &r;
    }
    doc["best_per_lambda"] = nlohmann::json::array();
    for (const auto& [index, row] : per_lambda) doc["best_per_lambda"].push_back(row_json(*row));
  }
  for (const auto& g : groups) {
    const Outcome o = outcome(g);
    const SweepRow* shown = o.decisive;
    for (const SweepRow* r : g) shown = shown != nullptr ? shown : r;
    if (shown == nullptr || shown->point.kind == InverseKind::smooth) continue;
    nlohmann::json b = row_json(*shown);
    if (o.complete) {
      b["feasible"] = o.feasible;
      const double best_value = best != nullptr ? best_outcome.value : 0.0;
      // How many times the best grid point's error fits into the baseline's.
      b["ratio_to_best"] = best != nullptr && best_value > 0.0 ? nlohmann::json(o.value / best_value)
                                                               : nlohmann::json(nullptr);
    }
    if (many) b["over_plants"] = over_plants(g, o);
    doc["baselines"].push_back(std::move(b));
  }
  return doc;
}

}  // namespace cablelash
