#pragma once
// `evaluate`'s adaptive options: online RLS in the loop (--adaptive rls), its initial
// estimate, forgetting and update rate, the drifting backlash plant, the per-cycle errors.
#include <charconv>
#include <optional>
#include <variant>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/eval/adaptive.hpp"
#include "cablelash/io/params_io.hpp"
#include "validators.hpp"

namespace cablelash::cli {

struct AdaptiveArgs {
  std::string mode = "none";
  AdaptiveOptions options;
  std::string initial_params;
  std::string initial_guess;
  std::string estimates;
  std::string drift = "none";
  double drift_reference_s = 0.0;
  std::optional<double> cycle_s;

  /// The adaptive loop is needed (RLS, or a drifting plant).
  [[nodiscard]] bool needed() const { return mode == "rls" || drift != "none"; }
};

/// The options `evaluate` and `sweep` share (the forgetting factor is one value for
/// evaluate, the λ axis for sweep; each adds its own).
inline void add_adaptive_loop_options(CLI::App* cmd, AdaptiveArgs& a) {
  cmd->add_option("--adaptive", a.mode, "none (the fixed inverse of --params) | rls (online RLS updates the "
                                        "inverse's m, c_r, c_l, or a PI's weights, g, d, from the quantized encoders)")
      ->check(CLI::IsMember({"none", "rls"}))->capture_default_str();
  auto* file = cmd->add_option("--initial-params", a.initial_params, "rls: initial estimate from a params JSON "
                                                                     "(default: --params; a PI: of the same thresholds)");
  auto* guess = cmd->add_option("--initial-guess", a.initial_guess, "rls: initial estimate m,c_r,c_l [-, deg, deg]");
  file->excludes(guess);
  guess->excludes(file);
  cmd->add_option("--update-rate", a.options.update_rate_hz, "rls: estimates offered to the inverse per second [Hz]")
      ->check(positive())->capture_default_str();
  cmd->add_option("--drift", a.drift, "backlash plant: none | relaxation (the plant's backlash shrinks with the "
                                      "scenario's relaxing pretension, visco_alpha / visco_tau)")
      ->check(CLI::IsMember({"none", "relaxation"}))->capture_default_str();
  cmd->add_option("--drift-reference", a.drift_reference_s, "relaxation: time at which the plant's backlash is "
                                                            "--params' [s]")->check(non_negative())
      ->capture_default_str();
}

inline void add_adaptive_options(CLI::App* cmd, AdaptiveArgs& a) {
  add_adaptive_loop_options(cmd, a);
  cmd->add_option("--forgetting", a.options.forgetting, "rls: forgetting factor per update, in (0, 1]")
      ->check(in_range(1e-6, 1.0))->capture_default_str();
  cmd->add_option("--estimates", a.estimates, "rls: estimates over time CSV (default: <output>.estimates.csv)");
  cmd->add_option("--cycle", a.cycle_s, "maximum error per cycle of this period in the metrics [s]")->check(positive());
}

/// "m,c_r,c_l" -> params; UsageError naming the option otherwise.
inline BacklashParams parse_initial_guess(const std::string& text) {
  std::vector<double> x;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string part = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    double value = 0.0;
    const auto r = std::from_chars(part.data(), part.data() + part.size(), value);
    if (part.empty() || r.ec != std::errc() || r.ptr != part.data() + part.size())
      throw UsageError("--initial-guess: '" + part + "' is not a number (expected m,c_r,c_l)");
    x.push_back(value);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (x.size() != 3) throw UsageError("--initial-guess: expected 3 numbers m,c_r,c_l, got " + std::to_string(x.size()));
  const BacklashParams p{x[0], x[1], x[2]};
  try {
    p.validate();
  } catch (const DataError& e) {
    throw UsageError(std::string("--initial-guess: ") + e.what());
  }
  return p;
}

/// The plant's drift (--drift), for `scenario`; DataError when it does not relax.
inline BacklashDrift resolve_drift(const AdaptiveArgs& a, const Scenario& scenario, PlantKind plant) {
  if (a.drift == "none") return {};
  if (plant != PlantKind::backlash)
    throw UsageError("--drift: the cable plant relaxes by its own physics; --drift is for --plant backlash");
  const BacklashDrift drift = BacklashDrift::relaxation_of(scenario.plant, a.drift_reference_s);
  if (drift.kind == BacklashDrift::Kind::none)
    throw DataError("--drift relaxation: scenario " + scenario.name +
                    " does not relax (plant.visco_alpha and plant.visco_tau must be > 0)");
  return drift;
}

/// The options resolved against the loop's inputs (the default estimate is `params`, or
/// the PI `inverse_pi` of a PI params file: RLS then estimates its weights, gain, offset).
inline AdaptiveOptions resolve_adaptive(const AdaptiveArgs& a, const BacklashParams& params,
                                        const std::optional<PiParams>& inverse_pi = std::nullopt) {
  AdaptiveOptions o = a.options;
  o.rls = a.mode == "rls";
  o.initial = params;
  if (inverse_pi) {
    if (!a.initial_guess.empty())
      throw UsageError("--initial-guess: m,c_r,c_l is a backlash's; the inverse is a PI (--params): give "
                       "--initial-params of a PI with its thresholds");
    o.initial_pi = *inverse_pi;
    if (!a.initial_params.empty()) {
      const ModelFile f = read_model_file(a.initial_params);
      if (f.input_unit != "deg" || f.output_unit != "deg")
        throw DataError(a.initial_params + ": units: the closed loop works in degrees, the file is in " + f.input_unit +
                        " / " + f.output_unit);
      const auto* pi = std::get_if<PiParams>(&f.params);
      if (pi == nullptr)
        throw DataError(a.initial_params + ": model: a backlash; the inverse is a PI (--params): give a PI's file");
      if (pi->thresholds != inverse_pi->thresholds)
        throw DataError(a.initial_params + ": thresholds: differ from --params' (RLS keeps the inverse's thresholds)");
      o.initial_pi = *pi;
    }
    return o;
  }
  if (!a.initial_params.empty()) {
    const ParamsFile f = read_params_file(a.initial_params);
    if (f.input_unit != "deg" || f.output_unit != "deg")
      throw DataError(a.initial_params + ": units: the closed loop works in degrees, the file is in " + f.input_unit +
                      " / " + f.output_unit);
    o.initial = f.params;
  }
  if (!a.initial_guess.empty()) o.initial = parse_initial_guess(a.initial_guess);
  return o;
}

}  // namespace cablelash::cli
