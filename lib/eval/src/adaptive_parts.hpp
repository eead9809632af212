#pragma once
// What the adaptive loop's parts (adaptive_*.hpp, internal to lib/eval) share.
#include <limits>
#include <numbers>

namespace cablelash::adaptive_detail {

inline constexpr double kDeg = 180.0 / std::numbers::pi;  // [deg/rad]
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace cablelash::adaptive_detail
