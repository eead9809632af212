#pragma once
// The figures of the files the commands write (inputs.hpp), as plot::Figure values:
// what `cablelash plot KIND` draws and the report embeds. Built only with the plot
// module (CABLELASH_WITH_PLOTS).
#include <optional>
#include <string>
#include <vector>

#include "cablelash/plot/figures.hpp"
#include "cablelash/report/inputs.hpp"
#include "cablelash/report/sweep_input.hpp"

namespace cablelash::report {

/// Fig. 5(a): the log's v against u, moving samples coloured, the identified B over it.
[[nodiscard]] plot::Figure loop_figure(const LogInput& log, const ParamsInput* params);

/// The residual u − B(v) (B with the identified parameters, started at the first output)
/// over time and as a histogram. Also returns the residual's RMS [output unit].
[[nodiscard]] plot::Figure residuals_figure(const LogInput& log, const ParamsInput& params, double* rms = nullptr);

/// Fig. 7(d): the RLS trace (bands when it has standard deviations), the batch
/// estimate of `params` as reference.
[[nodiscard]] plot::Figure rls_figure(const TraceInput& trace, const ParamsInput* params);

/// A direction change of u_d to zoom on: the first reversal after a quarter of the run
/// and after `settle_s`; nullopt when u_d never reverses.
[[nodiscard]] std::optional<double> direction_change(const EvaluationInput& run, double settle_s);

/// Fig. 5(b), (c): error over time of each run, with a zoomed panel at a direction change.
/// From `from_s` on (default: the first run's settle time, so the start-up transient does
/// not set the scale; 0 shows it).
[[nodiscard]] plot::Figure tracking_figure(const std::vector<EvaluationInput>& runs,
                                           std::optional<double> from_s = std::nullopt);

/// Fig. 7(c), (d): error over time of each run (none, a fixed inverse, online RLS, ...) and
/// the inverse's estimates of the first run that has them (`estimates`, else the file
/// beside it), the first fixed run's inverse as reference. DataError when no run has
/// estimates.
[[nodiscard]] plot::Figure adaptive_figure(const std::vector<EvaluationInput>& runs,
                                           const std::optional<EstimatesInput>& estimates = std::nullopt);

/// Command and motor angle of each run around the same direction change.
[[nodiscard]] plot::Figure motor_figure(const std::vector<EvaluationInput>& runs);

/// Desired and measured output of one run, the error on the right axis, from `from_s` on
/// (default: the run's settle time).
[[nodiscard]] plot::Figure trajectory_figure(const EvaluationInput& run, std::optional<double> from_s = std::nullopt);

/// Fig. 2: exact, Zhou–Wen and smooth inverses of `params` on one triangle cycle: over the
/// data's own range where `range_source` names it (centre ± amplitude), else centred on 0.
struct InverseShape {
  double amplitude = 0.0;   //!< [output unit] triangle peak; 0: three backlash widths (at least 1)
  double centre = 0.0;      //!< [output unit] the triangle's middle (and rest)
  std::string range_source; //!< what centre ± amplitude is ("the log's output"), "" for the default
  double period_s = 2.0;    //!< [s]
  double rate_hz = 1000.0;  //!< [Hz] samples
  double k = 0.0;           //!< [s / output unit] zhou's gain; 0: 1 / (peak rate), so tanh(k u̇) = 0.76
  double zeta = 1.0;        //!< [-]
  double omega = 50.0;      //!< [rad/s]
};
[[nodiscard]] plot::Figure inverses_figure(const ParamsInput& params, const InverseShape& shape = {});

/// The sweep's heatmaps (maximum and RMS error over ζ, ω) with best, refined and paper
/// points, the actuator-limit boundary, the baselines in the caption.
/// `colour_scale`: auto | lin | log (plot::SweepGridData::colour_scale).
[[nodiscard]] plot::Figure sweep_figure(const SweepInput& sweep, const std::string& colour_scale = "auto");

/// Every model the params file records over the log's measured loop: identify --model
/// auto's candidates (model_selection.candidates[].parameters), else the file's own model;
/// each simulated over the log's input from its first output. `rms` (may be null): each
/// model's rms over the whole log, in the figure's order.
[[nodiscard]] plot::Figure model_loops_figure(const LogInput& log, const ParamsInput& params,
                                              std::vector<std::pair<std::string, double>>* rms = nullptr);

/// A PI file's weights over its thresholds (± standard errors where recorded).
/// DataError for a file that is not a PI.
[[nodiscard]] plot::Figure pi_weights_figure(const ParamsInput& params);

/// validate --cross's matrix as a heatmap: rows fitted on × columns scored on, the rms in
/// the output's unit written in each cell, the diagonal (in-sample) framed; the caption
/// gives the off-diagonal range. `colour_scale`: auto | lin | log.
[[nodiscard]] plot::Figure cross_figure(const CrossInput& cross, const std::string& colour_scale = "auto");

}  // namespace cablelash::report
