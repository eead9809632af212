// The adaptive request resolved against the loop's inputs: the initial estimate, the drift.
#include "cablelash/eval/adaptive_request.hpp"

#include <charconv>
#include <string>
#include <variant>
#include <vector>

#include "cablelash/core/error.hpp"
#include "cablelash/io/params_io.hpp"

namespace cablelash {

/// "m,c_r,c_l" -> params; UsageError naming the option otherwise.
BacklashParams parse_initial_guess(const std::string& text) {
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
BacklashDrift resolve_drift(const AdaptiveRequest& a, const Scenario& scenario, PlantKind plant) {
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
AdaptiveOptions resolve_adaptive(const AdaptiveRequest& a, const BacklashParams& params,
                                 const std::optional<PiParams>& inverse_pi) {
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
      if (const auto* rate = std::get_if<RatePiParams>(&f.params)) pi = &rate->pi;  // its weights; the inverse's rate kept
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

}  // namespace cablelash
