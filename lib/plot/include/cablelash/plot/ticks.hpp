#pragma once
// Axis ranges and tick values a reader can read: steps of 1, 2, 2.5 or 5 times a power
// of ten, labels with exactly the decimals the step needs ("0.3", never
// "0.30000000000000004"), decades (with 2 and 5 between when the range is short) on
// log axes.
#include <string>
#include <vector>

namespace cablelash::plot {

struct Tick {
  double value = 0.0;
  std::string label;   //!< empty for minor ticks
  bool major = true;
};

/// The step nearest (on a log scale) to `target` intervals over [lo, hi]: 1, 2, 2.5 or 5 × 10^k.
[[nodiscard]] double nice_step(double lo, double hi, int target);

/// Ticks at multiples of nice_step inside [lo, hi] (lo < hi, both finite).
[[nodiscard]] std::vector<Tick> linear_ticks(double lo, double hi, int target);

/// Ticks at decades (and 2, 5 × decade when [lo, hi] spans under 2 decades; minor ticks
/// at the other multiples). 0 < lo < hi.
[[nodiscard]] std::vector<Tick> log_ticks(double lo, double hi);

/// `value` written with the decimals `step` needs: (0.30000000000000004, 0.1) -> "0.3";
/// scientific ("1.5e-06") when tiny or huge; never "-0".
[[nodiscard]] std::string tick_label(double value, double step);

/// The range an axis shows for data whose finite min and max are lo and hi (lo > hi or
/// non-finite when there are none): padded by `padding` of the span each side; a
/// constant gets ±10 % of its value (±1 at zero; half a decade each side on a log axis);
/// no data gives [0, 1] ([1, 10] on a log axis).
struct Range {
  double lo = 0.0, hi = 1.0;
};
[[nodiscard]] Range auto_range(double lo, double hi, bool log, double padding);

}  // namespace cablelash::plot
