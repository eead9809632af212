#include "cablelash/core/error.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

using namespace cablelash;

TEST(Error, EachKindCarriesItsDocumentedExitCode) {
  EXPECT_EQ(static_cast<int>(UsageError("x").code()), 2);
  EXPECT_EQ(static_cast<int>(DataError("x").code()), 65);
  EXPECT_EQ(static_cast<int>(InputError("x").code()), 66);
  EXPECT_EQ(static_cast<int>(SolverError("x").code()), 70);
  EXPECT_EQ(static_cast<int>(OutputError("x").code()), 73);
}

TEST(Error, MessageNumbersShowWhatTheUserWroteAndRoundWhatWasComputed) {
  EXPECT_EQ(message_number(-0.1), "-0.1");
  EXPECT_EQ(message_number(2.0), "2");
  EXPECT_EQ(message_number(1e-5), "1e-05");
  EXPECT_EQ(message_number(-0.123456789), "-0.123456789");
  EXPECT_EQ(message_number(1.0 / 3.0), "0.333333");
  EXPECT_EQ(message_number(std::nan("")), "nan");
  EXPECT_EQ(message_number(-std::numeric_limits<double>::infinity()), "-inf");
}
