#pragma once
// Simulating a scenario: integrate the cable plant for a motor command and sample what the
// encoders would log (true angle + noise, quantized), plus the true states on request.
// Angles here are radians (SI); `cablelash simulate` converts to degrees for the files.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cablelash/core/problem.hpp"
#include "cablelash/plant/cable_plant.hpp"
#include "cablelash/plant/cvode.hpp"
#include "cablelash/plant/scenario.hpp"
#include "cablelash/core/trajectory.hpp"
#include "cablelash/io/csv_writer.hpp"

namespace cablelash {

/// The motor command: an analytic trajectory or samples interpolated linearly (the rate
/// is the slope of the segment; constant before the first and after the last sample).
class MotorCommand {
 public:
  /// `trajectory` in degrees (its spec's unit); the command is its value in radians.
  static MotorCommand from_trajectory(const Trajectory& trajectory_deg);
  /// Samples t [s] (strictly increasing, >= 2) and value [rad]. Throws DataError.
  static MotorCommand from_samples(std::vector<double> t, std::vector<double> value_rad);

  [[nodiscard]] double value(double t) const;  //!< [rad]
  [[nodiscard]] double rate(double t) const;   //!< [rad/s]
  [[nodiscard]] MotorCommandFn as_function() const;  //!< captures a copy of *this
  /// Last sample time of a sampled command [s] (nullopt for a trajectory).
  [[nodiscard]] std::optional<double> end_time() const;

 private:
  std::optional<Trajectory> trajectory_;
  std::vector<double> t_, v_;
};

/// Sampled run of the plant. Measured angles are what the encoders report.
struct SimulationLog {
  std::vector<double> t;        //!< [s]
  std::vector<double> command;  //!< [rad] motor command
  std::vector<double> motor;    //!< [rad] measured motor angle
  std::vector<double> output;   //!< [rad] measured output angle
  // True states (filled when SimulationOptions::truth).
  std::vector<double> motor_true, motor_rate;    //!< [rad], [rad/s]
  std::vector<double> output_true, output_rate;  //!< [rad], [rad/s]
  std::vector<double> tension_A_motor, tension_A_output;  //!< [N]
  std::vector<double> tension_B_motor, tension_B_output;  //!< [N]
  std::vector<double> motor_torque;              //!< [N m]
  CvodeStats stats;       //!< solver statistics of the whole run
  Bandwidth bandwidth;    //!< Jacobian half-bandwidths
  std::size_t states = 0; //!< [-] number of states
  double wall_time_s = 0.0;  //!< [s] integration wall time (not reproducible, metadata only)
};

struct SimulationOptions {
  double duration_s = 10.0;     //!< [s] simulated time, > 0
  double rate_hz = 1000.0;      //!< [Hz] log sample rate, > 0
  bool truth = false;           //!< also record the true states and tensions

  [[nodiscard]] CheckResult check() const;  //!< duration_s, rate_hz: finite and > 0
};

/// Integrates `scenario.plant` under `command` from rest, sampling at t_k = k / rate_hz
/// (t_k <= duration_s), with the scenario's sensors and solver settings. Throws
/// SolverError naming the CVODE flag on failure, DataError for bad options.
[[nodiscard]] SimulationLog simulate(const Scenario& scenario, const MotorCommand& command,
                                     const SimulationOptions& options);

/// The solver statistics as JSON (for metadata files).
[[nodiscard]] nlohmann::json to_json(const CvodeStats& stats);

/// Everything `cablelash simulate` is asked to do (its options, already parsed).
struct SimulateRequest {
  std::string scenario = "laprotek";       //!< bundled name or scenario file
  std::vector<std::string> overrides;      //!< "plant.mu=0.2", applied to the scenario
  std::string command_file;                //!< CSV with the motor command ("" = none)
  std::string time_column = "t";           //!< its time column [s]
  std::string command_column = "command";  //!< its command column [angle unit]
  std::string trajectory;                  //!< motor command spec [angle unit] ("" = scenario's)
  std::optional<double> duration_s;        //!< [s] overrides the scenario's (or the file's end)
  std::optional<double> rate_hz;           //!< [Hz] overrides the scenario's log rate
  bool truth = false;                      //!< add true states and tensions to the log
  bool radians = false;                    //!< angles in files in rad instead of deg
  std::string output = "-";                //!< log CSV path, "-" = stdout
  std::string metadata;                    //!< metadata JSON path ("" = <output>.meta.json,
                                           //!< none when the log goes to stdout)
  double max_memory_bytes = 0.0;           //!< [bytes] refuse a run estimated to need more; 0 = half of RAM

  /// command_file and trajectory exclude each other; duration_s, rate_hz > 0 when given.
  [[nodiscard]] CheckResult check() const;
};

/// What a run produced: the log (radians), its columns as the file has them (the angle
/// unit of the request), the file's comment lines and its metadata document.
struct SimulateReport {
  SimulationLog log;
  std::vector<CsvColumn> columns;     //!< t [s], command, motor, output [angle unit], (truth: ...)
  std::vector<std::string> comments;  //!< the log CSV's comment lines
  nlohmann::json metadata;            //!< the metadata JSON's document
  std::string metadata_path;  //!< "" if none is written
};

/// The run of `request` without files (Python; output "" records no log path). Throws as
/// run_simulate.
[[nodiscard]] SimulateReport simulate_in_memory(const SimulateRequest& request);

/// The report's log and metadata as one output set (all or nothing).
void write_simulation(const SimulateRequest& request, const SimulateReport& report);

/// Loads the scenario, builds the command, simulates, writes the log and its metadata JSON
/// as one output set (all or nothing). Throws FieldError for a bad request field and the
/// cablelash error that fits otherwise (exit codes of error.hpp).
SimulateReport run_simulate(const SimulateRequest& request);

}  // namespace cablelash
