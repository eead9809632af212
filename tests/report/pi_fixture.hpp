#pragma once
// A Prandtl–Ishlinskii params file as `identify --model auto` writes it (the PI chosen, a
// backlash candidate beside it, each with its numbers) and a log made from that PI by a
// play recursion written here (not the library's), so the report's numbers have a
// reference: the PI's loop is the log's to rounding, the backlash's rms is computed here.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <vector>

#include <nlohmann/json.hpp>

namespace cablelash::test {

struct PiFixture {
  std::filesystem::path params, log;
  std::vector<double> thresholds{0.0, 0.5, 1.0};  //!< [mm]
  std::vector<double> weights{1.0, 2.0, 0.5};     //!< [deg/mm]
  double linear_gain = 0.3, offset = 1.0;         //!< [deg/mm], [deg]
  double backlash_m = 3.8, backlash_c_r = 0.45, backlash_c_l = -0.35;  //!< the other candidate
  double backlash_rms = 0.0;                      //!< [deg] its rms over the log, computed here
};

/// Writes pi.json and log.csv (t [s], v [mm], u [deg]; 2 mm sine about 2 mm at 0.5 Hz, 8 s
/// at 100 Hz) into `dir`.
inline PiFixture write_pi_fixture(const std::filesystem::path& dir) {
  PiFixture f;
  f.params = dir / "pi.json";
  f.log = dir / "log.csv";
  std::vector<double> t, v, u;
  for (int k = 0; k <= 800; ++k) {
    t.push_back(0.01 * k);
    v.push_back(2.0 + 2.0 * std::sin(2.0 * std::numbers::pi * 0.5 * t.back()));
  }
  std::vector<double> z(f.thresholds.size(), v.front());  // every play relaxed at the first input
  for (double x : v) {
    double y = f.linear_gain * x + f.offset;
    for (std::size_t i = 0; i < z.size(); ++i) {
      z[i] = std::clamp(z[i], x - f.thresholds[i], x + f.thresholds[i]);
      y += f.weights[i] * z[i];
    }
    u.push_back(y);
  }
  std::ofstream csv(f.log);
  csv.precision(17);
  csv << "t,v,u\n";
  for (std::size_t k = 0; k < t.size(); ++k) csv << t[k] << "," << v[k] << "," << u[k] << "\n";
  // The backlash candidate from the log's first output (clamped into its band), as validate does.
  double b = std::clamp(u.front(), f.backlash_m * (v.front() - f.backlash_c_r), f.backlash_m * (v.front() - f.backlash_c_l));
  double ss = 0.0;
  for (std::size_t k = 0; k < v.size(); ++k) {
    b = std::clamp(b, f.backlash_m * (v[k] - f.backlash_c_r), f.backlash_m * (v[k] - f.backlash_c_l));
    ss += (b - u[k]) * (b - u[k]);
  }
  f.backlash_rms = std::sqrt(ss / static_cast<double>(v.size()));
  const nlohmann::json pi = {{"model", "pi"}, {"thresholds", f.thresholds}, {"weights", f.weights},
                             {"linear_gain", f.linear_gain}, {"offset", f.offset}};
  const nlohmann::json backlash = {{"model", "backlash"}, {"m", f.backlash_m}, {"c_r", f.backlash_c_r},
                                   {"c_l", f.backlash_c_l}};
  nlohmann::json doc = pi;
  doc["schema_version"] = 1;
  doc["units"] = {{"input", "mm"}, {"output", "deg"}};
  doc["standard_errors"] = {{"weights", {0.01, 0.02, 0.03}}, {"linear_gain", 0.004}, {"offset", 0.005}};
  doc["method"] = "nnls";
  doc["fit"] = {{"rms_simulation", 0.11}, {"rms_held_out", 0.13}, {"active_operators", 3}, {"unit", "deg"}};
  doc["inputs"] = {{"file", "log.csv"}, {"columns", {{"time", "t"}, {"input", "v"}, {"output", "u"}}},
                   {"units", {{"time", "s"}, {"input", "mm"}, {"output", "deg"}}}};
  doc["options"] = {{"model", "auto"}, {"operators", 3}, {"thresholds", "given"}};
  doc["model_selection"] = {
      {"holdout", 0.3}, {"fit_samples", 561}, {"held_out_samples", 240}, {"split_time_s", 5.6},
      {"candidates", {{{"model", "backlash"}, {"label", "backlash (batch)"}, {"rms_fit", 0.91}, {"rms_held_out", 0.97},
                       {"parameters", backlash}},
                      {{"model", "pi"}, {"label", "pi (3 operators)"}, {"rms_fit", 0.11}, {"rms_held_out", 0.13},
                       {"parameters", pi}}}},
      {"chosen", "pi"}, {"rule", "lowest rms on the held-out part"}};
  std::ofstream(f.params) << doc.dump(2) << "\n";
  return f;
}

}  // namespace cablelash::test
