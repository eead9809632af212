#pragma once
// The paper's smoothing filter F(s) = w^2 / (s^2 + 2 zeta w s + w^2), discretized exactly
// for a zero-order-held input. With u held over a step h, the state x = [y, dy/dt] relaxes
// towards its equilibrium [u, 0], so x+ = [u, 0] + Phi(h) (x - [u, 0]), Phi = e^{A h}.
// Exact for any h (non-uniform sampling costs nothing in accuracy), and a held input is
// reproduced to the last bit: no round-off creeps into the steady state.
#include <vector>

#include <Eigen/Core>

namespace cablelash {

class SecondOrderFilter {
 public:
  /// At rest (dy/dt = 0) at `initial_output`. zeta > 0 [-], omega > 0 [rad/s];
  /// throws FieldError naming the bad one.
  SecondOrderFilter(double zeta, double omega, double initial_output);

  /// Integrates over `dt_s` > 0 with `input` held constant and returns y at the end.
  double advance(double dt_s, double input);

  /// advance() without its check, for a caller that checked `dt_s` (finite, > 0): the
  /// Compensator's step (no throw, no allocation: fixed-size Eigen).
  double advance_unchecked(double dt_s, double input) noexcept;

  /// Computes the discretization for `dt_s` now (finite, > 0, unchecked), so that steps of
  /// that length cost no matrix exponential later (a fixed sample period).
  void prepare(double dt_s) noexcept { discretize(dt_s); }

  /// At rest at `output` (dy/dt = 0); the discretization is kept.
  void rest_at(double output) noexcept { state_ = Eigen::Vector2d(output, 0.0); }

  [[nodiscard]] double output() const noexcept { return state_(0); }  //!< y
  [[nodiscard]] double rate() const noexcept { return state_(1); }    //!< dy/dt [unit/s]
  /// The last discretization's transition Phi = e^{A h} (identity before any): the numbers
  /// `cablelash export` bakes into the generated C.
  [[nodiscard]] const Eigen::Matrix2d& transition() const noexcept { return phi_; }

 private:
  void discretize(double dt_s) noexcept;

  double zeta_;
  double omega_;
  Eigen::Vector2d state_;
  // The last step's discretization, reused while the step stays the same (to 1e-9
  // relative): uniform logs then cost one matrix exponential in all. (Steps of times
  // t_k = k / rate differ by ~1e-11 relative at t = 60 s; 1e-12 re-discretized them.)
  double cached_dt_ = -1.0;
  Eigen::Matrix2d phi_ = Eigen::Matrix2d::Identity();
};

/// Filters a zero-order-held series: y_0 = u[0] (at rest there) and, for k >= 1, y_k is the
/// output at t_k with u[k-1] held over [t_{k-1}, t_k): the output before u[k] is applied.
/// `t` strictly increasing [s], same length as `u`.
[[nodiscard]] std::vector<double> filter_zero_order_hold(double zeta, double omega,
                                                         const std::vector<double>& t,
                                                         const std::vector<double>& u);

}  // namespace cablelash
