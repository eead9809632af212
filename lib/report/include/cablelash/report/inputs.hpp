#pragma once
// The files the other commands write, read back for figures and reports. Each reader
// names the file in its errors (InputError when it cannot be read, DataError when it is
// not what that command writes) and returns plain values.
//
//   identify   params.json                       read_params_input
//              --trace trace.csv                 read_trace_input
//   simulate   log.csv (+ log.csv.meta.json)     read_log_input
//   evaluate   run.csv + run.csv.metrics.json    read_evaluation_input
//   evaluate --adaptive rls: run.csv.estimates.csv  read_estimates_input (estimates_of finds it)
//   simulate --command cmd.csv (a tracking log whose meta names compensate's cmd.csv,
//              which holds u_d)                  read_evaluation_input
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cablelash/identify/moving.hpp"
#include "cablelash/io/params_io.hpp"

namespace cablelash::report {

/// Reads a JSON file; InputError / DataError ("f.json:3:5: ...") naming it.
[[nodiscard]] nlohmann::json read_json_input(const std::string& path);

/// identify's params.json.
struct ParamsInput {
  std::string path;
  nlohmann::json doc;
  ParamsFile params;  //!< the backlash (of a PI file: its units only; see model)
  ModelFile model;    //!< the file's model, any kind

  /// A PI of either variant (classical or rate-dependent).
  [[nodiscard]] bool pi() const noexcept { return model.kind() == "pi"; }
  /// The PI's operators (the rate variant's at zero rate); nullptr for a backlash.
  [[nodiscard]] const PiParams* pi_params() const noexcept {
    return model.rate_pi() != nullptr ? &model.rate_pi()->pi : model.pi();
  }
};
[[nodiscard]] ParamsInput read_params_input(const std::string& path);

/// A log CSV (simulate's or a rig's): time, motor side, output side.
struct LogInput {
  std::string path;
  std::vector<double> t, v, u;                   //!< [s], [input unit], [output unit]
  std::string time_col, input_col, output_col;
  std::optional<nlohmann::json> meta;            //!< <path>.meta.json when it exists
};
/// Columns default to what params.json recorded (inputs.columns), else t, motor, output.
[[nodiscard]] LogInput read_log_input(const std::string& path, const ParamsInput* params = nullptr);

/// Moving detection with the settings params.json recorded (window, threshold).
[[nodiscard]] MovingDetection moving_for(const LogInput& log, const ParamsInput* params);

/// identify --trace: t, m, c_r, c_l, covariance_trace (+ sd_m, sd_c_r, sd_c_l when written;
/// + t_from, t_to, rms_* of each window for --method windowed).
struct TraceInput {
  std::string path;
  std::vector<double> t, m, c_r, c_l, covariance_trace;
  std::vector<double> sd_m, sd_c_r, sd_c_l;      //!< empty when the trace has none
  std::string method = "rls";                    //!< "windowed" when the trace is identify --method windowed's table
  std::vector<double> t_from;                    //!< windowed: each window's start [s] (t is its end)
};
[[nodiscard]] TraceInput read_trace_input(const std::string& path);

/// validate --cross: the matrix of each log's fit (rows) scored on every log (columns),
/// from its JSON (-o, "cross") or its CSV (--table: a "# ... rms [unit] of the METHOD fit"
/// comment, "fitted_on,LOG,..." and one row per fit).
struct CrossInput {
  std::string path;
  std::vector<std::string> fitted_on, scored_on;
  std::vector<double> rms;   //!< [unit] fitted_on.size() * scored_on.size(), row by row
  std::string unit = "deg";  //!< the output's unit
  std::string method;        //!< the fits' method ("batch"), "" when not recorded
};
[[nodiscard]] CrossInput read_cross_input(const std::string& path);

/// One closed-loop run: desired output, command, motor, output, error over time.
struct EvaluationInput {
  std::string path;                              //!< the series CSV
  std::string label;                             //!< "none", "exact", "zhou", "smooth", or as recorded
  std::string settings;                          //!< "zeta 1, omega 50 rad/s", ...
  std::optional<double> zeta, omega;             //!< [-], [rad/s] smooth's filter, when recorded
  std::vector<double> t, u_d, v, motor, u, error;  //!< [s], [deg] ...; error = u_d − u
  std::optional<nlohmann::json> meta;            //!< metrics JSON (evaluate) or simulate's meta
  std::optional<nlohmann::json> metrics;         //!< evaluate's metrics object, if any
  std::string metrics_path;                      //!< where `meta` came from
};
/// `path` is evaluate's CSV, its metrics JSON (which names the CSV), or simulate's
/// tracking log (its meta names the compensate CSV with u_d).
[[nodiscard]] EvaluationInput read_evaluation_input(const std::string& path);

/// evaluate --adaptive rls's estimates: the inverse's m, c_r, c_l over time (+ 2σ columns),
/// or a PI inverse's w_1..w_K, g, d.
struct EstimatesInput {
  std::string path;
  std::vector<double> t, m, c_r, c_l;            //!< [s], [-], [deg], [deg]
  std::vector<double> m_2sigma, c_r_2sigma, c_l_2sigma;  //!< empty when the file has none
  std::vector<std::uint8_t> accepted;            //!< 1: the RLS estimate was the inverse's; empty when no column
  /// A PI inverse's estimates (columns w_1..w_K, g, d; m, c_r, c_l then empty): the
  /// thresholds from the file's "# thresholds r_1..r_K [unit] (kept): ..." line.
  std::vector<double> thresholds;                //!< [input unit]
  std::vector<std::vector<double>> w, w_2sigma;  //!< [output unit / input unit]
  std::vector<double> g, d, g_2sigma, d_2sigma;  //!< [output / input unit], [output unit]
  std::string input_unit = "deg", output_unit = "deg";
  [[nodiscard]] bool pi() const noexcept { return !w.empty(); }
};
[[nodiscard]] EstimatesInput read_estimates_input(const std::string& path);

/// The estimates file of a run: the one its metrics name ("estimates", resolved beside the
/// metrics file), else <series>.estimates.csv when it exists; empty when there is none (or they
/// went to stdout, "-"). InputError when the metrics name a file that is gone.
[[nodiscard]] std::string estimates_path_of(const EvaluationInput& run);

/// An adaptive run's mode and its inverse's initial estimate as the metrics recorded them
/// ("rls", "none"; empty for a run without the adaptive loop).
[[nodiscard]] std::string adaptive_mode_of(const EvaluationInput& run);

/// A smooth run at the paper's Laprotek setting (ζ 1, ω 50 rad/s, Section III.A).
[[nodiscard]] bool is_papers_smooth(const EvaluationInput& run);

/// Metrics of a run from its series over t >= settle_s: max |error|, RMS error,
/// max |v − θm| [deg]. Used when the run has no metrics file.
struct RunMetrics {
  double max_error = 0.0, rms_error = 0.0, max_tracking = 0.0;
  std::size_t samples = 0;
};
[[nodiscard]] RunMetrics metrics_of(const EvaluationInput& run, double settle_s);

/// The command that made a file, from its metadata: identify's params.json, simulate's
/// meta, evaluate's metrics. Reconstructed flag by flag from the recorded inputs and
/// options; empty when the metadata does not say.
/// The command that made a file as the file recorded it (its provenance's argv and cwd),
/// shell-quoted so that pasted into `sh` it runs again where it ran; "" when the file
/// records no command line (written before cablelash recorded them).
[[nodiscard]] std::string recorded_command(const nlohmann::json& doc);
[[nodiscard]] std::string identify_command(const nlohmann::json& params_doc, const std::string& output = "");
[[nodiscard]] std::string simulate_command(const nlohmann::json& meta);
[[nodiscard]] std::string evaluate_command(const nlohmann::json& meta);

}  // namespace cablelash::report
