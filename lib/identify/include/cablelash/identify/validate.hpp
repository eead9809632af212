#pragma once
// Scoring an identified model on a log: the model simulated over the log's input from the
// log's own first output, against the measured output, over the whole log and per cycle
// of the input; and what the input is (its dominant frequency and amplitude), for the
// summaries. The model is the params file's: `simulate_params` is the one place that
// knows how a file's model runs.
#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cablelash/io/params_io.hpp"

namespace cablelash {

/// The input's dominant cycle, from its minima (turning points confirmed by a rise of a
/// tenth of the amplitude, so that noise makes no cycle).
struct InputCycles {
  double centre = 0.0;            //!< [input unit] middle of the 1..99 % range
  double amplitude = 0.0;         //!< [input unit] half the 1..99 % range
  double frequency_hz = 0.0;      //!< [Hz] whole cycles over their time; 0 with fewer than two minima
  std::vector<double> minima_s;   //!< [s] times of the input's minima, the cycles' boundaries
};

/// The cycles of `v` over `t` (equal lengths, at least one sample).
[[nodiscard]] InputCycles input_cycles(const std::vector<double>& t, const std::vector<double>& v);

/// One cycle's error: from one minimum of the input to the next (the part before the first
/// and after the last minimum are partial cycles, `whole` false).
struct CycleScore {
  std::size_t index = 0;    //!< [-] 0 = the part before the first crossing
  double t_start = 0.0;     //!< [s] first sample
  double t_end = 0.0;       //!< [s] last sample
  std::size_t samples = 0;  //!< [-]
  double rms = 0.0;         //!< [output unit] rms of simulated - measured
  double max = 0.0;         //!< [output unit] largest |simulated - measured|
  bool whole = false;       //!< a cycle from minimum to minimum
};

/// A model's error on a log.
struct ValidationScore {
  std::size_t samples = 0;      //!< [-]
  double duration_s = 0.0;      //!< [s] last time - first time
  double initial_output = 0.0;  //!< [output unit] the log's first output, the simulation's start
  double rms = 0.0;             //!< [output unit] rms of simulated - measured, all samples
  double max = 0.0;             //!< [output unit] largest |simulated - measured|
  double rms_linear = 0.0;      //!< [output unit] rms of the best constant-gain line fitted on these samples
  InputCycles input;            //!< the input's cycles
  std::vector<CycleScore> cycles;
};

/// The file's model over `v` from the output `u0` (the backlash: u0 clamped into the band at
/// v[0]). The one place that knows how a params file's model runs.
[[nodiscard]] std::vector<double> simulate_params(const ParamsFile& params, const std::vector<double>& v, double u0);

/// Scores `model` on the log t [s], v [input unit], u [output unit] (equal lengths, >= 2
/// samples): model.apply_from(v, u[0]), the errors, the line, the cycles.
[[nodiscard]] ValidationScore score_model(const HysteresisModel& model, const std::vector<double>& t,
                                          const std::vector<double>& v, const std::vector<double>& u);

/// score_model of the file's backlash.
[[nodiscard]] ValidationScore score_params(const ParamsFile& params, const std::vector<double>& t,
                                           const std::vector<double>& v, const std::vector<double>& u);

/// The score as JSON (units named with `output_unit`); cycles as an array of objects.
[[nodiscard]] nlohmann::json score_to_json(const ValidationScore& score, const std::string& input_unit,
                                           const std::string& output_unit);

/// A CSV field: quoted when it holds a comma, quote, newline or leading/trailing space.
[[nodiscard]] std::string csv_field(const std::string& text);

}  // namespace cablelash
