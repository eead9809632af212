// The closed-loop request to its EvaluationSetup: the files read, the defaults noted, the
// combinations the commands refuse refused here with their messages.
#include "cablelash/eval/closed_loop_request.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <utility>

#include "cablelash/core/budget.hpp"
#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/core/series.hpp"
#include "cablelash/core/trajectory.hpp"
#include "cablelash/eval/cable_plant_check.hpp"
#include "cablelash/eval/sweep.hpp"
#include "cablelash/io/csv_input.hpp"
#include "cablelash/io/csv_reader.hpp"
#include "cablelash/io/provenance_json.hpp"
#include "cablelash/plant/scenario.hpp"

namespace cablelash {

namespace {

CheckResult not_negative(const char* field, const std::optional<double>& x) {
  if (x && !(std::isfinite(*x) && *x >= 0.0)) return number_problem(field, *x, "must be a finite number >= 0");
  return std::nullopt;
}

}  // namespace

CheckResult ClosedLoopRequest::check() const {
  if (duration_s && !(std::isfinite(*duration_s) && *duration_s > 0.0))
    return number_problem("duration_s", *duration_s, "must be a finite number > 0");
  if (!(std::isfinite(rate_hz) && rate_hz > 0.0)) return number_problem("rate_hz", rate_hz, "must be a finite number > 0");
  if (auto p = not_negative("settle_s", settle_s)) return p;
  if (load != "cable" && load != "none") return Problem{"load", load, "must be cable or none"};
  if (auto p = not_negative("load_inertia", load_inertia)) return p;
  if (auto p = not_negative("coulomb_torque", coulomb_torque)) return p;
  if (integrator != "exponential" && integrator != "rk4")
    return Problem{"integrator", integrator, "must be exponential or rk4"};
  if (switch_steps < 1 || switch_steps > 100000)
    return Problem{"switch_steps", std::to_string(switch_steps), "must be in 1..100000"};
  return std::nullopt;
}

std::vector<std::string> plant_files(const std::string& plant) {
  if (plant == "backlash" || plant == "cable") return {};
  std::vector<std::string> files;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = plant.find(',', start);
    const std::string item = plant.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (!item.starts_with("params:") || item.size() == 7)
      throw UsageError("--plant: expected backlash, cable or params:FILE[,params:FILE,...], got \"" + plant + "\"");
    files.push_back(item.substr(7));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return files;
}

std::string plant_description(const EvaluationSetup& s) {
  if (s.plant_model) return "params:" + s.plant_model->file + " (" + model_kind(s.plant_model->params) + ")";
  // The model plant runs the params' own model, of its kind (a PI's was named "backlash").
  if (s.inverse_rate_pi && s.plant == PlantKind::backlash) return "pi:rate (the params' own model)";
  if (s.inverse_pi && s.plant == PlantKind::backlash) return "pi (the params' own model)";
  return to_string(s.plant);
}

nlohmann::json require_cable_plant_match(const ModelFile& params, const Scenario& scenario, const ClosedLoopRequest& r,
                                         const std::string& flag, std::vector<std::string>* notes,
                                         const std::vector<double>& u_d) {
  double amplitude = 0.0;  // [input unit]
  if (!u_d.empty()) {
    const auto [lo, hi] = std::minmax_element(u_d.begin(), u_d.end());
    amplitude = 0.5 * (*hi - *lo) / params.at_zero_rate()->slope();  // the quasi-static slope: any period
  }
  const CablePlantCheck c = check_cable_plant(params, amplitude, scenario.plant);
  const std::string what = flag + ": scenario " + scenario.name + " is not the device of --params " +
                           r.params_file + ": " + c.describe();
  if (!c.units_match())
    throw DataError(what + "; use --plant backlash with --servo or --actuator (in the params' units)");
  if (!c.matches() && !r.allow_mismatch)
    throw DataError(what + "; --plant backlash runs the params' own B, --allow-mismatch runs anyway (recorded)");
  if (!c.matches() && notes) notes->push_back(what + " (--allow-mismatch: run anyway, recorded)");
  nlohmann::json record = to_json(c);
  record["allow_mismatch"] = r.allow_mismatch;
  return record;
}

void require_offset_observer_alone(const ClosedLoopRequest& r, bool adaptive) {
  if (adaptive && r.offset_observer)
    throw UsageError("--offset-observer: not with the adaptive loop (--adaptive rls or --drift), which estimates the "
                     "offset itself and does not run the observer: give one of them");
}

void add_closed_loop_inputs(OutputSet& out, const ClosedLoopRequest& r) {
  if (!r.params) out.add_input(r.params_file, "--params");
  out.add_input(r.scenario, "--scenario");
  if (!r.desired_t) out.add_input(r.desired_file, "--desired");
  out.add_input(r.actuator_file, "--actuator");
  for (const std::string& f : plant_files(r.plant)) out.add_input(f, "--plant");
}

void require_closed_loop_memory(double samples, const ClosedLoopRequest& r, const ClosedLoopFootprint& f,
                                std::vector<std::string> fields) {
  std::string what = message_number(samples) + " samples x " + message_number(f.bytes_per_sample) + " B";
  if (f.runs_at_once > 1.0) what += " x " + message_number(f.runs_at_once) + " runs at once";
  if (f.other_bytes > 0.0) what += " + " + f.other_what;
  require_memory({samples * f.bytes_per_sample * f.runs_at_once + f.other_bytes, what, std::move(fields)},
                 r.max_memory_bytes);
}

namespace {

/// The desired output given as samples: two or more, one length, t strictly increasing.
void require_desired_samples(const std::vector<double>& t, const std::vector<double>& u) {
  if (t.size() != u.size())
    throw UsageError("desired: t and u_d must have one length, got " + std::to_string(t.size()) + " and " +
                     std::to_string(u.size()));
  if (t.size() < 2)
    throw DataError("desired: " + std::to_string(t.size()) + " samples; a closed loop needs at least two samples");
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i]) || !std::isfinite(u[i]))
      throw DataError("desired: sample " + std::to_string(i) + " is not finite (t " + message_number(t[i]) +
                      ", u_d " + message_number(u[i]) + ")");
    if (i > 0 && !(t[i] > t[i - 1]))
      throw DataError("desired: t is not increasing at index " + std::to_string(i) + ": " + message_number(t[i]) +
                      " after " + message_number(t[i - 1]));
  }
}

}  // namespace

ClosedLoopInputs build_closed_loop(const ClosedLoopRequest& a, const ClosedLoopFootprint& footprint) {
  const bool samples_given = a.desired_t.has_value() || a.desired_u.has_value();
  if (a.trajectory.empty() && a.desired_file.empty() && !samples_given)
    throw UsageError("give --trajectory SPEC or --desired FILE");
  if (samples_given && !a.trajectory.empty())
    throw UsageError("--trajectory and the desired samples (t, u_d) exclude each other: give one");
  if (a.desired_t.has_value() != a.desired_u.has_value()) throw UsageError("desired: give both t and u_d");
  ClosedLoopInputs in;
  EvaluationSetup& s = in.setup;
  in.params = a.params ? *a.params : read_model_file(a.params_file, PiVariants::rate);
  const std::vector<std::string> model_plants = plant_files(a.plant);
  s.plant = model_plants.empty() ? parse_plant_kind(a.plant) : PlantKind::backlash;
  const bool in_degrees = in.params.input_unit == "deg" && in.params.output_unit == "deg";
  const std::string units = in.params.input_unit + " in, " + in.params.output_unit + " out";
  if (!a.servo.empty() && !a.actuator_file.empty()) throw UsageError("--servo and --actuator exclude each other: give one");
  if (!a.servo.empty() && s.plant != PlantKind::backlash)
    throw UsageError("--servo: for --plant backlash (the cable plant has its motor)");
  // No silent default: a drive not in degrees has no rotary motor in the scenario to borrow.
  if (!in_degrees && s.plant == PlantKind::cable)  // refused with both backlashes named (exit 65)
    (void)require_cable_plant_match(in.params, load_scenario(a.scenario.empty() ? kDefaultScenario : a.scenario,
                                                             a.overrides), a, "--plant cable", nullptr);
  if (!in_degrees && a.servo.empty() && a.actuator_file.empty())
    throw UsageError("--params " + a.params_file + " is in " + units +
                     ", not the degrees of the scenario's rotary motor: give the drive in " + in.params.input_unit +
                     ": --servo bandwidth=HZ[,zeta=Z,rate=R,accel=A], --servo ideal, or --actuator actuator.json "
                     "(identify-actuator)");
  if (const BacklashParams* b = in.params.backlash()) s.backlash = *b;
  else if (const RatePiParams* r = in.params.rate_pi()) s.inverse_rate_pi = *r;
  else s.inverse_pi = *in.params.pi();
  if (!a.rate_from.empty()) {
    if (!s.inverse_rate_pi)
      throw UsageError("--rate-from " + a.rate_from + ": the rate's source of a rate-dependent PI's inverse; --params " +
                       a.params_file + " is a " + (in.params.backlash() ? "backlash" : "classical PI") +
                       " (no rate): leave it out");
    if (a.rate_from != "desired" && a.rate_from != "command")
      throw UsageError("--rate-from: expected desired or command, got \"" + a.rate_from + "\"");
    s.rate_from = parse_rate_source(a.rate_from);
  }
  s.input_unit = in.params.input_unit;
  s.output_unit = in.params.output_unit;
  for (const std::string& file : model_plants) {
    const ModelFile f = read_model_file(file, PiVariants::rate);
    // Nothing converted silently: the plant's model takes the inverse's command in its unit.
    if (f.input_unit != in.params.input_unit || f.output_unit != in.params.output_unit)
      throw DataError(file + ": units: the plant's model is in " + f.input_unit + " in, " + f.output_unit +
                      " out; --params " + a.params_file + " is in " + units + ": identify both in the same units");
    in.plant_models.push_back({f.params, file, params_hash(f)});
  }
  if (in.plant_models.size() == 1) s.plant_model = in.plant_models.front();
  s.scenario = load_scenario(a.scenario.empty() ? kDefaultScenario : a.scenario, a.overrides);
  if (!a.servo.empty()) {
    s.servo = ServoParams::parse(a.servo);
    in.actuator = "servo " + s.servo->describe() + " [" + in.params.input_unit + "]";
  } else if (!a.actuator_file.empty()) {
    in.actuator = "identified actuator " + a.actuator_file;
  } else {
    in.actuator = "scenario " + s.scenario.name + "'s motor";
    if (a.scenario.empty())
      in.notes.push_back("the actuator is the default scenario " + std::string(kDefaultScenario) +
                         "'s motor (--scenario, --servo or --actuator to choose)");
  }
  s.settle_s = a.settle_s;
  if (a.offset_observer) s.offset_observer = OffsetObserver::parse(*a.offset_observer);
  s.integrator.exponential = a.integrator == "exponential";
  s.integrator.switch_steps = a.switch_steps;
  if (a.load == "cable") s.load = cable_load_estimate(s.scenario.plant);
  if (!a.actuator_file.empty()) {
    if (s.plant != PlantKind::backlash) throw UsageError("--actuator: for --plant backlash (the cable plant has its motor)");
    s.actuator_model = read_actuator_file(a.actuator_file);
  }
  if (a.load_inertia) s.load.inertia = *a.load_inertia;
  if (a.coulomb_torque) s.load.coulomb_torque = *a.coulomb_torque;
  // The load's friction reverses across the band (a Jenkins element): no band, no spring.
  if (s.plant == PlantKind::backlash && !s.servo && a.actuator_file.empty() && s.load.coulomb_torque > 0.0 &&
      in.params.backlash() != nullptr && !(s.backlash.c_r > s.backlash.c_l))
    throw UsageError("--params " + quote_for_message(a.params_file, 200) + ": a backlash of zero width (c_r = c_l = " +
                     message_number(s.backlash.c_r) + " " + in.params.input_unit +
                     ") leaves the backlash plant's cable load no band to reverse its Coulomb torque " +
                     message_number(s.load.coulomb_torque) + " N m across (" +
                     (a.coulomb_torque ? std::string("--coulomb-torque") : "--load " + a.load) +
                     "): give --load none or --coulomb-torque 0 (the inertia only)");
  if (samples_given) {
    if (a.duration_s) throw UsageError("--duration is for --trajectory; desired samples run to their end");
    require_desired_samples(*a.desired_t, *a.desired_u);
    require_closed_loop_memory(static_cast<double>(a.desired_t->size()), a, footprint, {});
    s.t = *a.desired_t;
    s.u_d = *a.desired_u;
    in.desired_source = {{"samples", a.desired_file.empty() ? std::string("arrays") : a.desired_file},
                         {"rows", s.t.size()}, {"samples_hash", samples_hash({s.t, s.u_d})},
                         {"unit", in.params.output_unit}};
  } else if (!a.desired_file.empty()) {
    if (a.duration_s) throw UsageError("--duration is for --trajectory; --desired runs to the file's end");
    // CsvInput: "-" (stdin), FIFOs and /dev/stdin read once, as the README says.
    const CsvTable table =
        CsvInput(a.desired_file).read({ColumnSelector::parse(a.time_col), ColumnSelector::parse(a.value_col)});
    require_rows(table, 2, "a closed loop needs at least two samples");
    require_closed_loop_memory(static_cast<double>(table.rows()), a, footprint, {});
    require_increasing(table, 0);
    s.t = table.columns[0];
    s.u_d = table.columns[1];
    in.desired_source = {{"file", std::filesystem::path(a.desired_file).filename().string()},
                         {"time_column", table.names[0]}, {"value_column", table.names[1]},
                         {"unit", in.params.output_unit}};
  } else {
    const double duration = a.duration_s.value_or(s.scenario.duration_s);
    require_closed_loop_memory(sample_count(duration, a.rate_hz), a, footprint, {"duration", "rate"});
    const SampledTrajectory d = sample_trajectory(parse_trajectory(a.trajectory), a.rate_hz, duration);
    s.t = d.t;
    s.u_d = d.value;
    in.desired_source = {{"trajectory", a.trajectory}, {"rate_hz", a.rate_hz}, {"duration_s", duration},
                         {"unit", in.params.output_unit}};
  }
  if (!(s.settle_s < s.t.back()))
    throw UsageError("--settle: must be below the run's end " + message_number(s.t.back()) + " s, got " +
                     message_number(s.settle_s));
  if (s.plant == PlantKind::cable)  // a PI's loop width at this run's amplitude
    in.cable_check = require_cable_plant_match(in.params, s.scenario, a, "--plant cable", &in.notes, s.u_d);
  // Every model's bounds against these samples, before any run: a rate PI's period and
  // window (the inverse's and each plant model's), the servo's steps over the time gaps.
  if (s.inverse_rate_pi) (void)rate_period_over(*s.inverse_rate_pi, s.t, "desired output");
  for (const PlantModel& pm : in.plant_models)
    if (const auto* r = std::get_if<RatePiParams>(&pm.params)) (void)rate_period_over(*r, s.t, "desired output: " + pm.file);
  if (s.servo) require_servo_work(*s.servo, s.t);
  return in;
}

}  // namespace cablelash
