// Messages of the CSV reader stay short and readable whatever the file holds (issue 10,
// item 13): quoted text escaped and capped, at most 20 column names listed.
#include <string>

#include <gtest/gtest.h>

#include "cablelash/core/error.hpp"
#include "cablelash/io/csv_reader.hpp"

namespace cablelash {
namespace {

std::string message_of(std::string_view text, const std::vector<ColumnSelector>& columns) {
  try {
    (void)read_csv_text(text, "in.csv", columns);
  } catch (const DataError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a DataError";
  return "";
}

TEST(CsvMessages, AMillionColumnHeaderListsTwentyAndCountsTheRest) {
  std::string header;
  for (int i = 0; i < 1000000; ++i) header += (i ? ",c" : "c") + std::to_string(i);
  const std::string text = header + "\n" + std::string(999999, ',').insert(0, "1") + "\n";
  const std::string msg = message_of(text, {ColumnSelector::by_name("t")});
  EXPECT_LT(msg.size(), 400u) << msg.substr(0, 400);
  EXPECT_NE(msg.find("column \"t\" not found; columns are: c0, c1, "), std::string::npos) << msg;
  EXPECT_NE(msg.find("c19 and 999,980 more"), std::string::npos) << msg;
}

TEST(CsvMessages, ACrOnlyFileGivesAShortMessage) {
  std::string text = "t,u\r";
  for (int i = 0; i < 5000; ++i) text += std::to_string(i) + ",1\r";
  const std::string msg = message_of(text, {ColumnSelector::by_name("u")});
  EXPECT_LT(msg.size(), 400u) << msg.substr(0, 400);
  EXPECT_NE(msg.find("\\r"), std::string::npos) << "CR shown escaped: " << msg;
}

TEST(CsvMessages, ControlBytesNulAndBadUtf8InACellAreEscaped) {
  const std::string cell = std::string("1\0" "2\x1b[2J\xff", 8);
  const std::string msg = message_of(std::string("t,u\n0,1\n1,") + cell + "\n", {ColumnSelector::by_name("u")});
  EXPECT_NE(msg.find("'1\\02\\x1b[2J\\xff' is not a number"), std::string::npos) << msg;
  for (const char c : msg) EXPECT_FALSE(static_cast<unsigned char>(c) < 0x20) << "a control byte in: " << msg;
  const std::string long_cell(5000, 'x');
  const std::string msg2 = message_of("t,u\n0," + long_cell + "\n", {ColumnSelector::by_name("u")});
  EXPECT_LT(msg2.size(), 200u) << msg2;
  EXPECT_NE(msg2.find("…"), std::string::npos) << msg2;
}

}  // namespace
}  // namespace cablelash
