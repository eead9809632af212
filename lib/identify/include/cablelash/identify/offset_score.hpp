#pragma once
// `validate --offset fixed|first:SECONDS|track[:SECONDS]`: how a model's output is scored
// when the device's rest angle moves between runs (the catheter's does by degrees,
// docs/models.md). The model is simulated as today (from the log's first output); an
// offset o_k is added to its output y_k before the error e_k = y_k + o_k - u_k is taken:
//   fixed           o_k = 0: the file's own offset (today's score), every sample scored;
//   first:S         o_k = mean of (u - y) over the first S seconds (a calibration at the
//                   session's start), scored after them;
//   track[:S]       o_k = mean of (u_j - y_j) over the samples with t_k - S <= t_j < t_k
//                   (causal: past samples only), S one period of the input's dominant
//                   frequency unless given; scored from t_0 + S on.
// Every score reports its mean error (the offset left) and its rms about that mean (the
// shape), so a user sees which of the two they have.
#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace cablelash {

struct OffsetMode {
  enum class Kind { fixed, first, track };
  Kind kind = Kind::fixed;
  double seconds = 0.0;        //!< [s] first: the calibration; track: the window (0 = one input period)
  bool seconds_given = false;

  /// "fixed", "first:S", "track", "track:S" (S finite, > 0); FieldError (field "offset").
  [[nodiscard]] static OffsetMode parse(const std::string& spec);
  [[nodiscard]] std::string describe() const;
};

struct OffsetScore {
  std::string mode;             //!< describe() of the mode used
  double window_s = 0.0;        //!< [s] first: the calibration; track: the window used; fixed: 0
  double scored_from_s = 0.0;   //!< [s] the first scored sample's time
  std::size_t samples = 0;      //!< [-] scored
  double rms = 0.0;             //!< [output unit] of e over the scored samples
  double mean = 0.0;            //!< [output unit] mean of e (the offset error)
  double rms_about_mean = 0.0;  //!< [output unit] rms of e - mean (the shape error)
  double max = 0.0;             //!< [output unit] largest |e|
};

/// Scores the simulated `y` against `u` over times `t` (equal lengths, >= 2) in `mode`.
/// `input_frequency_hz` is the input's dominant frequency (track's default window: its
/// period). DataError naming the mode where nothing is left to score or the window cannot
/// be known (no dominant frequency: give track:SECONDS).
[[nodiscard]] OffsetScore score_offset(const std::vector<double>& t, const std::vector<double>& y,
                                       const std::vector<double>& u, const OffsetMode& mode,
                                       double input_frequency_hz);

[[nodiscard]] nlohmann::json offset_score_to_json(const OffsetScore& score, const std::string& output_unit);

}  // namespace cablelash
