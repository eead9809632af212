#pragma once
// `cablelash validate` as a library call.
//   --params P.json LOG...  scores the file's model on each log (validate.hpp: from the log's
//                           own first output, over the window [from, to)): a JSON document with
//                           every log's rms, max, rms_linear and cycles, and a per-cycle CSV.
//   --cross LOG...          fits each log (the identify options given) and scores each fit on
//                           every log: the matrix as CSV (rows: fitted on; columns: scored on)
//                           and JSON, which `plot cross` draws. `read.model` (--model) is
//                           the kind fitted: backlash (default), pi, pi:rate or auto.
//   --leave-one-out LOG...  the joint PI (read.model pi or pi:rate: one shape, each log its
//                           own offset, joint_fit.hpp) fitted on all logs but one and scored
//                           on that one from its first output at the others' mean offset,
//                           for every log: a table (log, rms, mean, rms about the mean, ...)
//                           and the JSON with the mean and the worst.
// `offset` (--offset fixed|first:S|track[:S], offset_score.hpp) says how the offset is
// taken where the device's rest angle moves; every score reports its mean error (offset)
// and its rms about that mean (shape). fixed is today's score.
// Logs are read and scored in parallel (TBB); nothing depends on the thread count.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cablelash/identify/identify_log.hpp"
#include "cablelash/identify/offset_score.hpp"
#include "cablelash/identify/validate.hpp"

namespace cablelash {

struct ValidateRequest {
  std::string params_file;        //!< the model to score ("" with `cross`); names `params_document` if given
  std::optional<nlohmann::json> params_document;  //!< the params file's document in memory (not read from params_file)
  std::vector<std::string> logs;  //!< the logged CSVs
  IdentifyRequest read;           //!< columns, time, window, units; with `cross` also the fit's options.
                                  //!< Columns and units left empty come from the params file.
  bool cross = false;             //!< fit each log and score every fit on every log
  bool leave_one_out = false;     //!< fit the joint PI on all logs but one, score that one, for each
  std::string offset = "fixed";   //!< fixed | first:SECONDS | track[:SECONDS] (offset_score.hpp)
  std::string input_unit, output_unit;  //!< cross: the logs' units, recorded ("" = deg); a params file has its own
  std::string output = "-";       //!< the JSON document ("-" = stdout, "" = none: in memory only)
  std::string table;              //!< the CSV: per-cycle rows, or the cross matrix ("" = none)
  unsigned threads = 0;           //!< [-] 0 = all cores
};

struct LogValidation {
  std::string log;
  ValidationScore score;   //!< today's score (the file's offset, every sample)
  OffsetScore offset;      //!< in the request's offset mode, with its mean and shape
  double fit_offset = 0.0; //!< [output unit] leave-one-out: the others' mean offset
};

struct ValidateReport {
  ModelFile params;                        //!< the scored model, any kind (not with cross)
  std::vector<LogValidation> logs;         //!< in the order given (cross: each log's own fit on it)
  std::vector<std::vector<double>> cross;  //!< [fitted on][scored on] rms [output unit] (cross only)
  std::vector<BacklashParams> fits;        //!< each log's fit (cross with --model backlash)
  std::vector<ModelFile> fitted_models;    //!< each log's fit, any kind (cross only)
  double mean_rms = 0.0, worst_rms = 0.0;  //!< [output unit] leave-one-out: over the logs left out
  nlohmann::json document;                 //!< what went to `output`
  std::string table_csv;                   //!< what went to `table`
  std::string input_unit, output_unit;
  std::vector<std::string> warnings;
};

/// Checks the request and its outputs (UsageError in the command's words, before any
/// input is read), reads, fits (cross), scores and writes the outputs named as one output
/// set (none with output and table ""). FieldError for a bad request field, the cablelash
/// error that fits otherwise.
ValidateReport run_validate(const ValidateRequest& request);

/// A few lines for stderr.
[[nodiscard]] std::string validate_summary(const ValidateReport& report);

}  // namespace cablelash
