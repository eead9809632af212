#pragma once
// The pieces export_c.cpp assembles: C literals that round-trip, and the model-specific
// state, reset and step bodies (export_c_models.cpp). Internal to lib/io.
#include <string>
#include <vector>

#include "cablelash/core/compensator.hpp"
#include "cablelash/core/rate_pi_model.hpp"
#include "cablelash/io/export_c.hpp"

namespace cablelash::export_c {

/// What a model contributes to the generated pair.
struct ModelCode {
  std::string state_fields;  //!< the members of PREFIX_state (indented, one per line)
  std::string constants;     //!< static const definitions of the source
  std::string reset_body;    //!< the body of PREFIX_reset(s, u_d0, side)
  std::string step_body;     //!< the body of PREFIX_step(s, u_d), returning the command
  std::string description;   //!< "backlash m 1, c_r 2 deg, c_l -2 deg" for the comment
  bool needs_libm = false;   //!< zhou's tanh
};

/// Formatting of numbers as the precision's C literals.
class Literals {
 public:
  explicit Literals(ExportPrecision p) : p_(p) {}
  /// A hex float literal that is x exactly (double), or x rounded to float with an `f`.
  [[nodiscard]] std::string operator()(double x) const;
  /// "{a, b, c}" of literals.
  [[nodiscard]] std::string array(const std::vector<double>& xs) const;
  [[nodiscard]] const char* real() const { return "real_t"; }
  [[nodiscard]] bool single() const { return p_ == ExportPrecision::float32; }

 private:
  ExportPrecision p_;
};

// `comp` is the Compensator of the same model and settings at the period `h`: the
// coefficients it computed at construction (the filter's transition, the PI's inverse
// operator, the rate PI's window) are the ones baked in, one computation for both.

/// The backlash's none, exact, zhou and smooth inverses at period `h` [s].
[[nodiscard]] ModelCode backlash_code(const BacklashParams& b, const ModelFile& file, const InverseOptions& o, double h,
                                      const Compensator& comp, const Literals& lit);

/// The classical PI's none, exact and smooth inverses at period `h` [s].
[[nodiscard]] ModelCode pi_code(const PiParams& p, const ModelFile& file, const InverseOptions& o, double h,
                                const Compensator& comp, const Literals& lit);

/// The advance of the smooth filter (x0 = y, x1 = dy/dt) over one period with `input` held.
[[nodiscard]] std::string filter_advance(const std::string& input);

/// The rate-dependent PI's none, exact and smooth inverses at period `h` [s], the thresholds'
/// rate from `rate_from` (export_c_rate_pi.cpp).
[[nodiscard]] ModelCode rate_pi_code(const RatePiParams& p, const ModelFile& file, const InverseOptions& o, double h,
                                     RateSource rate_from, const Compensator& comp, const Literals& lit);

// Shared by the emitters.
[[nodiscard]] std::string indented(std::string text);  //!< four more spaces on every line
[[nodiscard]] std::string constant(const Literals& lit, const char* name, double x);  //!< static const real_t NAME = x;
/// PHI00..PHI11: the Compensator's transition e^{A h} for its fixed period.
[[nodiscard]] std::string filter_constants(const InverseOptions& o, const Compensator& comp, const Literals& lit);
/// PREFIX_reset's body for a PI (pi_inverse_start); with the output before the first sample
/// in s->prev (the classical PI's exact inverse compares u_d[0] with it).
[[nodiscard]] std::string pi_start_reset(bool with_before);
/// The smooth inverse's end of PREFIX_step for a PI whose first play is `first_play`.
[[nodiscard]] std::string pi_smooth_tail(std::size_t first_play);
extern const char* kPiSmoothFields;  //!< the state fields pi_smooth_tail uses
extern const char* kPiSmoothReset;   //!< their reset

}  // namespace cablelash::export_c
