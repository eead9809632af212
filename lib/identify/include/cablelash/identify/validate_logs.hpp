#pragma once
// `cablelash validate` as a library call.
//   --params P.json LOG...  scores the file's model on each log (validate.hpp: from the log's
//                           own first output, over the window [from, to)): a JSON document with
//                           every log's rms, max, rms_linear and cycles, and a per-cycle CSV.
//   --cross LOG...          fits each log (the identify options given) and scores each fit on
//                           every log: the matrix as CSV (rows: fitted on; columns: scored on)
//                           and JSON, which `plot cross` draws.
// Logs are read and scored in parallel (TBB); nothing depends on the thread count.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cablelash/identify/identify_log.hpp"
#include "cablelash/identify/validate.hpp"

namespace cablelash {

struct ValidateRequest {
  std::string params_file;        //!< the model to score ("" with `cross`); names `params_document` if given
  std::optional<nlohmann::json> params_document;  //!< the params file's document in memory (not read from params_file)
  std::vector<std::string> logs;  //!< the logged CSVs
  IdentifyRequest read;           //!< columns, time, window, units; with `cross` also the fit's options.
                                  //!< Columns and units left empty come from the params file.
  bool cross = false;             //!< fit each log and score every fit on every log
  std::string input_unit, output_unit;  //!< cross: the logs' units, recorded ("" = deg); a params file has its own
  std::string output = "-";       //!< the JSON document ("-" = stdout, "" = none: in memory only)
  std::string table;              //!< the CSV: per-cycle rows, or the cross matrix ("" = none)
  unsigned threads = 0;           //!< [-] 0 = all cores
};

struct LogValidation {
  std::string log;
  ValidationScore score;
};

struct ValidateReport {
  ModelFile params;                        //!< the scored model, any kind (not with cross)
  std::vector<LogValidation> logs;         //!< in the order given (cross: each log's own fit on it)
  std::vector<std::vector<double>> cross;  //!< [fitted on][scored on] rms [output unit] (cross only)
  std::vector<BacklashParams> fits;        //!< each log's fit (cross only)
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
