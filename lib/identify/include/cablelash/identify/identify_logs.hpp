#pragma once
// `cablelash identify LOG... -o DIR/`: many logs in one call. Each log is read and fitted
// as a single-log run_identify would (the same request, its own file), the fits run in
// parallel (TBB; each fit is single-threaded, so the numbers do not depend on the thread
// count), and everything is written as one output set:
//   DIR/<log stem>.params.json   one per log, the document run_identify writes for it
//   DIR/identify-summary.csv     one row per log (joint.params.json's rows too with --joint)
//   DIR/identify-summary.json    the same, with units
// With `joint`, one parameter set is fitted to all logs together into DIR/joint.params.json,
// and the summary says per log how much worse it is than the log's own fit:
//   --model backlash: the regression over every log's moving samples (output-error: every
//                     log simulated from its own first output);
//   --model pi, pi:rate: one shape (thresholds, weights, gain, rate gain) for all logs and
//                     each log its own offset (joint_fit.hpp), or one offset (joint_offset
//                     "shared"); the file's offset is the logs' mean, each listed;
//   --model auto:     pi or pi:rate, the lower mean leave-one-log-out rms with the offset
//                     tracked (--offset track of validate; backlash has no per-log offset).
// The per-log files are each log's own fit (--model auto there: its own choice by holdout).
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cablelash/identify/identify_log.hpp"
#include "cablelash/identify/joint_fit.hpp"
#include "cablelash/identify/validate.hpp"

namespace cablelash {

struct IdentifyLogsRequest {
  IdentifyRequest base;           //!< options for every log (`log`, `output`, `trace_file` unused)
  std::vector<std::string> logs;  //!< the logged CSVs (file names must differ: each names its file)
  std::string output_dir;         //!< the folder for the files above (created when missing)
  bool joint = false;             //!< also fit one parameter set to all logs (batch, output-error, or a PI)
  std::string joint_offset = "per-log";  //!< PI joint fits: "per-log" offsets, or one "shared"
  unsigned threads = 0;           //!< [-] worker threads, 0 = all cores; results do not depend on it
};

/// One log's line of the summary.
struct LogSummary {
  std::string log;            //!< the path as given
  std::string params_file;    //!< where its parameters went
  IdentifyReport report;      //!< its fit (report.document is its file)
  InputCycles input;          //!< its input's dominant frequency and amplitude (fitted part)
  double duration_s = 0.0;    //!< [s] of the fitted part
  double rms_linear = 0.0;    //!< [output unit] the constant-gain line on the fitted part (every model kind)
  std::optional<double> joint_rms;  //!< [output unit] the joint parameters on this log (from its own first output)
};

/// The joint fit.
struct JointSummary {
  std::string model = "backlash";  //!< the kind fitted: backlash, pi or pi:rate
  IdentificationResult result;   //!< one backlash for all logs (model backlash)
  std::optional<JointFit> pi;    //!< the PI's joint fit (model pi, pi:rate)
  nlohmann::json selection;      //!< --model auto: each candidate's leave-one-log-out scores (null otherwise)
  nlohmann::json document;       //!< DIR/joint.params.json
  std::string params_file;
};

struct IdentifyLogsReport {
  std::vector<LogSummary> logs;        //!< in the order given
  std::optional<JointSummary> joint;
  std::string summary_csv, summary_json;  //!< the summary files' paths
  std::vector<std::string> warnings;   //!< every log's, prefixed by nothing (they name their log)
  unsigned threads = 0;                //!< [-] threads used
};

/// Where a log's parameters go in `dir`: "<stem>.params.json" (stem: the file name
/// without its last extension).
[[nodiscard]] std::string params_file_for(const std::string& dir, const std::string& log);

/// Reads, fits and writes (see the top). FieldError for a bad request field, UsageError
/// for two logs with one stem, the cablelash error that fits otherwise (naming the log).
IdentifyLogsReport run_identify_logs(const IdentifyLogsRequest& request);

/// The summary as CSV text and JSON (what run_identify_logs writes).
[[nodiscard]] std::string format_identify_summary_csv(const IdentifyLogsReport& report);
[[nodiscard]] nlohmann::json identify_summary_to_json(const IdentifyLogsReport& report);

/// A few lines for stderr: one per log and the joint fit.
[[nodiscard]] std::string identify_logs_summary(const IdentifyLogsReport& report);

}  // namespace cablelash
