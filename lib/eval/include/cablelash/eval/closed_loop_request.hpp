#pragma once
// The request `evaluate` and `sweep` (and the Python module) share: the identified model
// (--params), the scenario, the desired output, the plant and its actuator, turned into an
// EvaluationSetup by build_closed_loop. Plain values: apps/ maps the command's flags onto
// it (CLI11 there only), Python its keywords. Messages name the command's flags
// ("--servo", "--plant"), which are the Python keywords too.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cablelash/core/problem.hpp"
#include "cablelash/eval/evaluation.hpp"
#include "cablelash/io/output_set.hpp"
#include "cablelash/io/params_io.hpp"

namespace cablelash {

struct ClosedLoopRequest {
  std::string params_file;  //!< --params: the inverse's model and the model plant's, in its own units
  /// --params given as a document (Python: an IdentifyResult) in place of reading params_file;
  /// params_file then only names it in the records and messages.
  std::optional<ModelFile> params;
  std::string scenario;  //!< "" = the default scenario, said in the notes where its motor is used
  std::string servo;     //!< "" = none; "ideal" or "bandwidth=HZ[,zeta=Z,rate=R,accel=A]"
  std::vector<std::string> overrides;  //!< --set KEY=VALUE on the scenario
  std::string trajectory;              //!< desired output spec [the params' output unit]
  std::string desired_file;            //!< CSV with the desired output
  /// The desired output as samples (Python arrays) in place of trajectory / desired_file:
  /// t [s] strictly increasing, u_d [the params' output unit]; desired_file names them.
  std::optional<std::vector<double>> desired_t, desired_u;
  std::string time_col = "t";           //!< time column of desired_file [s]
  std::string value_col = "u_d";        //!< desired-output column of desired_file
  std::optional<double> duration_s;     //!< [s] trajectory: run length (default: the scenario's)
  double rate_hz = 1000.0;              //!< [Hz] trajectory: command sample rate, > 0
  double settle_s = 10.0;               //!< [s] metrics count from this time on, >= 0
  /// --rate-from: a rate PI's inverse takes its rate from the "desired" output or its own
  /// "command"; "" = the default (kDefaultRateSource). Refused for a model without a rate.
  std::string rate_from;
  std::string plant = "backlash";       //!< backlash | cable | params:A.json[,params:B.json,...]
  std::string load = "cable";           //!< backlash plant: cable | none
  std::optional<double> load_inertia;   //!< [kg m^2] overrides load's, >= 0
  std::optional<double> coulomb_torque; //!< [N m] overrides load's, >= 0
  std::string integrator = "exponential";  //!< backlash plant: exponential | rk4
  int switch_steps = 32;                //!< [-] RK4 steps over a sub-step with a switch, 1..100000
  std::string actuator_file;            //!< identified actuator (identify-actuator) in place of the motor
  double max_memory_bytes = 0.0;        //!< [bytes] --max-memory; 0: half the physical memory
  bool allow_mismatch = false;          //!< cable plant: run under params it does not match
  /// --offset-observer "tau=S": the loop's offset observer (offset_observer.hpp); unset =
  /// none (an empty spec is refused, not taken for none).
  std::optional<std::string> offset_observer;

  /// What the command's flag checks refuse, for callers without them (Python): fields
  /// duration_s, rate_hz, settle_s, load, load_inertia, coulomb_torque, integrator, switch_steps.
  [[nodiscard]] CheckResult check() const;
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

inline constexpr const char* kDefaultScenario = "laprotek";

/// The files of --plant params:A.json[,params:B.json,...]; none for backlash or cable.
/// UsageError naming --plant for anything else.
[[nodiscard]] std::vector<std::string> plant_files(const std::string& plant);

/// The plant as the messages and records say it: "backlash", "cable", "backlash (the
/// params' own pi)" or "params:FILE (pi)".
[[nodiscard]] std::string plant_description(const EvaluationSetup& s);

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
/// the params' (CablePlantCheck), unless allow_mismatch, which notes it; params in other
/// units than the cable's degrees are refused either way. `flag`: "--plant cable" or
/// "--confirm-plant cable". The check's record, for the metrics or the summary.
/// `u_d`: the run's desired output, whose amplitude (over the params' slope) is where a PI's
/// loop width is taken (empty: half the cable's width, only where the units refuse anyway).
[[nodiscard]] nlohmann::json require_cable_plant_match(const ModelFile& params, const Scenario& scenario,
                                                       const ClosedLoopRequest& r, const std::string& flag,
                                                       std::vector<std::string>* notes,
                                                       const std::vector<double>& u_d = {});

/// --offset-observer and the adaptive loop (--adaptive rls, --drift) exclude each other
/// (the adaptive loop estimates the PI's offset itself and does not run the observer):
/// UsageError naming both. `adaptive`: the command's adaptive loop is on.
void require_offset_observer_alone(const ClosedLoopRequest& r, bool adaptive);

/// The files a closed loop reads, as inputs of the command's output set.
void add_closed_loop_inputs(OutputSet& out, const ClosedLoopRequest& r);

/// Refuses (FieldError on max_memory_bytes, the fields named) a run of `samples` samples
/// that would need more than max_memory_bytes.
void require_closed_loop_memory(double samples, const ClosedLoopRequest& r, const ClosedLoopFootprint& f,
                                std::vector<std::string> fields);

/// Reads the request's files and builds the setup (UsageError, DataError, InputError as
/// the command reports them).
[[nodiscard]] ClosedLoopInputs build_closed_loop(const ClosedLoopRequest& r, const ClosedLoopFootprint& footprint = {});

}  // namespace cablelash
