#include "cablelash/io/csv_writer.hpp"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "cablelash/core/error.hpp"

using namespace cablelash;

TEST(CsvWriter, NumbersRoundTripThroughStrtod) {
  // The reference reader is C's strtod, not the project's own parser.
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> exponent(-30.0, 30.0);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  for (int i = 0; i < 10000; ++i) {
    const double x = mantissa(rng) * std::pow(10.0, exponent(rng));
    const std::string text = format_number(x);
    EXPECT_EQ(std::strtod(text.c_str(), nullptr), x) << text << " (seed 20261213, draw " << i << ")";
  }
  EXPECT_EQ(format_number(0.1), "0.1");
  EXPECT_EQ(format_number(-3.0), "-3");
}

TEST(CsvWriter, RefusesNonFiniteValuesNamingColumnAndRow) {
  EXPECT_THROW((void)format_number(std::numeric_limits<double>::quiet_NaN()), DataError);
  try {
    (void)format_csv({{"t", {0.0, 1.0}}, {"v", {1.0, std::numeric_limits<double>::infinity()}}});
    FAIL();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("\"v\", row 2"), std::string::npos) << e.what();
  }
}

TEST(CsvWriter, HeaderQuotesOnlyWhatNeedsIt) {
  const std::string text = format_csv({{"Tendon Disp.", {1.5}}, {"a,b", {2.0}}, {"say \"hi\"", {3.0}}},
                                      {"units: t [s]"});
  EXPECT_EQ(text, "# units: t [s]\nTendon Disp.,\"a,b\",\"say \"\"hi\"\"\"\n1.5,2,3\n");
}

TEST(CsvWriter, ColumnsOfDifferentLengthAreRefused) {
  EXPECT_THROW((void)format_csv({{"t", {0.0, 1.0}}, {"v", {1.0}}}), DataError);
}
