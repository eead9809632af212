#pragma once
// One PI model of a device over several sessions (logs): the shape (thresholds, weights,
// linear gain and, for the rate PI, the rate gain) shared by every log, each log with its
// own offset d_j, because the device's rest angle moves between runs (by about 1.7 deg over
// the five catheter logs, docs/models.md). fit_pi with `segments` (pi_fit.hpp) is the fit;
// the file's offset is the logs' mean. And the check of such a fit on a log it has not
// seen: fitted on every other log, scored on the one left out (validate --leave-one-out,
// identify --joint --model auto).
#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "cablelash/core/problem.hpp"
#include "cablelash/identify/model_choice.hpp"
#include "cablelash/identify/offset_score.hpp"
#include "cablelash/identify/pi_fit.hpp"
#include "cablelash/io/params_io.hpp"

namespace cablelash {

/// One log's fitted samples.
struct JointLog {
  std::string name;             //!< for messages (the path as given)
  std::vector<double> t, v, u;  //!< [s], [input unit], [output unit]; >= 20 samples, t increasing
};

struct JointFitOptions {
  ModelSpec spec;                  //!< kind "pi" (classical, or rate with spec.rate)
  std::vector<double> thresholds;  //!< [input unit] given; empty = spec.operators evenly over half the logs' input range
  RobustLoss loss;
  bool shared_offset = false;      //!< one offset for every log (--joint-offset shared)
  std::string input_unit = "deg", output_unit = "deg";
};

struct JointFit {
  std::string model;                    //!< "pi" or "pi:rate"
  ModelFile file;                       //!< the shared shape, offset = the logs' mean offset
  PiFitResult fit;                      //!< the weights' fit (its offsets: per log)
  std::vector<double> sample_periods;   //!< [s] each log's mean period (the rate PI's model period)
  double rms = 0.0;                     //!< [output unit] over all logs, each simulated from its own first output at its own offset
  std::vector<double> log_rms;          //!< [output unit] the same per log
  // The rate PI's choice of its rate gain: with two or more logs by a leave-one-log-out
  // within them (each log fitted on the others and scored as validate --leave-one-out
  // --offset track scores it, the mean of their rms), with one log (or a log without
  // two input cycles) by a rolling origin within each log (as fit_rate_pi). The same grid,
  // then golden section, for both.
  std::string rate_gain_rule;  //!< "leave-one-log-out" or "rolling-origin" (empty: no rate PI)
  double selection_rms = 0.0;  //!< [output unit] the chosen gain's score
  std::vector<std::pair<double, double>> search;  //!< (rate gain [-], rms [output unit])

  /// The model for samples `sample_period_s` apart with the offset `offset`.
  [[nodiscard]] std::shared_ptr<const HysteresisModel> model_at(double offset, double sample_period_s) const;
};

/// Fits the shared shape and each log's offset. FieldError for a bad option, DataError
/// naming the log for data that cannot be fitted.
[[nodiscard]] JointFit fit_joint_pi(const std::vector<const JointLog*>& logs, const JointFitOptions& options);

/// One log left out: fitted on the others, scored on it from its own first output at the
/// fit's (mean) offset in `mode`.
struct LeftOut {
  std::string log;
  OffsetScore score;
  double fit_offset = 0.0;  //!< [output unit] the others' mean offset (what `fixed` scores with)
};

/// Every log left out in turn (at least two logs), in parallel on `threads` (0: all cores;
/// the numbers do not depend on it).
[[nodiscard]] std::vector<LeftOut> leave_one_out(const std::vector<JointLog>& logs, const JointFitOptions& options,
                                                 const OffsetMode& mode, unsigned threads = 0);

/// mean and worst (largest) of the scores' rms [output unit].
[[nodiscard]] std::pair<double, double> mean_and_worst(const std::vector<LeftOut>& scores);

}  // namespace cablelash
