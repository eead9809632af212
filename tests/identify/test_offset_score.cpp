#include "cablelash/identify/offset_score.hpp"

#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "cablelash/core/error.hpp"
#include "cablelash/core/problem.hpp"

using namespace cablelash;

namespace {

struct Series {
  std::vector<double> t, y, u;
};

/// u = sin(2 pi f t) at 100 Hz for `seconds`, y = u + err(t).
template <class Err>
Series series(double seconds, double f, const Err& err) {
  Series s;
  for (int k = 0; k * 0.01 < seconds; ++k) {
    const double t = 0.01 * k;
    s.t.push_back(t);
    s.u.push_back(std::sin(2.0 * std::numbers::pi * f * t));
    s.y.push_back(s.u.back() + err(t));
  }
  return s;
}

}  // namespace

TEST(OffsetMode, ParsesEveryFormAndNamesTheFlagsFieldWhenWrong) {
  EXPECT_EQ(OffsetMode::parse("fixed").kind, OffsetMode::Kind::fixed);
  const OffsetMode f = OffsetMode::parse("first:2.5");
  EXPECT_EQ(f.kind, OffsetMode::Kind::first);
  EXPECT_EQ(f.seconds, 2.5);
  EXPECT_FALSE(OffsetMode::parse("track").seconds_given);
  EXPECT_EQ(OffsetMode::parse("track:3").seconds, 3.0);
  EXPECT_EQ(OffsetMode::parse("track:3").describe(), "track:3");
  for (const char* bad : {"", "first", "first:", "first:0", "track:-1", "track:nan", "track:1x", "fixed:1", "mean"}) {
    try {
      (void)OffsetMode::parse(bad);
      ADD_FAILURE() << bad << " was taken";
    } catch (const FieldError& e) {
      EXPECT_EQ(e.problem().field, "offset") << bad;
    }
  }
}

// A model off by a constant 3: fixed leaves the 3 (all mean, no shape); first and track
// remove it exactly and score after their window.
TEST(OffsetScore, AConstantOffsetIsAllMeanAndFirstAndTrackRemoveIt) {
  const Series s = series(20.0, 0.5, [](double) { return 3.0; });
  const OffsetScore fixed = score_offset(s.t, s.y, s.u, OffsetMode::parse("fixed"), 0.5);
  EXPECT_NEAR(fixed.rms, 3.0, 1e-12);
  EXPECT_NEAR(fixed.mean, 3.0, 1e-12);
  EXPECT_NEAR(fixed.rms_about_mean, 0.0, 1e-9);
  EXPECT_EQ(fixed.samples, s.t.size());
  const OffsetScore first = score_offset(s.t, s.y, s.u, OffsetMode::parse("first:1.5"), 0.5);
  EXPECT_NEAR(first.rms, 0.0, 1e-12);
  EXPECT_EQ(first.scored_from_s, 1.5);
  EXPECT_EQ(first.samples, s.t.size() - 150);
  const OffsetScore track = score_offset(s.t, s.y, s.u, OffsetMode::parse("track"), 0.5);
  EXPECT_NEAR(track.rms, 0.0, 1e-12);
  EXPECT_EQ(track.window_s, 2.0);  // one period of the 0.5 Hz input
  EXPECT_NEAR(track.scored_from_s, 2.0, 1e-12);
}

// An error of a offset + b sin(2 pi g t) over whole periods: fixed's mean is a, its rms
// about the mean b / sqrt 2 (the sine's rms), its rms sqrt(a^2 + b^2 / 2).
TEST(OffsetScore, MeanAndShapeSplitTheErrorAsTheirClosedForms) {
  const double a = 0.7, b = 0.4, g = 1.0;
  const Series s = series(10.0, 0.5, [&](double t) { return a + b * std::sin(2.0 * std::numbers::pi * g * t); });
  const OffsetScore x = score_offset(s.t, s.y, s.u, OffsetMode::parse("fixed"), 0.5);
  EXPECT_NEAR(x.mean, a, 1e-12);
  EXPECT_NEAR(x.rms_about_mean, b / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(x.rms, std::hypot(a, b / std::sqrt(2.0)), 1e-12);
  // A window of one whole period of the error's sine (100 samples: its edge between two
  // samples, so that the times' rounding does not decide a 101st): the causal mean is a
  // exactly, so track leaves the sine alone.
  const OffsetScore tr = score_offset(s.t, s.y, s.u, OffsetMode::parse("track:1.005"), 0.5);
  EXPECT_NEAR(tr.mean, 0.0, 1e-9);
  EXPECT_NEAR(tr.rms, b / std::sqrt(2.0), 2e-3);  // the scored part is 9 periods plus one sample
}

// A slow drift of the offset (a ramp of 1 per 10 s) is followed by track with a lag of
// half its window: the error is the ramp's rate times the samples' mean lag, constant.
TEST(OffsetScore, TrackFollowsARampWithHalfItsWindowsLag) {
  const Series s = series(30.0, 0.5, [](double t) { return 5.0 + 0.1 * t; });
  const OffsetScore tr = score_offset(s.t, s.y, s.u, OffsetMode::parse("track:2.005"), 0.5);
  // Window [t - 2.005, t): 200 samples at t - 0.01 ... t - 2.00, mean lag 1.005 s.
  EXPECT_NEAR(tr.mean, 0.1 * 1.005, 1e-9);
  EXPECT_NEAR(tr.rms_about_mean, 0.0, 1e-9);
}

TEST(OffsetScore, NothingLeftToScoreOrNoPeriodIsAClearError) {
  const Series s = series(3.0, 0.5, [](double) { return 0.0; });
  EXPECT_THROW((void)score_offset(s.t, s.y, s.u, OffsetMode::parse("first:5"), 0.5), DataError);
  try {
    (void)score_offset(s.t, s.y, s.u, OffsetMode::parse("track"), 0.0);
    ADD_FAILURE();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("track:SECONDS"), std::string::npos) << e.what();
  }
}
