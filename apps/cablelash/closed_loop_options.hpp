#pragma once
// The options `evaluate` and `sweep` share: the identified backlash, the scenario, the
// desired output, the plant and its window; turned into an EvaluationSetup here.
#include <algorithm>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cablelash/core/budget.hpp"
#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/core/trajectory.hpp"
#include "cablelash/eval/cable_plant_check.hpp"
#include "cablelash/eval/evaluation.hpp"
#include "cablelash/eval/sweep.hpp"
#include "cablelash/io/csv_input.hpp"
#include "cablelash/io/csv_reader.hpp"
#include "cablelash/io/output_set.hpp"
#include "cablelash/io/params_io.hpp"
#include "cablelash/io/provenance_json.hpp"
#include "cablelash/plant/scenario.hpp"
#include "cli_common.hpp"

namespace cablelash::cli {

struct ClosedLoopArgs {
  std::string params_file;
  std::string scenario;  // "" = the default scenario, said on stderr where its motor is used
  std::string servo;     // "" = none; "ideal" or "bandwidth=HZ[,zeta=Z,rate=R,accel=A]"
  std::vector<std::string> overrides;
  std::string trajectory;
  std::string desired_file;
  std::string time_col = "t";
  std::string value_col = "u_d";
  std::optional<double> duration_s;
  double rate_hz = 1000.0;
  double settle_s = 10.0;
  std::string plant = "backlash";
  std::string load = "cable";
  std::optional<double> load_inertia, coulomb_torque;
  std::string integrator = "exponential";
  int switch_steps = 32;
  std::string actuator_file;
  double max_memory_bytes = 0.0;  //!< [bytes] --max-memory; 0: half the physical memory
  bool allow_mismatch = false;    //!< --allow-mismatch: the cable plant runs under params it does not match
};

/// What a command holds while it runs, to refuse (--max-memory) before the work: the
/// samples of each run held at once, and what it keeps besides (a sweep's rows).
struct ClosedLoopFootprint {
  double bytes_per_sample = 700.0;  //!< [B] per sample of one run (see kEvaluateBytesPerSample)
  double runs_at_once = 1.0;        //!< [-] runs in memory together (a sweep's threads)
  double other_bytes = 0.0;         //!< [B]
  std::string other_what;           //!< how other_bytes was counted ("2.5e+07 rows x 600 B")
};

/// One evaluate run per sample: the desired t, u_d (2 doubles), the inverse's v, u_s,
/// filtered u_s, direction (4), the plant's motor, output, rate, torque, saturation (5),
/// the report's 8 columns and the command in rad (9): 20 doubles = 160 B; the CSV text,
/// 8 numbers of up to 24 characters = 192 B; with vectors' growth and the adaptive loop's
/// per-sample records, 700 B covers it.
inline constexpr double kEvaluateBytesPerSample = 700.0;

/// The library fields these options set, for run_with_flags: a bad value names its flag.
inline const FlagNames kClosedLoopFlags{{"inverse", "--inverse"}, {"k", "--k"},           {"zeta", "--zeta"},
                                        {"omega", "--omega"},     {"dead_band", "--dead-band"},
                                        {"duration", "--duration"}, {"duration_s", "--duration"},
                                        {"rate", "--rate"},       {"rate_hz", "--rate"},      {"settle_s", "--settle"},
                                        {"resume", "--resume"},   {"max_evaluations", "--refine-evals"},
                                        {"max_saturation_fraction", "--max-saturation-fraction"},
                                        {"max_rate_deg_s", "--max-rate"}, {"max_torque_Nm", "--max-torque"},
                                        {"actuator_model", "--actuator"}, {"overrides", "--set"},
                                        {"max_memory_bytes", "--max-memory"}, {"servo", "--servo"}};

inline constexpr const char* kDefaultScenario = "laprotek";

/// --plant's help: evaluate takes one plant, sweep a list of params: plants.
inline constexpr const char* kPlantHelp =
    "backlash: the actuator + the params' own model (a backlash B, or the PI of a PI file), fast | cable: the "
    "scenario's cable (CVODE) | params:FILE: the actuator + the model of another params file (backlash, PI or rate "
    "PI, the same units as --params)";
inline constexpr const char* kSweepPlantHelp =
    "backlash: the actuator + the params' own model (a backlash B, or the PI of a PI file), fast | cable: the "
    "scenario's cable (CVODE) | params:A.json[,params:B.json,...]: every run on the actuator + each file's model "
    "(backlash, PI or rate PI, the same units as --params), chosen by --objective-over-plants";

inline void add_closed_loop_options(CLI::App* cmd, ClosedLoopArgs& a, const std::string& default_plant,
                                    const char* plant_help = kPlantHelp) {
  a.plant = default_plant;
  cmd->add_option("--params", a.params_file, "identified params JSON (from identify: a backlash, a PI or a rate PI): the "
                                             "inverse's model and the model plant's, in its own units")->required();
  cmd->add_option("--scenario", a.scenario, "bundled scenario name or scenario JSON: the actuator (and the cable "
                                            "for --plant cable); default laprotek (said on stderr)");
  cmd->add_option("--servo", a.servo, "backlash plant: a position servo in the params' input unit in place of the "
                                      "scenario's motor: ideal | bandwidth=HZ[,zeta=Z,rate=R,accel=A]");
  cmd->add_option("--set", a.overrides, "override a scenario key, e.g. --set plant.tau_max=0.4");
  auto* traj = cmd->add_option("--trajectory", a.trajectory, "desired output as a trajectory spec [the params' output unit]");
  auto* file = cmd->add_option("--desired", a.desired_file, "CSV with the desired output");
  traj->excludes(file);
  file->excludes(traj);
  cmd->add_option("--time-col", a.time_col, "time column of --desired [s]")->capture_default_str();
  cmd->add_option("--value-col", a.value_col, "desired-output column of --desired [the params' output unit]")->capture_default_str();
  cmd->add_option("--duration", a.duration_s, "--trajectory: run length [s] (default: the scenario's)")
      ->check(positive());
  cmd->add_option("--rate", a.rate_hz, "--trajectory: command sample rate [Hz]")->check(positive())
      ->capture_default_str();
  cmd->add_option("--settle", a.settle_s, "metrics count from this time on [s]")->check(non_negative())
      ->capture_default_str();
  cmd->add_option("--plant", a.plant, plant_help)->capture_default_str();
  cmd->add_option("--load", a.load, "backlash plant: what the cable puts on the motor: cable (inertia and "
                                    "friction torque estimated from the scenario's cable) | none")
      ->check(CLI::IsMember({"cable", "none"}))->capture_default_str();
  cmd->add_option("--load-inertia", a.load_inertia, "backlash plant: equivalent load inertia [kg m^2] "
                                                    "(overrides --load's)")->check(non_negative());
  cmd->add_option("--coulomb-torque", a.coulomb_torque, "backlash plant: cable friction torque while sliding "
                                                        "[N m] (overrides --load's)")->check(non_negative());
  cmd->add_option("--integrator", a.integrator, "backlash plant: exponential (exact between switches) | rk4")
      ->check(CLI::IsMember({"exponential", "rk4"}))->capture_default_str();
  cmd->add_option("--switch-steps", a.switch_steps, "backlash plant: RK4 steps over a sub-step with a switch "
                                                    "(rk4: over every sub-step)")
      ->check(CLI::Range(1, 100000))->capture_default_str();
  add_max_memory_option(*cmd, a.max_memory_bytes);
  cmd->add_flag("--allow-mismatch", a.allow_mismatch, "cable plant: run even where the scenario's cable is not the "
                                                      "backlash of --params (m off by > 10 %, width by > 25 %); "
                                                      "the mismatch is recorded");
  cmd->add_option("--actuator", a.actuator_file, "backlash plant: an identified actuator (actuator.json from "
                                                 "identify-actuator) in place of the scenario's motor and load");
}

/// The files of --plant params:A.json[,params:B.json,...]; none for backlash or cable.
/// UsageError naming --plant for anything else.
inline std::vector<std::string> plant_files(const std::string& plant) {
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

/// The plant as the messages and records say it: "backlash", "cable", "backlash (the
/// params' own pi)" or "params:FILE (pi)".
inline std::string plant_description(const EvaluationSetup& s) {
  if (s.plant_model) return "params:" + s.plant_model->file + " (" + model_kind(s.plant_model->params) + ")";
  if (s.inverse_rate_pi && s.plant == PlantKind::backlash) return "backlash (the params' own pi:rate)";
  if (s.inverse_pi && s.plant == PlantKind::backlash) return "backlash (the params' own pi)";
  return to_string(s.plant);
}

/// The setup and how its desired output was made (for the records).
struct ClosedLoopInputs {
  EvaluationSetup setup;
  nlohmann::json desired_source;
  ModelFile params;                     //!< --params
  std::vector<PlantModel> plant_models; //!< --plant params:FILE,... in order (evaluate: setup.plant_model too)
  std::vector<std::string> notes;  //!< defaults used, one line each for stderr
  std::string actuator;            //!< what drives the plant, for the records
  nlohmann::json cable_check;      //!< --plant cable: its check against the params (null: none)
};

/// Refuses (exit 65) a cable plant whose own backlash (closed form from the scenario) is not
/// the params' (CablePlantCheck), unless --allow-mismatch, which notes it; params in other
/// units than the cable's degrees are refused either way. `flag`: "--plant cable" or
/// "--confirm-plant cable". The check's record, for the metrics or the summary.
/// `u_d`: the run's desired output, whose amplitude (over the params' slope) is where a PI's
/// loop width is taken (empty: half the cable's width, only where the units refuse anyway).
inline nlohmann::json require_cable_plant_match(const ModelFile& params, const Scenario& scenario,
                                                const ClosedLoopArgs& a, const std::string& flag,
                                                std::vector<std::string>* notes, const std::vector<double>& u_d = {}) {
  double amplitude = 0.0;  // [input unit]
  if (!u_d.empty()) {
    const auto [lo, hi] = std::minmax_element(u_d.begin(), u_d.end());
    amplitude = 0.5 * (*hi - *lo) / params.model_at(1.0)->slope();  // the quasi-static slope: any period
  }
  const CablePlantCheck c = check_cable_plant(params, amplitude, scenario.plant);
  const std::string what = flag + ": scenario " + scenario.name + " is not the device of --params " +
                           a.params_file + ": " + c.describe();
  if (!c.units_match())
    throw DataError(what + "; use --plant backlash with --servo or --actuator (in the params' units)");
  if (!c.matches() && !a.allow_mismatch)
    throw DataError(what + "; --plant backlash runs the params' own B, --allow-mismatch runs anyway (recorded)");
  if (!c.matches() && notes) notes->push_back(what + " (--allow-mismatch: run anyway, recorded)");
  nlohmann::json record = to_json(c);
  record["allow_mismatch"] = a.allow_mismatch;
  return record;
}

/// The files a closed loop reads, as inputs of the command's output set.
inline void add_closed_loop_inputs(OutputSet& out, const ClosedLoopArgs& a) {
  out.add_input(a.params_file, "--params");
  out.add_input(a.scenario, "--scenario");
  out.add_input(a.desired_file, "--desired");
  out.add_input(a.actuator_file, "--actuator");
  for (const std::string& f : plant_files(a.plant)) out.add_input(f, "--plant");
}

/// Refuses (FieldError on max_memory_bytes, the flags named) a run of `samples` samples
/// that would need more than --max-memory.
inline void require_closed_loop_memory(double samples, const ClosedLoopArgs& a, const ClosedLoopFootprint& f,
                                       std::vector<std::string> fields) {
  std::string what = message_number(samples) + " samples x " + message_number(f.bytes_per_sample) + " B";
  if (f.runs_at_once > 1.0) what += " x " + message_number(f.runs_at_once) + " runs at once";
  if (f.other_bytes > 0.0) what += " + " + f.other_what;
  require_memory({samples * f.bytes_per_sample * f.runs_at_once + f.other_bytes, what, std::move(fields)},
                 a.max_memory_bytes);
}

inline ClosedLoopInputs load_closed_loop_inputs(const ClosedLoopArgs& a, const ClosedLoopFootprint& footprint = {}) {
  if (a.trajectory.empty() && a.desired_file.empty()) throw UsageError("give --trajectory SPEC or --desired FILE");
  ClosedLoopInputs in;
  EvaluationSetup& s = in.setup;
  in.params = read_model_file(a.params_file, PiVariants::rate);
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
  if (!a.desired_file.empty()) {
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
  return in;
}

}  // namespace cablelash::cli
