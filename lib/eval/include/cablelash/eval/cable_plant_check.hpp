#pragma once
// Whether the scenario's cable plant describes an identified backlash (issue 15, item 6):
// `--plant cable` under params of another device proves nothing about them, so evaluate
// and sweep compare the two backlashes before the run (docs/plant.md, "The cable plant's
// own backlash").
#include <string>

#include <nlohmann/json.hpp>

#include "cablelash/core/backlash.hpp"
#include "cablelash/io/params_io.hpp"
#include "cablelash/plant/cable_plant.hpp"

namespace cablelash {

inline constexpr double kCableSlopeTolerance = 0.10;  //!< [-] |m - m_cable| / m_cable allowed
inline constexpr double kCableWidthTolerance = 0.25;  //!< [-] |width - width_cable| / width_cable allowed

/// The identified model beside the cable plant's own backlash (cable_backlash_deg): a
/// backlash's m and c_r - c_l, a PI's slope on a long stroke and its loop's width at the
/// run's amplitude (HysteresisModel::slope, width_at).
struct CablePlantCheck {
  std::string kind = "backlash";     //!< the params' model kind
  double slope = 1.0;                //!< [output / input unit] m, or a PI's slope()
  double width = 0.0;                //!< [input unit] c_r - c_l, or a PI's width_at(amplitude)
  double amplitude = 0.0;            //!< [input unit] where a PI's width was taken (0 for a backlash)
  std::string input_unit = "deg";    //!< the params' input unit
  std::string output_unit = "deg";   //!< the params' output unit
  BacklashParams cable;              //!< the cable's B [deg/deg, deg]
  /// The cable's B with its pretension relaxed (cable_backlash_relaxed_deg): a
  /// viscoelastic cable's band moves from `cable` to this one along a run.
  BacklashParams cable_relaxed;
  bool viscoelastic = false;         //!< the scenario's cable relaxes (its band is a range)
  double slope_difference = 0.0;     //!< [-] |slope - m_cable| / m_cable
  /// [-] |width - width_cable| / width_cable; for a viscoelastic cable, 0 inside the range
  /// [relaxed width, start width], else the distance to its nearer end over that end.
  double width_difference = 0.0;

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

/// `amplitude` [input unit]: the run's input amplitude, where a PI's loop width is taken
/// (unused for a backlash).
[[nodiscard]] CablePlantCheck check_cable_plant(const ModelFile& params, double amplitude,
                                                const CablePlantParams& plant);

/// {"params": {kind, m or slope, width, units}, "cable": {...}, "slope_difference",
///  "width_difference", "limits", "units_match", "matches"} for the metrics and the summary.
[[nodiscard]] nlohmann::json to_json(const CablePlantCheck& check);

}  // namespace cablelash
