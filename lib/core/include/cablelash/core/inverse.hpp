#pragma once
// Backlash inverses: the motor command v that makes B(v) follow a desired output u_d.
//
//   none    v = u_d / m + (c_r + c_l)/2                  (the best linear map: no compensation of the
//                                                         band, only its centre; the baseline)
//   exact   v = u_d / m + u_s, eq. (4)-(5)               (Tao-Kokotovic, hold when still)
//   zhou    v = u_d / m + chi_r c_r + chi_l c_l, eq. (3)  (tanh weights, gain k)
//   smooth  v = u_d / m + y, y = F(s) u_s, F = w^2 / (s^2 + 2 zeta w s + w^2)  (the paper)
//
// Conventions on samples t_k (uniform or not):
// - Direction at k: sign of the backward difference u_d[k] - u_d[k-1] (at k = 0 the
//   forward one, u_d[1] - u_d[0]); |difference| <= dead_band counts as still.
// - u_s[k] = c_r moving up, c_l moving down, u_s[k-1] when still (at k = 0 when still:
//   c_r if the first motion is up, c_l if down, (c_r + c_l)/2 if u_d never moves).
// - zhou's rate is that backward difference over the time step (forward one at k = 0):
//   chi_r = e^{k r} / (e^{k r} + e^{-k r}) = (1 + tanh(k r)) / 2.
// - smooth: the filter is discretized exactly for a zero-order-held u_s (matrix
//   exponential per distinct step), starts at rest at u_s[0], and y_k is its output at
//   t_k before u_s[k] is applied (so y_0 = u_s[0]).
#include <cstdint>
#include <string>
#include <vector>

#include "cablelash/core/backlash.hpp"
#include "cablelash/core/problem.hpp"

namespace cablelash {

enum class InverseKind { none, exact, zhou, smooth };

/// "none", "exact", "zhou", "smooth" <-> InverseKind. Parsing throws FieldError (field "inverse").
[[nodiscard]] InverseKind parse_inverse_kind(const std::string& name);
[[nodiscard]] std::string to_string(InverseKind kind);

struct InverseOptions {
  InverseKind kind = InverseKind::smooth;
  double k = 1.0;           //!< [s / unit of u_d] zhou's gain on the rate
  double zeta = 1.0;        //!< [-] smooth filter damping ratio, > 0
  double omega = 50.0;      //!< [rad/s] smooth filter natural frequency, > 0
  double dead_band = 0.0;   //!< [unit of u_d] |Δu_d| at or below this counts as still

  [[nodiscard]] CheckResult check() const;  //!< the first bad field ("omega") or nothing
  void validate() const;    //!< throws check()'s problem as a FieldError
};

/// The smooth filter's fastest pole [rad/s]: omega (zeta + sqrt(zeta^2 - 1)) for zeta > 1,
/// omega otherwise (infinite where it leaves double precision's range).
[[nodiscard]] double smooth_fastest_pole(double zeta, double omega) noexcept;

/// The one bound on the smooth filter against the sampling, for every command: its
/// fastest pole at most 100 x the Nyquist rate of samples at `rate_hz` [Hz] (beyond it
/// the samples cannot show the filter, the command's rates overflow, the filter sticks).
/// The problem names zeta (for zeta > 1) or omega, the other as related, and
/// `samples` ("the desired samples") in its rule. Nothing for other kinds.
[[nodiscard]] CheckResult smooth_pole_problem(const InverseOptions& options, double rate_hz,
                                              const std::string& samples);

/// The command and its parts, one value per input sample.
struct InverseResult {
  std::vector<double> v;           //!< [input unit] motor command
  std::vector<double> u_s;         //!< [input unit] offset term (exact, smooth; empty otherwise)
  std::vector<double> u_s_filtered;//!< [input unit] F(s) u_s (smooth only)
  std::vector<double> chi_r;       //!< [-] zhou's right weight (zhou only)
  std::vector<std::int8_t> direction;  //!< +1 up, -1 down, 0 still (per the convention above)
};

struct CompensatorStart;  // compensator.hpp

/// The start compute_inverse gives its Compensator for the series u_d (>= 2 samples): at
/// rest at u_d[0] on the side of the first motion, the first difference u_d[1] - u_d[0].
[[nodiscard]] CompensatorStart batch_start(const std::vector<double>& u_d, double dead_band);

/// Computes the inverse over a sampled u_d (a loop over the Compensator, compensator.hpp). `t` strictly increasing [s], same length as
/// `u_d`, at least 2 samples. Throws DataError otherwise.
[[nodiscard]] InverseResult compute_inverse(const BacklashParams& params, const std::vector<double>& t,
                                            const std::vector<double>& u_d, const InverseOptions& options);

}  // namespace cablelash
