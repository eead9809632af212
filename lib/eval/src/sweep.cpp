// The ζ/ω sweep: grid, runs, the table and its journal, shards, merge, summary (sweep.hpp).
#include "cablelash/eval/sweep.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <map>
#include <mutex>
#include <regex>
#include <set>
#include <sstream>
#include <tuple>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <tbb/parallel_pipeline.h>
#include <tbb/task_arena.h>

#include "cablelash/core/budget.hpp"
#include "cablelash/core/cancel.hpp"
#include "cablelash/core/error.hpp"
#include "cablelash/core/provenance.hpp"
#include "cablelash/core/problem.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/core/version.hpp"
#include "cablelash/io/file_io.hpp"
#include "cablelash/io/open_files.hpp"
#include "cablelash/io/provenance_json.hpp"
#include "cablelash/plant/scenario.hpp"
#include "cablelash/plant/simulate.hpp"
#include "cablelash/eval/sweep_summary.hpp"
#include "sweep_summary_parts.hpp"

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
    // A PI inverse: RLS estimates its weights, gain and offset (its thresholds kept). What
    // evaluate_adaptive refuses for every row is refused here once, before the grid.
    if (setup.inverse_rate_pi)
      throw UsageError("adaptive: the online RLS estimates a backlash or a classical PI; the inverse is a "
                       "rate-dependent PI: run the sweep without --adaptive rls");
    if (setup.inverse_pi && adaptive->drift.kind != BacklashDrift::Kind::none &&
        std::holds_alternative<PiParams>(plant_model_params(setup)))
      throw UsageError("drift: only a backlash plant drifts by a model; the plant model is a PI");
    if (!setup.inverse_pi && adaptive->options.initial_pi)
      throw UsageError("adaptive: an initial PI estimate needs a PI inverse (--params of a PI model)");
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
    if (e.inverse_rate_pi) doc["rate_from"] = to_string(e.rate_from);  // the exact and smooth runs' inverse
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
    // The scenario motor's load and its integrator, where the runs use them: a position
    // servo (--servo) or an identified actuator (--actuator) drives the plant instead, so
    // a sweep of either does not change (nor its hash) with --load or --integrator.
    if (!e.servo && !e.actuator_model)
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
    if (e.inverse_pi) {
      // RLS over the PI's weights, gain and offset: its initial estimate is a PI (the
      // params' own unless --initial-params); a backlash sweep keeps its settings and hash.
      doc["adaptive"].erase("initial_deg");
      doc["adaptive"]["initial_pi"] = to_json(ModelParams{o.initial_pi.value_or(*e.inverse_pi)});
      doc["adaptive"]["baselines"] = "fixed inverse of pi, RLS off";
    }
  }
  return doc;
}

std::string settings_hash(const nlohmann::json& settings) { return content_hash(settings.dump()); }

namespace {

/// Settings written before a servo's or an identified actuator's sweep left out the
/// scenario motor's load and integrator, which its runs never used: the same sweep.
bool same_sweep_but_unused_load(const nlohmann::json& before, const nlohmann::json& now) {
  if (now.contains("backlash_plant") || !before.contains("backlash_plant")) return false;
  if (!now.contains("servo") && !now.contains("actuator_model")) return false;
  nlohmann::json b = before;
  b.erase("backlash_plant");
  return b == now;
}

}  // namespace

namespace {

/// The runs of a sweep, each made when asked for (a grid of any size holds its axes only).
class SweepGrid {
 public:
  explicit SweepGrid(const SweepSettings& s)
      : zs_(s.zeta.values(s.spacing)), ws_(s.omega.values(s.spacing)),
        lambdas_(s.adaptive ? s.adaptive->forgetting : std::vector<double>{0.0}), adaptive_(s.adaptive.has_value()),
        plants_(s.plants.size()) {
    if (s.baseline_none) baselines_.push_back({0, InverseKind::none, 0, 0, 0, -1, -1});
    if (s.baseline_exact) baselines_.push_back({0, InverseKind::exact, 0, 0, 0, -1, -1});
    for (double k : s.zhou_k) baselines_.push_back({0, InverseKind::zhou, k, 0, 0, -1, -1});
    per_plant_ = baselines_.size() + lambdas_.size() * zs_.size() * ws_.size();
  }
  [[nodiscard]] std::size_t size() const noexcept { return per_plant_ * std::max<std::size_t>(1, plants_); }
  /// Run `run`: the baselines, then λ outermost, each λ a whole ζ × ω grid (ζ-major); with
  /// many plants every run on each, the plant outermost.
  [[nodiscard]] SweepPoint point(std::size_t run) const {
    const std::size_t q = run % per_plant_;
    SweepPoint p;
    if (q < baselines_.size()) {
      p = baselines_[q];
    } else {
      const std::size_t g = q - baselines_.size(), cells = zs_.size() * ws_.size();
      const std::size_t l = g / cells, i = g % cells / ws_.size(), j = g % ws_.size();
      p = {0, InverseKind::smooth, 0, zs_[i], ws_[j], static_cast<long>(i), static_cast<long>(j), lambdas_[l],
           adaptive_ ? static_cast<long>(l) : -1};
    }
    p.run = run;
    if (plants_ > 0) p.plant_index = static_cast<long>(run / per_plant_);
    return p;
  }

 private:
  std::vector<double> zs_, ws_, lambdas_;
  bool adaptive_ = false;
  std::size_t plants_ = 0;
  std::vector<SweepPoint> baselines_;
  std::size_t per_plant_ = 0;
};

}  // namespace

std::vector<SweepPoint> sweep_points(const SweepSettings& s) {
  const SweepGrid grid(s);
  std::vector<SweepPoint> points;
  points.reserve(grid.size());
  for (std::size_t run = 0; run < grid.size(); ++run) points.push_back(grid.point(run));
  return points;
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
      if (o.rls) {
        o.forgetting = point.forgetting;
      } else {
        o.initial = settings.setup.backlash;
        if (settings.setup.inverse_pi) o.initial_pi = settings.setup.inverse_pi;
      }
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
  } catch (const Cancelled&) {
    throw;  // Ctrl-C (cancel.hpp) stops the sweep: not a failed run's row in the journal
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
const std::vector<std::string> kAdaptiveCountColumns = {
    "rls_updates", "offered", "accepted", "held_warmup", "held_covariance", "held_invalid", "held_change",
    "covariance_resets"};
constexpr std::size_t kAdaptiveCounts = 8;

/// The estimate in use at the end: a backlash's m, c_r, c_l, or a PI's w_1..w_K, g, d
/// (the names of evaluate's estimates CSV, "final_" before them).
std::vector<std::string> final_estimate_columns(const TableLayout& layout) {
  if (layout.pi_terms == 0) return {"final_m", "final_c_r_deg", "final_c_l_deg"};
  std::vector<std::string> c;
  for (std::size_t i = 0; i < layout.pi_terms; ++i) c.push_back("final_w_" + std::to_string(i + 1));
  c.push_back("final_g");
  c.push_back("final_d");
  return c;
}

std::size_t adaptive_column_count(const TableLayout& layout) {
  return kAdaptiveCounts + (layout.pi_terms == 0 ? 3 : layout.pi_terms + 2);
}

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
  if (layout.adaptive) {
    c.insert(c.end(), kAdaptiveCountColumns.begin(), kAdaptiveCountColumns.end());
    for (std::string& name : final_estimate_columns(layout)) c.push_back(std::move(name));
  }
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

std::string adaptive_units_line(const TableLayout& layout) {
  if (layout.pi_terms > 0) {
    const std::string& iu = layout.input_unit;
    const std::string& ou = layout.output_unit;
    return "# adaptive: lambda [-] forgetting factor per RLS update; rls_updates .. covariance_resets [-] counts "
           "(docs/adaptive.md); final_w_1 .. final_w_" + std::to_string(layout.pi_terms) + ", final_g [" + ou + "/" +
           iu + "], final_d [" + ou + "]: the inverse PI's weights (thresholds r_i as in the settings' pi), linear "
           "gain and offset in use at the end (as evaluate's estimates CSV: w_i, g, d); baselines: the fixed inverse "
           "of pi, RLS off\n";
  }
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
  if (layout.adaptive) head += adaptive_units_line(layout);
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
  if (layout.adaptive && settings.contains("pi")) {
    try {
      layout.pi_thresholds = settings.at("pi").at("thresholds").get<std::vector<double>>();
    } catch (const std::exception&) {
      throw DataError("settings: \"pi\" needs \"thresholds\"");
    }
    layout.pi_terms = layout.pi_thresholds.size();
    if (layout.pi_terms == 0) throw DataError("settings: \"pi\" has no thresholds");
  }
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
        if (layout.pi_terms > 0) {
          if (!a.final_pi || a.final_pi->weights.size() != layout.pi_terms)
            throw DataError("sweep row: run " + std::to_string(p.run) + ": no final PI estimate of " +
                            std::to_string(layout.pi_terms) + " weights");
          for (double x : a.final_pi->weights) line += format_number(x) + ",";
          line += format_number(a.final_pi->linear_gain) + "," + format_number(a.final_pi->offset) + ",";
        } else {
          for (double x : {a.final_estimate.m, a.final_estimate.c_r, a.final_estimate.c_l}) line += format_number(x) + ",";
        }
      } else {
        line += std::string(adaptive_column_count(layout), ',');
      }
    }
    if (plant == PlantKind::cable) {
      const CvodeStats s = m.solver.value_or(CvodeStats{});
      for (long x : {s.steps, s.rhs_evals, s.jac_evals, s.lin_setups, s.error_test_failures, s.nonlinear_iterations,
                     s.nonlinear_conv_failures})
        line += std::to_string(x) + ",";
    }
  } else {
    line += std::string(7 + (layout.adaptive ? adaptive_column_count(layout) : 0) +
                            (plant == PlantKind::cable ? kSolverColumns.size() : 0),
                        ',');
  }
  line += quoted(row.message) + "\n";
  return line;
}

namespace {

/// The lines of a file, read 64 KiB at a time (a table of any size is never held whole).
class LineReader {
 public:
  explicit LineReader(const std::string& path) : path_(path) {
    fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) throw InputError(path + ": cannot open: " + std::strerror(errno));
    struct stat st {};
    if (::fstat(fd_, &st) == 0 && S_ISDIR(st.st_mode)) {
      ::close(fd_);
      throw InputError(path + ": is a directory, not a file");
    }
  }
  ~LineReader() { ::close(fd_); }
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;

  /// The next line without its '\n' into `line`; false at the end. `whole` is false for a
  /// last line without a line end.
  bool next(std::string& line, bool& whole) {
    line.clear();
    for (;;) {
      if (pos_ == end_) {
        if (!fill()) {
          whole = false;
          return !line.empty();
        }
      }
      const char* nl = static_cast<const char*>(std::memchr(buffer_ + pos_, '\n', end_ - pos_));
      if (nl != nullptr) {
        const std::size_t n = static_cast<std::size_t>(nl - (buffer_ + pos_));
        line.append(buffer_ + pos_, n);
        pos_ += n + 1;
        whole = true;
        return true;
      }
      line.append(buffer_ + pos_, end_ - pos_);
      pos_ = end_;
    }
  }

 private:
  bool fill() {
    for (;;) {
      const ssize_t n = ::read(fd_, buffer_, sizeof buffer_);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) throw InputError(path_ + ": read failed: " + std::strerror(errno));
      pos_ = 0;
      end_ = static_cast<std::size_t>(n);
      return n > 0;
    }
  }
  std::string path_;
  int fd_ = -1;
  char buffer_[1 << 16];
  std::size_t pos_ = 0, end_ = 0;
};

}  // namespace

SweepFile read_sweep_file(const std::string& path, bool allow_torn_tail) {
  std::vector<SweepRow> rows;
  SweepFile f = read_sweep_file(path, allow_torn_tail, [&rows](SweepRow&& r) { rows.push_back(std::move(r)); });
  f.rows = std::move(rows);
  return f;
}

namespace {

/// A sweep table read one row at a time (the parser of read_sweep_file): head() reads the
/// `#` lines and the header row, next() each row in file order, so that merge reads its
/// shards side by side, each in bounded memory.
class SweepTableReader {
 public:
  SweepTableReader(const std::string& path, bool allow_torn_tail)
      : reader_(std::make_unique<LineReader>(path)), path_(path), allow_torn_tail_(allow_torn_tail) {
    f_.path = path;
  }
  /// Up to the header row (DataError as read_sweep_file).
  const SweepFile& head() {
    SweepRow unused;
    if (!have_header && !ended_) (void)step(unused, true);
    return f_;
  }
  /// The next row in file order; false at the end (the file checked whole there).
  bool next(SweepRow& row) { return !ended_ && step(row, false); }
  [[nodiscard]] SweepFile& file() noexcept { return f_; }

 private:
  bool step(SweepRow& row, bool head_only);

  std::unique_ptr<LineReader> reader_;
  std::string path_;
  bool allow_torn_tail_ = false;
  bool ended_ = false;
  SweepFile f_;
  std::size_t pos = 0, line_no = 0;
  bool have_header = false, have_hash = false, have_runs = false;
  std::vector<std::string> names, fields;
  std::string text_line;
};

bool SweepTableReader::step(SweepRow& row, bool head_only) {
  const std::string& path = path_;
  const bool allow_torn_tail = allow_torn_tail_;
  SweepFile& f = f_;
  auto bad = [&](const std::string& what) { return DataError(path + ":" + std::to_string(line_no) + ": " + what); };
  bool whole = true;
  while (reader_->next(text_line, whole)) {
    ++line_no;
    if (!whole) {
      if (!allow_torn_tail) throw bad("the last line is incomplete (no line end): a sweep that was killed? (--resume)");
      f.torn_tail = true;
      break;
    }
    std::string_view line(text_line);
    const std::size_t nl = pos + text_line.size();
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
      f.header = true;
      if (head_only) return true;
      continue;
    }
    if (!split_fields(line, fields) || fields.size() != names.size())
      throw bad("expected " + std::to_string(names.size()) + " fields, got a malformed row");
    row = SweepRow{};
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
        std::size_t given = 0;
        for (std::size_t i = 0; i < kAdaptiveCounts; ++i) given += count(c++, *counts[i]) ? 1 : 0;
        if (f.layout.pi_terms > 0) {
          PiParams pi;
          pi.thresholds = f.layout.pi_thresholds;
          pi.weights.resize(f.layout.pi_terms);
          for (double& w : pi.weights) given += number(c++, w) ? 1 : 0;
          given += number(c++, pi.linear_gain) ? 1 : 0;
          given += number(c++, pi.offset) ? 1 : 0;
          a.final_pi = std::move(pi);
        } else {
          double* estimate[] = {&a.final_estimate.m, &a.final_estimate.c_r, &a.final_estimate.c_l};
          for (double* x : estimate) given += number(c++, *x) ? 1 : 0;
        }
        if (given != 0 && given != adaptive_column_count(f.layout))
          throw bad("the RLS columns (rls_updates .. " + names[c - 1] + ") are partly empty");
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
    return true;
  }
  ended_ = true;
  f.header = have_header;
  if (!have_header) {
    if (allow_torn_tail && !f.settings.is_null()) return false;  // killed while writing the head
    throw DataError(path + ": not a cablelash sweep table (no header row)");
  }
  return false;
}

}  // namespace

SweepFile read_sweep_file(const std::string& path, bool allow_torn_tail, const std::function<void(SweepRow&&)>& each) {
  SweepTableReader reader(path, allow_torn_tail);
  SweepRow row;
  while (reader.next(row)) each(std::move(row));
  return std::move(reader.file());
}

std::string format_sweep_table(const nlohmann::json& settings, const std::vector<SweepRow>& rows) {
  const TableLayout layout = TableLayout::of(settings);
  std::string text;
  for (const SweepRow& r : rows) text += format_sweep_row(r, layout);
  return text;
}

// ---------------------------------------------------------------- running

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
  const SweepGrid grid(settings);
  const std::size_t total = grid.size();
  const TableLayout layout = TableLayout::of(report.settings);
  const Shard& me = request.shard;
  const std::optional<Shard> shard = me.count > 1 ? std::optional<Shard>(me) : std::nullopt;
  auto same_shard = [&](const std::optional<Shard>& s) {
    const Shard x = s.value_or(Shard{}), y = shard.value_or(Shard{});
    return x.index == y.index && x.count == y.count;
  };
  const std::string head = sweep_file_head(report.settings, total, shard);
  // This shard's runs, in run order: me.index, me.index + N, ...
  const std::size_t mine = me.index < total ? (total - me.index + me.count - 1) / me.count : 0;

  // Every row goes through here, in run order: the table (the journal, or the spool of an
  // output that has none), the summary's running reductions, the rows kept for callers.
  std::optional<SweepSummarizer> summary;
  if (request.summary) summary.emplace(report.settings, *request.summary, request.keep_best);
  std::function<void(std::string_view)> write_line;
  auto take = [&](const SweepRow& r) {
    if (summary) summary->add(r);
    if (request.keep_rows) report.rows.push_back(r);
    ++report.runs;
    if (!r.ok()) ++report.failed;
  };

  // Bounds before work: the table is on disk (the journal, then its copy at the end; or
  // the spool of stdout in the temporary folder), so the grid's size is bounded by the
  // free space there, checked with rows of the longest numbers this layout writes.
  {
    SweepRow widest;
    widest.point = {total, InverseKind::smooth, 0.0, 0.12345678901234567, 0.12345678901234567,
                    1000000, 1000000, 0.12345678901234567, 1000000, 1000000};
    for (double* x : {&widest.metrics.max_error_deg, &widest.metrics.rms_error_deg, &widest.metrics.max_tracking_deg,
                      &widest.metrics.peak_rate_deg_s, &widest.metrics.peak_torque_Nm, &widest.metrics.saturation_fraction})
      *x = 0.12345678901234567;
    widest.metrics.window_samples = 100000000;
    if (layout.adaptive) {
      AdaptiveStats a;
      a.rls_updates = a.offered = a.accepted = a.held_warmup = a.held_covariance = a.held_invalid = a.held_change =
          a.covariance_resets = 100000000;
      a.final_estimate = {0.12345678901234567, 0.12345678901234567, 0.12345678901234567};
      if (layout.pi_terms > 0)
        a.final_pi = PiParams{layout.pi_thresholds, std::vector<double>(layout.pi_terms, 0.12345678901234567),
                              0.12345678901234567, 0.12345678901234567};
      widest.adaptive = a;
    }
    if (layout.plant == PlantKind::cable) widest.metrics.solver = CvodeStats{100000000, 100000000, 100000000, 100000000,
                                                                            100000000, 100000000, 100000000};
    const double row_bytes = static_cast<double>(format_sweep_row(widest, layout).size());
    const std::string journal_at = beside(request.output, ".partial");
    const std::string folder = journal_at.empty()
                                   ? std::filesystem::temp_directory_path().string()
                                   : std::filesystem::absolute(request.output).parent_path().string();
    const double copies = journal_at.empty() ? 1.0 : 2.0;
    const double need = (static_cast<double>(head.size()) + static_cast<double>(mine) * row_bytes) * copies;
    struct statvfs fs {};
    if (::statvfs(folder.c_str(), &fs) == 0) {
      const double free_bytes = static_cast<double>(fs.f_bavail) * static_cast<double>(fs.f_frsize);
      if (need > free_bytes)
        throw OutputError(std::string(journal_at.empty() ? "-o " + quote_for_message(request.output, 200) + ": the table spooled in "
                                                         : "-o " + quote_for_message(request.output, 200) + ": the table in ") +
                          quote_for_message(folder, 200) + " needs about " + bytes_for_message(need) + " (" +
                          std::to_string(mine) + " rows of up to " + message_number(row_bytes) + " B" +
                          (journal_at.empty() ? "" : ", the journal and its copy at the end") + "), and " +
                          bytes_for_message(free_bytes) + " are free there: a smaller grid (--zeta, --omega" +
                          (layout.adaptive ? ", --forgetting" : "") + ") or --shard I/N");
    }
  }

  // Rows already done: `in_order` of them (this shard's first runs, in run order, in the
  // journal as the table has them) and `held` ones out of order (a journal of a version
  // that wrote rows in completion order), each written again in its place.
  std::size_t in_order = 0;
  std::map<std::size_t, SweepRow> held;
  // A journal goes beside a file; stdout, devices and FIFOs get none (and cannot resume).
  const std::string journal_path = beside(request.output, ".partial");
  Journal* journal = nullptr;
  if (journal_path.empty()) {
    if (request.resume) throw FieldError(Problem{"resume", "", "needs an output file, not stdout or a device"});
    out.check();
    // The table goes to an unnamed temporary file and from there to the output at commit.
    std::FILE* spool = std::tmpfile();
    const int fd = spool != nullptr ? ::dup(::fileno(spool)) : -1;
    if (spool != nullptr) std::fclose(spool);
    if (fd < 0) throw OutputError(request.output + ": cannot make a temporary file for the table: " + std::strerror(errno));
    out.set_from_fd(request.output, fd, true);
    write_line = [fd, path = request.output](std::string_view text) {
      while (!text.empty()) {
        const ssize_t n = ::write(fd, text.data(), text.size());
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) throw OutputError(path + ": cannot write the table's temporary file: " + std::strerror(errno));
        text.remove_prefix(static_cast<std::size_t>(n));
      }
    };
    write_line(head);
  } else {
    journal = &out.journal(journal_path, "the journal (-o + .partial)", kSweepTableMarker);
    out.check();  // the journal with the outputs and inputs, before any run
    write_line = [journal](std::string_view text) { journal->append(text); };
    std::error_code ec;
    const bool have_journal = journal->exists();
    const bool have_output = std::filesystem::exists(request.output, ec);
    // A table or journal to continue from: read twice, rows never all held. First whether
    // its rows are this shard's first runs in order, then the rows themselves.
    auto adopt = [&](const std::string& path, const std::string& what, bool allow_torn, bool carry) -> SweepFile {
      std::size_t expected = me.index;
      bool ordered = true;
      std::optional<std::size_t> foreign;
      SweepFile f = read_sweep_file(path, allow_torn, [&](SweepRow&& r) {
        if (!me.holds(r.point.run) && !foreign) foreign = r.point.run;
        if (ordered && r.point.run == expected) expected += me.count;
        else ordered = false;
      });
      if (!f.header) return f;
      // A journal of the same sweep whose settings still held the unused load: its rows
      // are this sweep's, written again under this head (held, as out of order).
      if (f.hash != report.hash && same_sweep_but_unused_load(f.settings, report.settings)) ordered = false;
      else if (f.hash != report.hash)
        throw UsageError(what + " is of a different sweep (settings hash " + f.hash + ", this sweep " + report.hash +
                         "): remove it or run without resuming");
      if (!same_shard(f.shard))
        throw UsageError(what + " is shard " + f.shard.value_or(Shard{}).to_string() + ", this run is shard " +
                         me.to_string());
      if (foreign)
        throw DataError(what + ": run " + std::to_string(*foreign) + " is not in shard " + me.to_string());
      (void)read_sweep_file(path, allow_torn, [&](SweepRow&& r) {
        if (ordered) {
          if (carry) journal->append(format_sweep_row(r, layout));
          take(r);
          ++in_order;
        } else {
          held.emplace(r.point.run, std::move(r));  // a duplicate (same settings: same row) counts once
        }
      });
      report.resumed = ordered ? in_order : held.size();
      return f;
    };
    if (request.resume && have_journal) {
      SweepFile f;
      try {
        f = adopt(journal_path, journal_path, true, false);
      } catch (const DataError& e) {
        throw DataError(std::string(e.what()) + "; this journal cannot be resumed: delete " + journal_path +
                        " to start the sweep over");
      }
      if (f.header && f.torn_tail) report.torn_dropped = 1;
      if (!f.header || in_order == 0) journal->start(head);  // killed in its head, or rows to write again in order
      else journal->resume_at(f.complete_bytes);
    } else {
      journal->start(head);
      // Rows of a finished table being resumed: carried into the new journal.
      if (request.resume && have_output) (void)adopt(request.output, request.output, false, true);
    }
    out.set_from_fd(request.output, journal->fd());
  }

  // The held rows go in their place among the new ones.
  auto flush_held_before = [&](std::size_t run) {
    while (!held.empty() && held.begin()->first < run) {
      write_line(format_sweep_row(held.begin()->second, layout));
      take(held.begin()->second);
      held.erase(held.begin());
    }
  };
  std::size_t finished = report.resumed;
  const auto start = std::chrono::steady_clock::now();
  const int threads = request.threads == 0 ? tbb::task_arena::automatic : static_cast<int>(request.threads);
  tbb::task_arena arena(threads);
  report.threads = static_cast<unsigned>(arena.max_concurrency());
  if (request.progress) request.progress(finished, mine);
  // A pipeline: the runs in order, evaluated in parallel, written in order. At most
  // `window` rows are in flight or finished and waiting for an earlier one: the reorder
  // window, bounded whatever the grid's size (docs/sweep.md).
  const std::size_t window = 8 * static_cast<std::size_t>(std::max(1u, report.threads));
  std::size_t next = me.index + in_order * me.count;
  struct Finished {
    SweepRow row;
    std::string line;
  };
  // Nothing is thrown through the pipeline: TBB does not destroy the rows waiting between
  // its filters when a filter throws (LeakSanitizer found them). A stop (Ctrl-C,
  // cancel.hpp) or an error is noted instead; no run starts after it, the rows after it
  // are not written, and it is thrown once the pipeline has drained. A stop is looked at
  // after each row is written, so the journal keeps exactly the rows before it, however
  // the threads ran (on a loaded machine every run in flight may finish first).
  std::atomic<bool> stopped{false};
  std::exception_ptr failure;  // the first error of a run or of writing (serial filters only)
  std::mutex failure_mutex;
  auto fail_with = [&](std::exception_ptr e) {
    const std::lock_guard<std::mutex> lock(failure_mutex);
    if (!failure) failure = std::move(e);
    stopped = true;
  };
  arena.execute([&] {
    tbb::parallel_pipeline(
        window,
        tbb::make_filter<void, SweepPoint>(tbb::filter_mode::serial_in_order,
                                           [&](tbb::flow_control& fc) {
                                             while (next < total && held.count(next) != 0) next += me.count;
                                             if (next >= total || stopped || cancel_requested()) {
                                               fc.stop();
                                               return SweepPoint{};
                                             }
                                             const SweepPoint p = grid.point(next);
                                             next += me.count;
                                             return p;
                                           }) &
            tbb::make_filter<SweepPoint, std::shared_ptr<Finished>>(
                tbb::filter_mode::parallel,
                [&](const SweepPoint& p) {
                  auto f = std::make_shared<Finished>();
                  if (stopped) return f;  // not run: dropped below
                  try {
                    f->row = run_point(settings, p);
                    f->line = format_sweep_row(f->row, layout);
                  } catch (const Cancelled&) {
                    stopped = true;
                  } catch (...) {
                    fail_with(std::current_exception());
                  }
                  return f;
                }) &
            tbb::make_filter<std::shared_ptr<Finished>, void>(tbb::filter_mode::serial_in_order,
                                                              [&](const std::shared_ptr<Finished>& f) {
                                                                if (stopped) return;  // nothing after a stop
                                                                try {
                                                                  flush_held_before(f->row.point.run);
                                                                  write_line(f->line);
                                                                  take(f->row);
                                                                  ++report.ran;
                                                                  ++finished;
                                                                  if (request.progress) request.progress(finished, mine);
                                                                } catch (...) {
                                                                  fail_with(std::current_exception());
                                                                }
                                                                if (cancel_requested()) stopped = true;
                                                              }));
  });
  if (failure) std::rethrow_exception(failure);
  if (stopped) throw Cancelled();
  flush_held_before(total);
  report.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (summary) {
    report.summary = summary->summary();
    if (request.keep_best > 0) report.kept_rows = summary->kept_rows();
  }
  return report;  // the caller's commit copies the table into place and removes the journal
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

namespace {

/// An unnamed file for a table being made: in `output`'s folder where it can be (the
/// space is the output's), else in the temporary folder (stdout, devices).
int unnamed_spool(const std::string& output) {
  std::error_code ec;
  const std::string folder =
      output == "-" ? std::string() : std::filesystem::absolute(output, ec).parent_path().string();
  int fd = folder.empty() ? -1 : ::open(folder.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
  if (fd < 0) {
    std::FILE* spool = std::tmpfile();
    fd = spool != nullptr ? ::dup(::fileno(spool)) : -1;
    if (spool != nullptr) std::fclose(spool);
  }
  if (fd < 0) throw OutputError(output + ": cannot make a temporary file for the table: " + std::strerror(errno));
  return fd;
}

void write_whole(int fd, std::string_view text, const std::string& path) {
  while (!text.empty()) {
    const ssize_t n = ::write(fd, text.data(), text.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw OutputError(path + ": cannot write the table's temporary file: " + std::strerror(errno));
    text.remove_prefix(static_cast<std::size_t>(n));
  }
}

}  // namespace

MergeReport merge_sweep_files(const std::vector<std::string>& paths, const std::string& output, OutputSet& out,
                              const std::optional<SweepObjective>& summary, double max_memory_bytes) {
  if (paths.empty()) throw UsageError("merge: no shard files given");
  // The second pass reads every shard side by side: one open file each, the output's
  // and the program's own besides (a 1000-task Slurm array is at the usual soft limit).
  (void)require_open_files(paths.size() + 32, "merge: " + std::to_string(paths.size()) + " shards read side by side");
  // First pass: every shard's head and rows checked, one file at a time, no row held.
  // Shard I holds runs I, I + N, ... (Shard::holds), in run order as sweep writes them.
  MergeReport report;
  std::string first_path;
  std::size_t count = 1, runs = 0;
  std::map<std::size_t, std::string> shard_file;  // shard index -> file
  std::size_t missing = 0;
  std::vector<std::size_t> few_missing;  // the first few of each shard, for the message
  auto note_missing = [&](std::size_t from, std::size_t below, std::size_t step, std::size_t& shown) {
    for (std::size_t run = from; run < below; run += step, ++missing)
      if (shown < 5) few_missing.push_back(run), ++shown;
  };
  for (const std::string& path : paths) {
    SweepTableReader reader(path, false);
    const SweepFile& f = reader.head();
    const Shard s = f.shard.value_or(Shard{});
    if (first_path.empty()) {
      first_path = f.path;
      report.settings = f.settings;
      report.hash = f.hash;
      count = s.count;
      runs = f.runs;
      // Bounds before work: a reader's buffer a shard, and with many plants the
      // summary's every row (a point's objective needs its row on every plant).
      const bool held = summary && f.layout.plants;
      const double bytes = static_cast<double>(paths.size()) * 70e3 + (held ? static_cast<double>(runs) * 1200.0 : 0.0);
      require_memory({bytes,
                      message_number(static_cast<double>(paths.size())) + " shards x 70 kB" +
                          (held ? " + " + message_number(static_cast<double>(runs)) +
                                      " rows x 1200 B (the summary over plants holds every row)"
                                : std::string()),
                      {}},
                     max_memory_bytes);
    } else if (f.hash != report.hash) {
      throw DataError(f.path + ": a shard of a different sweep (settings hash " + f.hash + ", " + first_path +
                      " has " + report.hash + ")");
    }
    if (s.count != count)
      throw DataError(f.path + ": shard " + s.to_string() + " of " + std::to_string(s.count) + " shards, " +
                      first_path + " is one of " + std::to_string(count));
    if (auto [it, fresh] = shard_file.emplace(s.index, f.path); !fresh)
      throw DataError(f.path + " and " + it->second + " are both shard " + s.to_string());
    std::size_t expected = s.index;  // the next run this shard holds
    std::size_t shown = 0;
    SweepRow row;
    while (reader.next(row)) {
      const std::size_t run = row.point.run;
      if (!s.holds(run))
        throw DataError(f.path + ": run " + std::to_string(run) + " does not belong to shard " + s.to_string());
      if (run < expected)
        throw DataError(run + s.count == expected
                            ? "run " + std::to_string(run) + " is in " + f.path + " twice (duplicate grid point)"
                            : f.path + ": run " + std::to_string(run) + " after run " +
                                  std::to_string(expected - s.count) +
                                  ": the rows are not in run order (sweep writes them so; an edited table?)");
      note_missing(expected, run, s.count, shown);
      expected = run + s.count;
    }
    note_missing(expected, runs, s.count, shown);
  }
  std::string absent;
  for (std::size_t i = 0; i < count; ++i)
    if (shard_file.count(i) == 0) {
      absent += (absent.empty() ? "" : ", ") + Shard{i, count}.to_string();
      std::size_t shown = 0;
      note_missing(i, runs, count, shown);
    }
  if (missing > 0) {
    std::sort(few_missing.begin(), few_missing.end());
    const std::size_t shown = std::min<std::size_t>(5, few_missing.size());
    std::string msg = "merge: " + std::to_string(missing) + " of " + std::to_string(runs) + " runs are missing (runs";
    for (std::size_t k = 0; k < shown; ++k) msg += " " + std::to_string(few_missing[k]);
    msg += missing > shown ? " ...)" : ")";
    msg += absent.empty() ? ": a shard file is incomplete" : "; shards not given: " + absent;
    throw DataError(msg);
  }

  // Second pass: the shards side by side, run r from shard r mod N, each row to the table
  // and the summary as it is read: the table is on disk, the rows never held.
  std::vector<std::unique_ptr<SweepTableReader>> readers;
  for (const auto& [index, path] : shard_file) {
    readers.push_back(std::make_unique<SweepTableReader>(path, false));
    (void)readers.back()->head();
  }
  const TableLayout layout = TableLayout::of(report.settings);
  std::optional<SweepSummarizer> summarizer;
  if (summary) summarizer.emplace(report.settings, *summary);
  int fd = -1;
  if (!output.empty()) {
    fd = unnamed_spool(output);
    out.set_from_fd(output, fd, true);
  }
  std::string text = sweep_file_head(report.settings, runs, std::nullopt);
  SweepRow row;
  for (std::size_t run = 0; run < runs; ++run) {
    SweepTableReader& reader = *readers[run % count];
    if (!reader.next(row) || row.point.run != run)
      throw DataError(reader.file().path + ": changed while being merged (run " + std::to_string(run) + ")");
    if (fd >= 0) {
      text += format_sweep_row(row, layout);
      if (text.size() >= (std::size_t{1} << 16)) write_whole(fd, text, output), text.clear();
    }
    if (summarizer) summarizer->add(row);
  }
  if (fd >= 0) write_whole(fd, text, output);
  report.runs = runs;
  report.shards = paths.size();
  if (summarizer) report.summary = summarizer->summary();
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
    if (a.final_pi) {
      // The inverse is the PI: m, c_r, c_l were never estimated (as evaluate's stats say it).
      j["adaptive"].erase("final_estimate_deg");
      j["adaptive"]["final_pi"] = {{"thresholds", a.final_pi->thresholds}, {"weights", a.final_pi->weights},
                                   {"linear_gain", a.final_pi->linear_gain}, {"offset", a.final_pi->offset}};
    }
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

nlohmann::json summary_row_json(const SweepRow& r, const TableLayout& layout) {
  nlohmann::json j = to_json(r);
  if (j.contains("metrics")) label_metric_units(j["metrics"], layout.input_unit, layout.output_unit);
  if (layout.output_unit != "deg" && j.contains("zhou_k_s_per_deg")) {
    j["zhou_k_s_per_output_unit"] = j["zhou_k_s_per_deg"];
    j.erase("zhou_k_s_per_deg");
  }
  return j;
}

std::string summary_metric(const SweepObjective& objective, const TableLayout& layout) {
  return std::string(objective.rms ? "rms_error" : "max_error") + (layout.output_unit == "deg" ? "_deg" : "");
}

nlohmann::json summary_frame(const nlohmann::json& settings, const SweepObjective& objective) {
  const TableLayout layout = TableLayout::of(settings);
  const std::string& iu = layout.input_unit;
  const bool many = layout.plants;
  auto limit = [](const std::optional<double>& x) { return x ? nlohmann::json(*x) : nlohmann::json(nullptr); };
  nlohmann::json objective_json = {{"metric", summary_metric(objective, layout)},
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
      {"best", nullptr},
      {"baselines", nlohmann::json::array()}};
  if (many) {
    doc["provenance"]["plant_params_hashes"] = nlohmann::json::array();
    for (const nlohmann::json& p : settings.at("plants")) doc["provenance"]["plant_params_hashes"].push_back(p.at("params_hash"));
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
  return doc;
}

nlohmann::json summarize_sweep(const nlohmann::json& settings, const std::vector<SweepRow>& rows,
                               const SweepObjective& objective) {
  objective.validate();
  const TableLayout layout = TableLayout::of(settings);
  const std::string& iu = layout.input_unit;
  const std::string& ou = layout.output_unit;
  const std::string metric = summary_metric(objective, layout);
  auto row_json = [&](const SweepRow& r) { return summary_row_json(r, layout); };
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
  nlohmann::json doc = summary_frame(settings, objective);
  doc["counts"] = {{"runs", rows.size()}, {"ok", ok}, {"failed", rows.size() - ok}, {"failures", failures},
                   {"feasible_grid_points", feasible}};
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
