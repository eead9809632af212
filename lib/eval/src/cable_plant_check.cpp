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

CablePlantCheck check_cable_plant(const ModelFile& params, double amplitude, const CablePlantParams& plant) {
  CablePlantCheck c;
  c.kind = std::string(params.kind());
  c.input_unit = params.input_unit;
  c.output_unit = params.output_unit;
  if (const BacklashParams* b = params.backlash()) {
    c.slope = b->m;
    c.width = b->width();
  } else {
    const auto model = params.at_zero_rate();  // slope and width at zero rate: any sample period
    c.slope = model->slope();
    c.amplitude = amplitude;
    c.width = model->width_at(amplitude);
  }
  c.cable = cable_backlash_deg(plant);
  c.cable_relaxed = cable_backlash_relaxed_deg(plant);
  c.viscoelastic = plant.viscoelastic();
  c.slope_difference = std::abs(c.slope - c.cable.m) / c.cable.m;
  c.width_difference = std::abs(c.width - c.cable.width()) / c.cable.width();
  // A relaxing cable's band is every width from the start's to the relaxed one's (the
  // polymer log's identified 23.8 deg against 39.0 at its start: measured in docs/plant.md).
  if (c.viscoelastic) {
    const double lo = c.cable_relaxed.width(), hi = c.cable.width();
    c.width_difference = c.width < lo ? (lo - c.width) / lo : c.width > hi ? (c.width - hi) / hi : 0.0;
  }
  return c;
}

std::string CablePlantCheck::describe() const {
  const bool pi = kind != "backlash";
  std::string s = "the cable's m " + format_significant(cable.m, 4) + " deg/deg, c_r - c_l " +
                  format_significant(cable.width(), 4) + " deg" +
                  (viscoelastic ? " at the start, " + format_significant(cable_relaxed.width(), 4) + " relaxed" : "") +
                  "; the params' " + (pi ? "slope " : "m ") +
                  format_significant(slope, 4) + " " + output_unit + "/" + input_unit + ", " +
                  (pi ? "loop width " : "c_r - c_l ") + format_significant(width, 4) + " " + input_unit +
                  (pi ? " at +-" + format_significant(amplitude, 3) + " " + input_unit : "");
  if (!units_match()) return s + " (not the cable's degrees)";
  return s + ": m off by " + percent(slope_difference) + " (limit " + percent(kCableSlopeTolerance) +
         "), the width by " + percent(width_difference) + " (limit " + percent(kCableWidthTolerance) + ")";
}

nlohmann::json to_json(const CablePlantCheck& c) {
  nlohmann::json params = {{"kind", c.kind}, {c.kind == "backlash" ? "m" : "slope", c.slope}, {"width", c.width},
                           {"units", {{"slope", c.output_unit + "/" + c.input_unit}, {"width", c.input_unit}}}};
  if (c.kind != "backlash") params["amplitude"] = c.amplitude;
  nlohmann::json doc = {{"params", params},
          {"cable", backlash_json(c.cable, "deg", "deg")},
          {"cable_source", "closed form from the scenario's plant (docs/plant.md)"},
          {"slope_difference", c.slope_difference},
          {"width_difference", c.width_difference},
          {"limits", {{"slope_difference", kCableSlopeTolerance}, {"width_difference", kCableWidthTolerance}}},
          {"units_match", c.units_match()},
          {"matches", c.matches()}};
  if (c.viscoelastic) doc["cable_relaxed"] = backlash_json(c.cable_relaxed, "deg", "deg");
  return doc;
}

}  // namespace cablelash
