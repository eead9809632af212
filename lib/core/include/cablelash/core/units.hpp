#pragma once
// Angle units. The model works in radians (SI); files and the command line speak degrees
// unless told otherwise. The one conversion constant of the project.
#include <numbers>
#include <string>

namespace cablelash {

/// [rad/deg] radians in one degree.
inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;

/// [deg] -> [rad].
[[nodiscard]] constexpr double deg_to_rad(double deg) noexcept { return deg * kRadPerDeg; }
/// [rad] -> [deg].
[[nodiscard]] constexpr double rad_to_deg(double rad) noexcept { return rad / kRadPerDeg; }

/// The angle unit of files and command lines.
enum class AngleUnit { deg, rad };

/// "deg" / "rad".
[[nodiscard]] inline std::string to_string(AngleUnit unit) { return unit == AngleUnit::rad ? "rad" : "deg"; }

/// [rad] per one `unit`.
[[nodiscard]] constexpr double radians_per(AngleUnit unit) noexcept {
  return unit == AngleUnit::rad ? 1.0 : kRadPerDeg;
}

}  // namespace cablelash
