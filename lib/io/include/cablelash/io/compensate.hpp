#pragma once
// `cablelash compensate` as a library call: a desired output (a CSV file or a trajectory
// spec) and backlash parameters (a parameter file or values) in, the motor command CSV
// out (t, u_d, v and the inverse's parts), written whole or not at all.
#include <optional>
#include <string>
#include <vector>

#include "cablelash/core/inverse.hpp"
#include "cablelash/core/problem.hpp"
#include "cablelash/core/units.hpp"
#include "cablelash/io/params_io.hpp"

namespace cablelash {

/// Everything compensate is asked to do.
struct CompensateRequest {
  std::string desired_file;          //!< CSV with the desired output ("" = use `trajectory`)
  std::string time_column = "t";     //!< its time column [s], name or 1-based index
  std::string value_column = "u_d";  //!< its desired-output column
  std::string trajectory;            //!< desired output as a trajectory spec ("" = use the file)
  double rate_hz = 1000.0;           //!< [Hz] sample rate of the trajectory
  std::optional<double> duration_s;  //!< [s] duration of the trajectory (required with it)
  std::string params_file;           //!< parameter JSON ("" = use `params`)
  std::optional<BacklashParams> params;  //!< values given directly, in `angle_unit`
  AngleUnit angle_unit = AngleUnit::deg; //!< unit of `params`, recorded in the output
  InverseOptions inverse;
  /// A rate PI's inverse takes its rate from the "desired" output or its own "command"
  /// (--rate-from); "" = the default (kDefaultRateSource). Refused for a model without a rate.
  std::string rate_from;
  std::string output = "-";          //!< command CSV, "-" = stdout
  double max_memory_bytes = 0.0;     //!< [bytes] refuse a run estimated to need more; 0 = half of RAM

  /// desired_file xor trajectory (with duration_s); params_file xor params; or nothing.
  [[nodiscard]] CheckResult check() const;
};

/// What a run produced, for the command's message.
struct CompensateReport {
  std::size_t samples = 0;  //!< [-] rows written
  std::string settings;     //!< "inverse smooth, zeta 1, omega 50 rad/s"
  ParamsFile params;        //!< the parameters used, with their units
  InverseResult inverse;    //!< the command and its parts (a PI's: v only)
  std::string model = "backlash";  //!< the params file's kind ("pi": `params` is not set)
};

/// Reads, computes and writes (see the top). Throws FieldError for a bad request field,
/// the cablelash error that fits otherwise.
CompensateReport run_compensate(const CompensateRequest& request);

}  // namespace cablelash
