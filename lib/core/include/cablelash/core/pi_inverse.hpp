#pragma once
// Inverses of a Prandtl–Ishlinskii model over a sampled desired output u_d, with the
// backlash's kinds where they mean something for a PI:
//   none    v = (u_d - d) / (g + sum w_i)            (constant gain, the baseline)
//   exact   the inverse PI operator (PiModel::inverse) from a state whose output is u_d[0]
//   smooth  the paper's decomposition: v = y + F(s) u_s, F = w^2 / (s^2 + 2 zeta w s + w^2)
//           (zero-order held, at rest at u_s[0]), y the first play's output under the
//           exact command and u_s = v_exact - y its offset (+-r_1 moving, held when still):
//           the jumps of 2 r_1 at reversals become ramps. Where the PI has a linear term
//           (g > 0 or a threshold-0 play of weight > 0) the exact inverse has no jumps and
//           smooth is exact. (Filtering u_d instead would leave every jump in place.)
// zhou has no PI counterpart and is refused.
#include <vector>

#include "cablelash/core/inverse.hpp"
#include "cablelash/core/pi_model.hpp"
#include "cablelash/core/rate_pi_model.hpp"

namespace cablelash {

struct PiInverseResult {
  std::vector<double> v;           //!< [input unit] the command
  std::vector<double> u_s;           //!< [input unit] the first play's offset (smooth only)
  std::vector<double> u_s_filtered;  //!< [input unit] F(s) u_s (smooth only)
};

/// `t` strictly increasing [s], same length as `u_d` (>= 2 samples); FieldError (field
/// "inverse") for zhou, DataError for bad series.
[[nodiscard]] PiInverseResult compute_pi_inverse(const PiModel& model, const std::vector<double>& t,
                                                 const std::vector<double>& u_d, const InverseOptions& options);

/// The state compute_pi_inverse starts from: output u_d0 at the input the constant-gain
/// inverse gives for it.
[[nodiscard]] HysteresisState pi_inverse_start(const PiModel& model, double u_d0);

/// The same kinds for the rate-dependent PI, at the model's sample period (its rate window
/// counts samples of the desired series): none the constant gain (u_d - d)/(g + sum w_i);
/// exact RatePiModel::inverse per sample; smooth the same decomposition as above with the
/// first play of positive weight at its rate-widened threshold f_k r_1 (f_k the thresholds'
/// factor along the exact command), exact where the PI has a linear term.
[[nodiscard]] PiInverseResult compute_pi_inverse(const RatePiModel& model, const std::vector<double>& t,
                                                 const std::vector<double>& u_d, const InverseOptions& options);

/// The state the rate PI's inverse starts from: the classical start at the constant-gain
/// input of u_d0, the rate window filled with it (at rest).
[[nodiscard]] HysteresisState pi_inverse_start(const RatePiModel& model, double u_d0);

}  // namespace cablelash
