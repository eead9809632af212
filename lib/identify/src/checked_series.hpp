#pragma once
// Internal to cablelash::identify: stages on series their caller has already checked
// (equal lengths, finite values, time strictly increasing), so a 10^7-sample log is not
// checked again at every stage (issue 17, speed). The public calls check, then call these.
#include <span>

#include "cablelash/identify/identify.hpp"
#include "cablelash/identify/moving.hpp"

namespace cablelash::detail {

/// detect_moving on t, u that passed check_series' rules; only the sample count (>= 3)
/// is checked, with detect_moving's message.
[[nodiscard]] MovingDetection detect_moving_checked(std::span<const double> t, std::span<const double> u,
                                                    const MovingOptions& options, MovingRates rates);

/// identify_batch on t, v, u that passed check_lengths' rules (a log read by the CSV
/// reader, which refuses NaN and infinity, with its time checked by require_increasing).
[[nodiscard]] IdentificationResult identify_batch_checked(std::span<const double> t, std::span<const double> v,
                                                          std::span<const double> u, const BatchOptions& options);

}  // namespace cablelash::detail
