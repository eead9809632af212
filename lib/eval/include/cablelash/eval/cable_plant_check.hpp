#pragma once
// Whether the scenario's cable plant describes an identified backlash (issue 15, item 6):
// `--plant cable` under params of another device proves nothing about them, so evaluate
// and sweep compare the two backlashes before the run (docs/plant.md, "The cable plant's
// own backlash").
#include <string>

#include <nlohmann/json.hpp>

#include "cablelash/core/backlash.hpp"
#include "cablelash/plant/cable_plant.hpp"

namespace cablelash {

inline constexpr double kCableSlopeTolerance = 0.10;  //!< [-] |m - m_cable| / m_cable allowed
inline constexpr double kCableWidthTolerance = 0.25;  //!< [-] |width - width_cable| / width_cable allowed

/// The identified backlash beside the cable plant's own (cable_backlash_deg).
struct CablePlantCheck {
  BacklashParams params;             //!< the params' B, in their units
  std::string input_unit = "deg";    //!< the params' input unit
  std::string output_unit = "deg";   //!< the params' output unit
  BacklashParams cable;              //!< the cable's B [deg/deg, deg]
  double slope_difference = 0.0;     //!< [-] |m - m_cable| / m_cable
  double width_difference = 0.0;     //!< [-] |width - width_cable| / width_cable

  /// The cable works in degrees of motor and output angle: params in other units are not
  /// its backlash whatever their numbers.
  [[nodiscard]] bool units_match() const noexcept { return input_unit == "deg" && output_unit == "deg"; }
  [[nodiscard]] bool matches() const noexcept {
    return units_match() && slope_difference <= kCableSlopeTolerance && width_difference <= kCableWidthTolerance;
  }
  /// "the cable's m 1 deg/deg, c_r - c_l 3.831 deg; the params' m 1.815 deg/deg, c_r - c_l
  /// 3.78 deg: m off by 81.5 % (limit 10 %), the width by 1.34 % (limit 25 %)".
  [[nodiscard]] std::string describe() const;
};

[[nodiscard]] CablePlantCheck check_cable_plant(const BacklashParams& params, const std::string& input_unit,
                                                const std::string& output_unit, const CablePlantParams& plant);

/// {"params": {m, c_r, c_l, width, units}, "cable": {...}, "slope_difference", "width_difference",
///  "limits", "units_match", "matches"} for the metrics and the summary.
[[nodiscard]] nlohmann::json to_json(const CablePlantCheck& check);

}  // namespace cablelash
