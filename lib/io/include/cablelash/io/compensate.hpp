#pragma once
// `cablelash compensate` as a library call: a desired output (a CSV file, a trajectory
// spec or samples in memory) and the model (a parameter file, its document in memory or
// backlash values) in, the motor command out (t, u_d, v and the inverse's parts) as the
// report's columns and, where `output` is named, as its CSV, written whole or not at all.
#include <optional>
#include <string>
#include <vector>

#include "cablelash/core/inverse.hpp"
#include "cablelash/core/problem.hpp"
#include "cablelash/core/units.hpp"
#include "cablelash/io/csv_writer.hpp"
#include "cablelash/io/params_io.hpp"

namespace cablelash {

/// Everything compensate is asked to do.
struct CompensateRequest {
  std::string desired_file;          //!< CSV with the desired output ("" = use `trajectory`)
  std::string time_column = "t";     //!< its time column [s], name or 1-based index
  std::string value_column = "u_d";  //!< its desired-output column
  std::string trajectory;            //!< desired output as a trajectory spec ("" = use the file)
  std::optional<std::vector<double>> desired_t;  //!< [s] the desired samples in memory (with desired_u)
  std::optional<std::vector<double>> desired_u;  //!< [output unit] (neither file nor trajectory then)
  double rate_hz = 1000.0;           //!< [Hz] sample rate of the trajectory
  std::optional<double> duration_s;  //!< [s] duration of the trajectory (required with it)
  std::string params_file;           //!< parameter JSON ("" = use `params`); names `params_model` if given
  std::optional<ModelFile> params_model;  //!< the parameter document already read (not read from params_file)
  std::optional<BacklashParams> params;  //!< values given directly, in `angle_unit`
  AngleUnit angle_unit = AngleUnit::deg; //!< unit of `params`, recorded in the output
  InverseOptions inverse;
  std::string output = "-";          //!< command CSV, "-" = stdout, "" = none (the report's columns only)
  double max_memory_bytes = 0.0;     //!< [bytes] refuse a run estimated to need more; 0 = half of RAM

  /// One of desired_file, trajectory (with duration_s), desired samples; params_file xor params; or nothing.
  [[nodiscard]] CheckResult check() const;
};

/// What a run produced, for the command's message.
struct CompensateReport {
  std::size_t samples = 0;  //!< [-] rows written
  std::string settings;     //!< "inverse smooth, zeta 1, omega 50 rad/s"
  ParamsFile params;        //!< the parameters used, with their units
  InverseResult inverse;    //!< the command and its parts (a PI's: v only)
  std::string model = "backlash";  //!< the params file's kind ("pi": `params` is not set)
  std::vector<CsvColumn> columns;     //!< the CSV's columns: t [s], u_d [output unit], v [input unit], ...
  std::vector<std::string> comments;  //!< the CSV's comment lines (version, desired, model, settings, units, provenance)
};

/// Checks the outputs against the inputs, reads, computes and writes `output` unless ""
/// (see the top). Throws FieldError for a bad request field, the cablelash error that fits
/// otherwise.
CompensateReport run_compensate(const CompensateRequest& request);

/// The same run with no file written, whatever `output` says (the Python module's).
CompensateReport compensate_in_memory(const CompensateRequest& request);

}  // namespace cablelash
