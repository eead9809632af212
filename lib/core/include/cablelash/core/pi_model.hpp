#pragma once
// The classical Prandtl–Ishlinskii model: a linear term, a weighted sum of play operators
// and an offset,
//   u(t) = g v(t) + sum_i w_i F_{r_i}[v](t) + d,
//   F_r[v]: z_k = clamp(z_{k-1}, v_k - r, v_k + r)   (the play, or backlash, operator).
// A backlash B(m, c_r, c_l) is the PI with one operator: r = (c_r - c_l)/2, w = m, g = 0,
// d = -m (c_r + c_l)/2.
//
// Units: r_i and v in the input's unit; w_i and g output unit per input unit; d and u in
// the output's unit.
#include <string>
#include <vector>

#include "cablelash/core/backlash.hpp"
#include "cablelash/core/hysteresis_model.hpp"
#include "cablelash/core/problem.hpp"

namespace cablelash {

struct PiParams {
  std::vector<double> thresholds;  //!< [input unit] r_i >= 0, strictly increasing
  std::vector<double> weights;     //!< [output unit / input unit] w_i >= 0, one per threshold
  double linear_gain = 0.0;        //!< [output unit / input unit] g >= 0
  double offset = 0.0;             //!< [output unit] d

  /// The first bad field ("thresholds", "weights", "linear_gain", "offset", indexed as
  /// "weights[3]"): all finite, at least one operator, same lengths, r_i >= 0 strictly
  /// increasing, 0 <= w_i <= 1e12, 0 <= g <= 1e12, g + sum w_i in [1e-12, 1e12] (the backlash's
  /// bound on m); or nothing.
  [[nodiscard]] CheckResult check() const;
  void validate(const std::string& where = "") const;  //!< throws check()'s problem

  /// The PI with one operator that is `b`, exactly (the closed form above).
  [[nodiscard]] static PiParams from_backlash(const BacklashParams& b);
};

class PiModel final : public HysteresisModel {
 public:
  /// Validates `params` (FieldError naming the field).
  explicit PiModel(PiParams params);

  [[nodiscard]] std::string_view kind() const noexcept override { return "pi"; }
  /// memory = z_i = v0 + s r_i with one s in [-1, 1] chosen so the output is u0 where it
  /// can be (a state the plays can reach: |z_{i+1} - z_i| <= r_{i+1} - r_i).
  [[nodiscard]] HysteresisState start(double v0, double u0) const override;
  double step(HysteresisState& state, double v) const override;
  /// A tight loop over blocks of operators held in registers (no call per operator).
  [[nodiscard]] std::vector<double> apply(const std::vector<double>& v, HysteresisState& state) const override;
  /// The inverse PI operator of the initial loading curve (thresholds r'_j, signed
  /// weights w'_j below), after the first play's exact inverse where g = 0 and r_1 > 0.
  [[nodiscard]] std::vector<double> inverse(const std::vector<double>& u_d, HysteresisState& state) const override;
  /// One sample of inverse(): the command for u_d with `before` the desired output of the
  /// sample before (the direction is taken against it), `state` advanced by it. `z`, `zi`
  /// scratch of inverse_operator().weights.size() doubles each (nothing allocated, nothing
  /// thrown: the Compensator's step).
  double inverse_step(HysteresisState& state, double u_d, double before, double* z, double* zi) const noexcept;
  /// The output of `state` (g v + sum w_i z_i + d): the inverse's "before" at its first sample.
  [[nodiscard]] double output_of(const HysteresisState& state) const noexcept;
  /// start() into an existing state whose memory has at least params().thresholds.size()
  /// values (the first that many are written): no allocation.
  void start_into(HysteresisState& state, double v0, double u0) const noexcept;
  [[nodiscard]] double width_at(double amplitude) const override;
  /// g + sum w_i.
  [[nodiscard]] double slope() const noexcept override;

  [[nodiscard]] const PiParams& params() const noexcept { return p_; }

  /// The inverse operator in closed form. With the operators of positive weight (and g as
  /// an operator of threshold 0) taken as thresholds rho_0 = 0 < rho_1 < ... relative to
  /// the first one (`play` = its threshold when g = 0, else 0), weights c_j and
  /// cumulative slopes a_j = c_0 + ... + c_j:
  ///   r'_j = a_j rho_j - sum_{i<=j} c_i rho_i,   w'_0 = 1/a_0,  w'_j = 1/a_j - 1/a_{j-1},
  /// and y = sum_j w'_j F_{r'_j}[u - d]; v = y where play = 0, else the play's exact
  /// inverse of y (v = y +- play). The inverse's play states are
  /// z'_j = a_j z_j + sum_{i>j} c_i z_i.
  struct InverseOperator {
    double play = 0.0;                 //!< [input unit] threshold of the first play (0 if g > 0)
    std::vector<double> thresholds;    //!< [output unit] r'_j, r'_0 = 0
    std::vector<double> weights;       //!< [input unit / output unit] w'_j (j >= 1 negative)
    std::vector<std::size_t> operators;//!< index into params().thresholds per j >= (g > 0 ? 1 : 0); the
                                       //!< first entry is the linear term (npos) when g > 0
    std::vector<double> slopes;        //!< a_j [output unit / input unit]
  };
  [[nodiscard]] const InverseOperator& inverse_operator() const noexcept { return inv_; }

 private:
  PiParams p_;
  InverseOperator inv_;
};

}  // namespace cablelash
