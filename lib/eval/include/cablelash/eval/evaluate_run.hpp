#pragma once
// `evaluate` as a request, a run and a report: what the command and the Python module
// both call. run_evaluate reads the request's inputs, runs the loop (fixed or adaptive)
// and makes the metrics document the command writes; the files are set by
// set_evaluate_outputs into an output set declared by declare_evaluate_outputs before
// the work. Messages name the command's flags.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cablelash/core/inverse.hpp"
#include "cablelash/eval/adaptive.hpp"
#include "cablelash/eval/adaptive_request.hpp"
#include "cablelash/eval/closed_loop_request.hpp"
#include "cablelash/io/output_set.hpp"

namespace cablelash {

struct EvaluateRequest {
  ClosedLoopRequest loop;
  std::string inverse = "smooth";  //!< none | exact | zhou | smooth
  InverseOptions options;          //!< k [s/output unit], zeta [-], omega [rad/s] (kind from `inverse`)
  std::string output;              //!< -o: the series CSV ("-" stdout; "" none: in memory only)
  std::string metrics;             //!< the metrics JSON ("" = <output>.metrics.json; '-' stdout)
  AdaptiveRequest adaptive;
};

/// The files an evaluate request writes ("" where none): the series, the metrics, the
/// estimates (rls).
struct EvaluateFiles {
  std::string series, metrics, estimates;
};
[[nodiscard]] EvaluateFiles evaluate_files(const EvaluateRequest& r);

/// The request's inputs and outputs into `out`, checked (before any input is read).
/// UsageError for a list of params: plants.
void declare_evaluate_outputs(OutputSet& out, const EvaluateRequest& r);

struct EvaluateReport {
  EvaluationReport run;                    //!< the series (params' units) and metrics
  std::optional<AdaptiveReport> adaptive;  //!< rls / drift: its estimates and stats (run moved out)
  ClosedLoopInputs inputs;                 //!< the setup as built (its t, u_d moved into run)
  InverseOptions inverse;                  //!< as run
  std::string plant;                       //!< plant_description
  std::string settings;                    //!< "inverse smooth, zeta 1, omega 50 rad/s"
  std::vector<std::string> comments;       //!< the series CSV's comment lines
  nlohmann::json metrics;                  //!< the metrics file's document
};

/// Reads the inputs, runs the loop, makes the report (the errors as the command reports them).
[[nodiscard]] EvaluateReport run_evaluate(const EvaluateRequest& r);

/// The report's files into `out` (declared by declare_evaluate_outputs); commit is the caller's.
void set_evaluate_outputs(OutputSet& out, const EvaluateRequest& r, const EvaluateReport& report);

/// The series CSV's columns, in the file's order: t, u_d, v, theta_m, u, error, motor_rate, torque.
[[nodiscard]] std::vector<std::string> evaluate_column_names();

}  // namespace cablelash
