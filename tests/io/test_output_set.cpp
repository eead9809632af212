#include "cablelash/io/output_set.hpp"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "cablelash/core/error.hpp"
#include "cablelash/io/file_io.hpp"

namespace fs = std::filesystem;
using namespace cablelash;

namespace {
fs::path scratch_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("cablelash_test_output_set_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}
std::size_t entries_in(const fs::path& dir) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}
}  // namespace

TEST(OutputSet, WritesEveryFileWhole) {
  const auto dir = scratch_dir("all");
  OutputSet out;
  out.add((dir / "a.csv").string(), "a\n1\n");
  out.add((dir / "a.csv.meta.json").string(), "{}\n");
  out.commit();
  EXPECT_EQ(read_file((dir / "a.csv").string()), "a\n1\n");
  EXPECT_EQ(read_file((dir / "a.csv.meta.json").string()), "{}\n");
  EXPECT_EQ(entries_in(dir), 2u) << "no temporary or backup may be left";
}

// The second rename fails (its target is a folder) after the first has replaced an old
// file: the old file must come back, byte for byte, and nothing else may be left.
TEST(OutputSet, AFailedSecondRenamePutsTheFirstFileBack) {
  const auto dir = scratch_dir("rollback");
  const std::string first = (dir / "log.csv").string();
  write_file_atomically(first, "old log\n");
  fs::create_directories(dir / "meta.json" / "occupied");
  OutputSet out;
  out.add(first, "new log\n");
  out.add((dir / "meta.json").string(), "{}\n");
  try {
    out.commit();
    FAIL() << "expected an OutputError";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("meta.json"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read_file(first), "old log\n");
  EXPECT_EQ(entries_in(dir), 2u) << "only log.csv and the folder meta.json";
}

TEST(OutputSet, AFailedSecondRenameRemovesAFirstFileThatWasNotThere) {
  const auto dir = scratch_dir("rollback_new");
  fs::create_directories(dir / "meta.json" / "occupied");
  OutputSet out;
  out.add((dir / "log.csv").string(), "new log\n");
  out.add((dir / "meta.json").string(), "{}\n");
  EXPECT_THROW(out.commit(), OutputError);
  EXPECT_FALSE(fs::exists(dir / "log.csv"));
  EXPECT_EQ(entries_in(dir), 1u);
}

TEST(OutputSet, AnUnwritableSecondFileLeavesTheFirstUntouched) {
  const auto dir = scratch_dir("unwritable");
  const std::string first = (dir / "trace.csv").string();
  write_file_atomically(first, "old trace\n");
  OutputSet out;
  out.add(first, "new trace\n");
  out.add("/nonexistent-folder-cablelash/params.json", "{}\n");
  EXPECT_THROW(out.commit(), OutputError);
  EXPECT_EQ(read_file(first), "old trace\n");
  EXPECT_EQ(entries_in(dir), 1u);
}

TEST(OutputSet, TwoOutputsOnTheSameResolvedFileAreRefusedBeforeWriting) {
  const auto dir = scratch_dir("collide");
  fs::create_directories(dir / "sub");
  fs::create_symlink(dir / "real.csv", dir / "link.csv");
  OutputSet out;
  out.add((dir / "sub" / ".." / "x.csv").string(), "1\n", "log");
  out.add((dir / "x.csv").string(), "2\n", "metadata");
  try {
    out.commit();
    FAIL() << "expected a UsageError";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("same file"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "x.csv"));
  OutputSet linked;
  linked.add((dir / "link.csv").string(), "1\n");
  linked.add((dir / "real.csv").string(), "2\n");
  EXPECT_THROW(linked.commit(), UsageError);
  OutputSet two_stdout;
  two_stdout.add("-", "1\n");
  two_stdout.add("-", "2\n");
  EXPECT_THROW(two_stdout.commit(), UsageError);
}

TEST(OutputSet, FormatJsonRefusesNonFiniteNumbersNamingThePointer) {
  const nlohmann::json doc = {{"fit", {{"rms", std::nan("")}}}};
  try {
    (void)format_json(doc, "p.json");
    FAIL() << "expected a DataError";
  } catch (const DataError& e) {
    EXPECT_EQ(std::string(e.what()), "p.json: /fit/rms: value is not finite");
  }
  EXPECT_EQ(format_json({{"a", 1}}, "p.json"), "{\n  \"a\": 1\n}\n");
}
