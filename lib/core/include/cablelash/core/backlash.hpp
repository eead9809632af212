#pragma once
// The backlash nonlinearity of the paper, eq. (1): u = B(m, c_r, c_l; v).
//
// Units: v, c_r and c_l share the input's unit (deg of motor angle, mm of tendon, ...);
// u has the output's unit; m is output unit per input unit. The library never converts:
// whoever reads a file decides the units and records them.
#include <string>
#include <vector>

#include "cablelash/core/problem.hpp"

namespace cablelash {

/// Slope and offsets of a backlash. The band is m(v - c_r) <= u <= m(v - c_l).
struct BacklashParams {
  double m = 1.0;    //!< [output unit / input unit] slope, > 0
  double c_r = 0.0;  //!< [input unit] right offset (moving up: u = m (v - c_r))
  double c_l = 0.0;  //!< [input unit] left offset (moving down: u = m (v - c_l)), <= c_r

  /// The first bad field ("m", "c_r", "c_l"): all finite, m > 0, c_l <= c_r; or nothing.
  [[nodiscard]] CheckResult check() const;
  /// Throws check()'s problem as a FieldError; `where` prefixes the message (a file name).
  void validate(const std::string& where = "") const;

  /// Backlash width c_r - c_l [input unit].
  [[nodiscard]] double width() const noexcept { return c_r - c_l; }
};

/// B as a stateful operator on samples: u_k = clamp(u_{k-1}, m(v_k - c_r), m(v_k - c_l)).
/// The output moves only when the input pushes it from one side of the band.
class Backlash {
 public:
  /// `initial_output` is u_{-1}, the output before the first sample [output unit].
  explicit Backlash(const BacklashParams& params, double initial_output = 0.0);

  /// Feeds one input sample and returns the new output.
  double step(double v) noexcept;

  [[nodiscard]] double output() const noexcept { return u_; }
  [[nodiscard]] const BacklashParams& params() const noexcept { return p_; }

 private:
  BacklashParams p_;
  double u_;
};

/// B over a whole input series, starting from `initial_output`.
[[nodiscard]] std::vector<double> apply_backlash(const BacklashParams& params,
                                                 const std::vector<double>& v,
                                                 double initial_output = 0.0);

}  // namespace cablelash
