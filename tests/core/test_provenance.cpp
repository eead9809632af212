#include "cablelash/core/provenance.hpp"

#include <cstdio>
#include <string>

#include <gtest/gtest.h>

namespace cablelash {
namespace {

TEST(ContentHash, IsFnv1a64OfTheBytes) {
  // The FNV-1a 64-bit test vectors (Fowler, Noll, Vo: "" and "a").
  EXPECT_EQ(content_hash(""), "cbf29ce484222325");
  EXPECT_EQ(content_hash("a"), "af63dc4c8601ec8c");
  EXPECT_EQ(content_hash("foobar"), "85944171f73967e8");
}

TEST(ShellQuote, LeavesPlainWordsBareAndQuotesTheRest) {
  EXPECT_EQ(shell_quote("--zeta"), "--zeta");
  EXPECT_EQ(shell_quote("plant.tau_max=0.4"), "plant.tau_max=0.4");
  EXPECT_EQ(shell_quote("/tmp/a/b.csv"), "/tmp/a/b.csv");
  EXPECT_EQ(shell_quote(""), "''");
  EXPECT_EQ(shell_quote("a b"), "'a b'");
  EXPECT_EQ(shell_quote("name=a b;rm -rf x"), "'name=a b;rm -rf x'");
  EXPECT_EQ(shell_quote("it's"), "'it'\\''s'");
  EXPECT_EQ(shell_quote("~"), "'~'");
  EXPECT_EQ(shell_quote("$HOME"), "'$HOME'");
  EXPECT_EQ(shell_quote("sine:amp=10,freq=0.1"), "sine:amp=10,freq=0.1");
}

/// What `sh` makes of `command`: each word of `printf '%s\n' WORDS` on its own line.
std::string through_sh(const std::string& words) {
  const std::string cmd = "printf '%s\\n' " + words;
  FILE* p = ::popen(("sh -c " + shell_quote(cmd)).c_str(), "r");
  if (!p) return "<popen failed>";
  std::string out;
  char buf[256];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  ::pclose(p);
  return out;
}

TEST(ShellQuote, ShReadsEveryQuotedWordBackExactly) {
  const std::vector<std::string> words = {"name=a b;rm -rf x", "it's", "$(touch y)", "`id`", "a\"b", "*", "\\n",
                                          "x\ty", "--set", "", "~root", "#c", "a&b|c>d<e"};
  std::string line, expect;
  for (const auto& w : words) {
    line += " " + shell_quote(w);
    expect += w + "\n";
  }
  EXPECT_EQ(through_sh(line), expect);
}

TEST(ShellCommand, ChangesToTheFolderFirst) {
  const Invocation inv{{"/opt/cablelash", "evaluate", "--set", "name=a b"}, "/home/me/my runs"};
  EXPECT_EQ(shell_command(inv), "cd '/home/me/my runs' && /opt/cablelash evaluate --set 'name=a b'");
}

}  // namespace
}  // namespace cablelash

TEST(Invocation, ClearedRecordsNoCommandLine) {
  cablelash::set_invocation(cablelash::Invocation{{"cablelash", "identify", "log.csv"}, "/tmp"});
  ASSERT_TRUE(cablelash::invocation().has_value());
  EXPECT_EQ(cablelash::invocation()->argv.size(), 3u);
  cablelash::clear_invocation();
  EXPECT_FALSE(cablelash::invocation().has_value());
}
