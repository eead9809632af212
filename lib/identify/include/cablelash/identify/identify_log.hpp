#pragma once
// `cablelash identify` as a library call: a logged CSV in, the parameter file (and for
// rls / windowed an optional trace CSV) out, written as one output set.
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "cablelash/core/problem.hpp"
#include "cablelash/identify/identify.hpp"
#include "cablelash/identify/rls.hpp"

namespace cablelash {

/// Everything identify is asked to do.
struct IdentifyRequest {
  std::string log;                 //!< the logged CSV
  std::string input_column;        //!< name or 1-based index
  std::string output_column;       //!< name or 1-based index
  std::string time_column;         //!< [s] "" = a column named time/t, else `sample_rate_hz`
  double sample_rate_hz = 0.0;     //!< [Hz] uniform rate when the log has no time column (0: none)
  std::string method = "batch";    //!< batch | output-error | rls | windowed
  std::string loss = "none";       //!< none | huber:DELTA | cauchy:DELTA [output unit]
  char delimiter = '\0';           //!< '\0' = detected
  std::string input_unit = "deg";  //!< recorded
  std::string output_unit = "deg"; //!< recorded
  MovingOptions moving;
  int max_iterations = 0;          //!< [-] Ceres iterations, 0 = each method's default
  RlsOptions rls;                  //!< forgetting, covariance, resets (its `moving` is ignored)
  double window_s = 10.0;          //!< [s] windowed: window length
  double window_step_s = 0.0;      //!< [s] windowed: advance, 0 = window / 10
  std::string trace_file;          //!< "" = none (rls and windowed only)
  std::string output = "-";        //!< parameter JSON, "-" = stdout
  double max_memory_bytes = 0.0;   //!< [bytes] refuse a run estimated to need more; 0 = half of RAM
  std::optional<double> from_s;    //!< [s] use rows with time >= this (the log's times, not from 0)
  std::optional<double> to_s;      //!< [s] use rows with time < this: [from, to) windows tile a log
  double holdout = 0.0;            //!< [-] fit on the first 1 - holdout of the (window's) time, score on the rest
                                   //!<     (0 with model auto: 0.3)
  std::string model = "backlash";  //!< backlash | pi | pi:n=K | auto (model_choice.hpp)
  std::vector<double> thresholds;  //!< [input unit] the PI's, given; empty = evenly over half the input range

  /// method known, trace only for rls/windowed, max_iterations >= 0, sample_rate_hz >= 0,
  /// from < to, holdout in [0, 1).
  [[nodiscard]] CheckResult check() const;
};

/// A log as identify reads it: its time, input and output over the window, and where they
/// came from.
struct LoggedSeries {
  std::vector<double> t;  //!< [s] increasing
  std::vector<double> v;  //!< [input unit]
  std::vector<double> u;  //!< [output unit]
  IdentifySource source;  //!< file, columns, units (options not yet set)
  std::size_t rows = 0;   //!< [-] data rows of the log before the window
  std::vector<std::string> warnings;
};

/// A log's samples as identify_series fits them, viewed, not owned: a LoggedSeries's
/// (view_of), or arrays held elsewhere (the Python module's numpy arrays, read in place),
/// which must outlive the call.
struct LogView {
  std::span<const double> t;  //!< [s] increasing
  std::span<const double> v;  //!< [input unit]
  std::span<const double> u;  //!< [output unit]
  IdentifySource source;      //!< file, columns, units (options not yet set)
  std::size_t rows = 0;       //!< [-] data rows of the log before the window
  std::vector<std::string> warnings;
};

/// The view of a log read by read_identify_log (its vectors stay where they are).
[[nodiscard]] LogView view_of(const LoggedSeries& log);

/// Reads `request.log` as identify does (columns, time or rate, outliers, window). Throws
/// FieldError for a bad request field (a window with fewer than 10 rows names from_s/to_s),
/// the cablelash error that fits otherwise.
[[nodiscard]] LoggedSeries read_identify_log(const IdentifyRequest& request);

/// What a run produced.
struct IdentifyReport {
  IdentificationResult result;
  IdentifySource source;
  std::vector<std::string> warnings;  //!< what the user should know although it ran (rms worse than a line)
  nlohmann::json document;            //!< the parameter file's contents
  std::size_t fit_samples = 0;        //!< [-] samples fitted (all of the window but the held-out part)
  std::optional<double> holdout_rms;  //!< [output unit] rms on the held-out part (holdout > 0)
  std::string model = "backlash";     //!< the kind written
  std::string summary;                //!< lines for stderr where they are not identification_summary's
  nlohmann::json selection;           //!< --model pi / auto: the candidates' scores (null otherwise)
};

/// Fits a log read by read_identify_log and builds its parameter document (no file written;
/// no solver messages taken). The same numbers as run_identify on that log.
[[nodiscard]] IdentifyReport identify_series(const IdentifyRequest& request, const LoggedSeries& log);

/// The same on samples held elsewhere, read in place: the backlash methods copy nothing
/// of t, v, u; --model pi / auto copy them once (their fits take vectors). Bit for bit the
/// numbers of the LoggedSeries call on the same values.
[[nodiscard]] IdentifyReport identify_series(const IdentifyRequest& request, const LogView& log);

/// Reads the log, identifies, writes the files (see the top). Throws FieldError for a
/// bad request field, the cablelash error that fits otherwise.
IdentifyReport run_identify(const IdentifyRequest& request);

}  // namespace cablelash
