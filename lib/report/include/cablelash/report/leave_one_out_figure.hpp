#pragma once
// `plot leave-one-out LOO.json`: the JSON of `validate --leave-one-out` as a figure, one bar
// per log left out (its rms scored by the fit of the others), with the two parts of it
// marked: |mean| (the offset left) and the rms about the mean (the shape); the mean rms of
// all logs as a dashed line.
#include <string>
#include <vector>

#include "cablelash/plot/figure.hpp"

namespace cablelash {

struct LeaveOneOutInput {
  std::string path;
  std::string model, offset, unit = "deg";
  std::vector<std::string> logs;               //!< the file stems
  std::vector<double> rms, mean, about_mean;   //!< [unit] per log
  double mean_rms = 0.0, worst_rms = 0.0;      //!< [unit]
};

/// Reads validate --leave-one-out's JSON; DataError naming the file and the key that is
/// missing or not a number (a `validate --cross` or `--params` JSON: "leave_one_out" missing).
[[nodiscard]] LeaveOneOutInput read_leave_one_out_input(const std::string& path);

[[nodiscard]] plot::Figure leave_one_out_figure(const LeaveOneOutInput& input);

}  // namespace cablelash
