#pragma once
// One interface for every rate-independent hysteresis model of the toolchain (the paper's
// backlash, the Prandtl–Ishlinskii sum of play operators), so that identification,
// validation, plants, inverses, plots and the report take any model without a switch on
// its kind (docs/design-models-and-plants.md).
//
// The model is const and stateless; its memory lives in a HysteresisState the caller
// owns, so one model serves many runs at once (a sweep's threads).
//
// Units: v in the input's unit, u in the output's unit. The model does not know their
// names: the params file records them (lib/io params_io).
#include <string_view>
#include <vector>

namespace cablelash {

/// The memory of a model between samples.
struct HysteresisState {
  /// Model-defined: the backlash's output u [output unit]; the PI's play outputs z_i [input unit].
  std::vector<double> memory;
  double v = 0.0;  //!< [input unit] the last input (the exact inverse holds it while u_d stands still)
};

class HysteresisModel {
 public:
  virtual ~HysteresisModel() = default;

  /// "backlash", "pi": the params file's "model" key.
  [[nodiscard]] virtual std::string_view kind() const noexcept = 0;

  /// A state consistent with the input v0 whose output is, as near as the model allows,
  /// u0 [output unit] (the log's own first output).
  [[nodiscard]] virtual HysteresisState start(double v0, double u0) const = 0;

  /// Feeds one input sample v [input unit], advances `state` and returns the output u.
  virtual double step(HysteresisState& state, double v) const = 0;

  /// The model over a whole input series from `state` (advanced to the end).
  [[nodiscard]] virtual std::vector<double> apply(const std::vector<double>& v, HysteresisState& state) const = 0;

  /// apply() from start(v[0], u0): the model's answer to a log whose first output is u0.
  [[nodiscard]] std::vector<double> apply_from(const std::vector<double>& v, double u0) const {
    if (v.empty()) return {};
    HysteresisState s = start(v.front(), u0);
    return apply(v, s);
  }

  /// The exact inverse: the input series v that makes the model output u_d from `state`
  /// (advanced as the model would be by that v). While u_d stands still the input is held
  /// where the model allows (a backlash's band), so the command does not jump needlessly.
  [[nodiscard]] virtual std::vector<double> inverse(const std::vector<double>& u_d, HysteresisState& state) const = 0;

  /// The loop's width along the input axis [input unit] at the output's mid-level, for an
  /// input cycling between centre - amplitude and centre + amplitude (the backlash: c_r - c_l).
  [[nodiscard]] virtual double width_at(double amplitude) const = 0;

  /// The output's slope on a long monotone stroke [output unit / input unit] (the backlash's m).
  [[nodiscard]] virtual double slope() const noexcept = 0;
};

}  // namespace cablelash
