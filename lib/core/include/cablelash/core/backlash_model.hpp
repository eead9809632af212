#pragma once
// The paper's backlash B(m, c_r, c_l) as a HysteresisModel: the same arithmetic as
// Backlash::step and apply_backlash, to the bit.
#include "cablelash/core/backlash.hpp"
#include "cablelash/core/hysteresis_model.hpp"

namespace cablelash {

class BacklashModel final : public HysteresisModel {
 public:
  /// Validates `params` (FieldError naming the field).
  explicit BacklashModel(const BacklashParams& params);

  [[nodiscard]] std::string_view kind() const noexcept override { return "backlash"; }
  /// memory = {u}: u0 clamped into the band at v0, as apply_backlash's first sample does.
  [[nodiscard]] HysteresisState start(double v0, double u0) const override;
  double step(HysteresisState& state, double v) const override;
  [[nodiscard]] std::vector<double> apply(const std::vector<double>& v, HysteresisState& state) const override;
  /// Tao–Kokotovic: v = u_d / m + c_r rising, + c_l falling, the last v clamped into the band when still.
  [[nodiscard]] std::vector<double> inverse(const std::vector<double>& u_d, HysteresisState& state) const override;
  [[nodiscard]] double width_at(double /*amplitude*/) const override { return p_.width(); }
  [[nodiscard]] double slope() const noexcept override { return p_.m; }

  [[nodiscard]] const BacklashParams& params() const noexcept { return p_; }

 private:
  BacklashParams p_;
};

}  // namespace cablelash
