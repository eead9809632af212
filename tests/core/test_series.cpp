#include "cablelash/core/series.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "cablelash/core/error.hpp"

using namespace cablelash;

TEST(Series, AcceptsEqualLengthsAndStrictlyIncreasingTime) {
  const std::vector<double> t{0.0, 0.5, 2.0}, u{1.0, 2.0, 3.0};
  EXPECT_FALSE(check_series(t, {{"u", u}}).has_value());
}

TEST(Series, NamesTheFirstProblem) {
  const std::vector<double> t{0.0, 1.0, 1.0}, u{1.0, 2.0, 3.0}, short_u{1.0};
  EXPECT_EQ(check_series(t, {{"u", short_u}}).value(), "time has 3 samples, u 1");
  EXPECT_EQ(check_series(t, {{"u", u}}).value(),
            "time must increase strictly: sample 3 (t = 1 s) is not after sample 2 (t = 1 s)");
  EXPECT_EQ(check_series(std::vector<double>{0.0}, {}, {.min_samples = 2}).value(), "1 sample, at least 2 needed");
  const std::vector<double> nan_u{1.0, std::nan(""), 3.0}, t_ok{0.0, 1.0, 2.0};
  EXPECT_EQ(check_series(t_ok, {{"u", nan_u}}).value(), "sample 2: u is not finite");
  EXPECT_FALSE(check_series(t_ok, {{"u", nan_u}}, {.min_samples = 2, .finite = false}).has_value());
}

TEST(Series, RequireThrowsADataErrorPrefixedWithWhat) {
  const std::vector<double> t{0.0, -1.0}, u{0.0, 1.0};
  try {
    require_series("inverse", t, {{"desired output", u}});
    FAIL() << "expected a DataError";
  } catch (const DataError& e) {
    EXPECT_EQ(std::string(e.what()),
              "inverse: time must increase strictly: sample 2 (t = -1 s) is not after sample 1 (t = 0 s)");
  }
}
