#pragma once
// `cablelash identify` as a library call: a logged CSV in, the parameter file (and for
// rls / windowed an optional trace CSV) out, written as one output set.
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
  std::string method = "batch";    //!< batch | output-error | rls | windowed (of the backlash)
  std::string model = "backlash";  //!< backlash | pi | pi:n=K | auto (model_choice.hpp)
  std::vector<double> thresholds;  //!< [input unit] the PI's, given; empty = evenly over half the input range
  double holdout = -1.0;           //!< [-] fraction of the log held out at its end; < 0: 0.3 for auto, else 0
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

  /// method known, trace only for rls/windowed, max_iterations >= 0, sample_rate_hz >= 0.
  [[nodiscard]] CheckResult check() const;
};

/// What a run produced.
struct IdentifyReport {
  IdentificationResult result;
  IdentifySource source;
  std::vector<std::string> warnings;  //!< what the user should know although it ran (rms worse than a line)
  std::string model = "backlash";     //!< the kind written
  std::string summary;                //!< lines for stderr where they are not identification_summary's
  nlohmann::json selection;           //!< --model auto / --holdout: the candidates' scores (null otherwise)
};

/// Reads the log, identifies, writes the files (see the top). Throws FieldError for a
/// bad request field, the cablelash error that fits otherwise.
IdentifyReport run_identify(const IdentifyRequest& request);

}  // namespace cablelash
