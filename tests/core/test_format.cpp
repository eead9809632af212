#include "cablelash/core/format.hpp"

#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace cablelash {
namespace {

TEST(Format, MessageNumberAsWrittenOrSixDigits) {
  EXPECT_EQ(message_number(-0.1), "-0.1");
  EXPECT_EQ(message_number(1e-5), "1e-05");
  EXPECT_EQ(message_number(1.0 / 3.0), "0.333333");
  EXPECT_EQ(message_number(-std::numeric_limits<double>::infinity()), "-inf");
}

TEST(Format, QuotePassesPrintableTextAndUtf8) {
  EXPECT_EQ(quote_for_message("Tendon Disp. [°]"), "Tendon Disp. [°]");
}

TEST(Format, QuoteEscapesControlAndInvalidBytes) {
  EXPECT_EQ(quote_for_message(std::string("a\rb\nc\td\0e", 9)), "a\\rb\\nc\\td\\0e");
  EXPECT_EQ(quote_for_message("\x01\x7f"), "\\x01\\x7f");
  EXPECT_EQ(quote_for_message("\xff\xc3"), "\\xff\\xc3");           // not UTF-8, cut sequence
  EXPECT_EQ(quote_for_message("\xc3\xa9\xe2\x82\xac"), "\xc3\xa9\xe2\x82\xac");  // é €
}

TEST(Format, QuoteCutsLongTextAtCharacters) {
  const std::string long_text(52000, 'x');
  const std::string q = quote_for_message(long_text);
  EXPECT_EQ(q, std::string(80, 'x') + "…");
  // A multi-byte character counts once and is never split.
  std::string accents;
  for (int i = 0; i < 100; ++i) accents += "\xc3\xa9";
  EXPECT_EQ(quote_for_message(accents, 3), "\xc3\xa9\xc3\xa9\xc3\xa9…");
  EXPECT_EQ(quote_for_message(std::string(80, 'y')), std::string(80, 'y'));  // exactly the cap: no mark
}

TEST(Format, ListCapsItemsAndCountsTheRest) {
  EXPECT_EQ(list_for_message({"t", "v", "u"}), "t, v, u");
  std::vector<std::string> many;
  for (int i = 0; i < 1000000; ++i) many.push_back("c" + std::to_string(i));
  const std::string l = list_for_message(many);
  EXPECT_EQ(l.rfind("c0, c1, ", 0), 0u);
  EXPECT_NE(l.find(", c19 and 999,980 more"), std::string::npos) << l;
  EXPECT_LT(l.size(), 200u);
}

TEST(Format, CountHasThousandsSeparators) {
  EXPECT_EQ(count_for_message(0), "0");
  EXPECT_EQ(count_for_message(999), "999");
  EXPECT_EQ(count_for_message(1000), "1,000");
  EXPECT_EQ(count_for_message(999980), "999,980");
  EXPECT_EQ(count_for_message(1234567890), "1,234,567,890");
}

}  // namespace
}  // namespace cablelash
