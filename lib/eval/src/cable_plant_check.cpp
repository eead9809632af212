// The comparison of cable_plant_check.hpp.
#include "cablelash/eval/cable_plant_check.hpp"

#include <cmath>

#include "cablelash/core/format.hpp"
#include "cablelash/plant/cable_backlash.hpp"

namespace cablelash {

namespace {

std::string percent(double fraction) { return format_significant(100.0 * fraction, 3) + " %"; }

nlohmann::json backlash_json(const BacklashParams& b, const std::string& iu, const std::string& ou) {
  return {{"m", b.m}, {"c_r", b.c_r}, {"c_l", b.c_l}, {"width", b.width()},
          {"units", {{"m", ou + "/" + iu}, {"c_r", iu}, {"c_l", iu}, {"width", iu}}}};
}

}  // namespace

CablePlantCheck check_cable_plant(const BacklashParams& params, const std::string& input_unit,
                                  const std::string& output_unit, const CablePlantParams& plant) {
  CablePlantCheck c;
  c.params = params;
  c.input_unit = input_unit;
  c.output_unit = output_unit;
  c.cable = cable_backlash_deg(plant);
  c.slope_difference = std::abs(params.m - c.cable.m) / c.cable.m;
  c.width_difference = std::abs(params.width() - c.cable.width()) / c.cable.width();
  return c;
}

std::string CablePlantCheck::describe() const {
  const std::string s = "the cable's m " + format_significant(cable.m, 4) + " deg/deg, c_r - c_l " +
                        format_significant(cable.width(), 4) + " deg; the params' m " +
                        format_significant(params.m, 4) + " " + output_unit + "/" + input_unit + ", c_r - c_l " +
                        format_significant(params.width(), 4) + " " + input_unit;
  if (!units_match()) return s + " (not the cable's degrees)";
  return s + ": m off by " + percent(slope_difference) + " (limit " + percent(kCableSlopeTolerance) +
         "), the width by " + percent(width_difference) + " (limit " + percent(kCableWidthTolerance) + ")";
}

nlohmann::json to_json(const CablePlantCheck& c) {
  return {{"params", backlash_json(c.params, c.input_unit, c.output_unit)},
          {"cable", backlash_json(c.cable, "deg", "deg")},
          {"cable_source", "closed form from the scenario's plant (docs/plant.md)"},
          {"slope_difference", c.slope_difference},
          {"width_difference", c.width_difference},
          {"limits", {{"slope_difference", kCableSlopeTolerance}, {"width_difference", kCableWidthTolerance}}},
          {"units_match", c.units_match()},
          {"matches", c.matches()}};
}

}  // namespace cablelash
