#pragma once
// `identify --model backlash|pi[:n=K]|pi:rate[,n=K][,window=S]|auto`: which hysteresis model to fit, on which part
// of the log, and (auto) which one to keep by its rms on the held-out rest.
//
// The held-out part is the last `holdout` fraction of the log's time. A model fitted on the
// first part is simulated over the whole log from the log's first output (its state at
// the split follows from the input before it, as on the rig) and scored on each part.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cablelash/core/hysteresis_model.hpp"
#include "cablelash/core/problem.hpp"
#include "cablelash/identify/identify.hpp"
#include "cablelash/identify/pi_fit.hpp"
#include "cablelash/identify/rate_pi_fit.hpp"

namespace cablelash {

/// "backlash", "pi", "pi:n=K", "pi:rate", "pi:rate,n=K,window=S" (the options after "pi:"
/// comma-separated in any order), "auto".
struct ModelSpec {
  std::string kind = "backlash";  //!< backlash | pi | auto
  std::size_t operators = 10;     //!< [-] K of a PI
  bool operators_given = false;
  bool rate = false;              //!< the rate-dependent PI (kind "pi"; with "auto": a candidate too)
  double rate_window_s = 0.05;    //!< [s] its rate's window (24 samples of the catheter logs' 2.06 ms)
  bool window_given = false;

  /// FieldError (field "model") naming what is wrong.
  [[nodiscard]] static ModelSpec parse(const std::string& spec);
  [[nodiscard]] std::string describe() const;
};

/// One candidate's scores.
struct ModelScore {
  std::string model;              //!< "backlash", "pi"
  std::string label;              //!< "backlash (batch)", "pi (10 operators)"
  double rms_fit = 0.0;           //!< [output unit] simulated over the fit part
  double rms_held_out = 0.0;      //!< [output unit] simulated, on the held-out part (NaN without one)
  /// The candidate's numbers as its params file holds them ({"model": "backlash", "m", "c_r",
  /// "c_l"} or {"model": "pi", "thresholds", "weights", "linear_gain", "offset"}), so a report
  /// can draw every candidate, not only the chosen one (null: not recorded).
  nlohmann::json parameters;
};

/// rms of model(v) from (v_0, u_0) against u over [from, to).
[[nodiscard]] double simulated_rms(const HysteresisModel& model, const std::vector<double>& v,
                                   const std::vector<double>& u, std::size_t from, std::size_t to);

/// Samples in the fit part: those before t_0 + (1 - holdout) (t_end - t_0), as
/// identify --holdout splits a backlash's log, holdout in [0, 0.95]; DataError if a part
/// would have fewer than 10 samples.
[[nodiscard]] std::size_t fit_samples(const std::vector<double>& t, double holdout);

/// What identify wrote about the PI it fitted (the doc's model-specific sections).
[[nodiscard]] nlohmann::json pi_document(const PiFitResult& fit, const IdentifySource& source, const RobustLoss& loss,
                                         const ModelScore& score, std::size_t fit_n, std::size_t held_n);

/// The same for the rate-dependent PI: "variant": "rate", its rate_gain, rate_scale,
/// rate_window_s, and under "rate_fit" the sample period, the window in samples and the
/// search over beta (the weights' standard errors are conditional on the chosen beta).
/// What a rate PI's params file and identify's message say about its inverse behind a real
/// actuator: {"rate_from": "desired", "why": ..., "message": ...} (docs/models.md, measured).
[[nodiscard]] nlohmann::json rate_pi_inverse_advice();

[[nodiscard]] nlohmann::json rate_pi_document(const RatePiFitResult& fit, const IdentifySource& source,
                                              const RobustLoss& loss, const ModelScore& score, std::size_t fit_n,
                                              std::size_t held_n);

/// "model_selection" of the file: the split, every candidate's scores and the choice.
[[nodiscard]] nlohmann::json selection_document(const std::vector<ModelScore>& scores, std::size_t chosen,
                                                double holdout, std::size_t fit_n, std::size_t held_n,
                                                double split_time_s);

}  // namespace cablelash
