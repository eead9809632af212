#include "cablelash/io/output_set.hpp"

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include <gtest/gtest.h>

#include "cablelash/core/error.hpp"
#include "cablelash/io/file_io.hpp"
#include "put_file.hpp"
using testing_files::put_file;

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
  put_file(first, "old log\n");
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
  put_file(first, "old trace\n");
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

TEST(OutputSet, ASymbolicLinkStaysAndItsTargetIsReplaced) {
  const auto dir = scratch_dir("symlink");
  put_file((dir / "real.csv").string(), "old\n");
  fs::create_symlink("real.csv", dir / "link.csv");
  put_file((dir / "link.csv").string(), "new\n");
  EXPECT_TRUE(fs::is_symlink(dir / "link.csv"));
  EXPECT_EQ(read_file((dir / "real.csv").string()), "new\n");
  fs::create_symlink("not-yet.csv", dir / "dangling.csv");
  put_file((dir / "dangling.csv").string(), "created\n");
  EXPECT_TRUE(fs::is_symlink(dir / "dangling.csv"));
  EXPECT_EQ(read_file((dir / "not-yet.csv").string()), "created\n");
  EXPECT_EQ(entries_in(dir), 4u);
}

TEST(OutputSet, DevNullTakesSeveralOutputsAndStaysADevice) {
  OutputSet out;
  out.add("/dev/null", "a\n", "log");
  out.add("/dev/null", "b\n", "metadata");
  out.commit();
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
}

TEST(OutputSet, AFolderAsTargetIsRefusedBeforeWriting) {
  const auto dir = scratch_dir("folder");
  fs::create_directories(dir / "out");
  OutputSet out;
  out.add((dir / "a.csv").string(), "a\n");
  out.add((dir / "out").string(), "b\n");
  EXPECT_THROW(out.commit(), OutputError);
  EXPECT_FALSE(fs::exists(dir / "a.csv"));
}

TEST(OutputSet, ReplacingAFileKeepsItsPermissions) {
  const auto dir = scratch_dir("mode");
  const std::string path = (dir / "p.json").string();
  put_file(path, "1\n");
  fs::permissions(path, fs::perms::owner_read | fs::perms::owner_write);
  put_file(path, "2\n");
  EXPECT_EQ(fs::status(path).permissions() & fs::perms::all, fs::perms::owner_read | fs::perms::owner_write);
}

TEST(OutputSet, StaleTemporariesOfDeadRunsAreRemovedLiveOnesKept) {
  const auto dir = scratch_dir("stale");
  const pid_t dead = 0x7ffffff0;  // above any pid_max: no such process
  const auto stale = dir / (".log.csv.cablelash.tmp-" + std::to_string(dead) + "-ab");
  const auto stale_backup = dir / (".log.csv.cablelash.old-" + std::to_string(dead) + "-cd");
  const auto live = dir / (".log.csv.cablelash.tmp-" + std::to_string(::getppid()) + "-ef");
  const auto other = dir / (".log.csv.x.cablelash.tmp-" + std::to_string(dead) + "-01");
  for (const auto& p : {stale, stale_backup, live, other}) std::ofstream(p) << "x";
  put_file((dir / "log.csv").string(), "new\n");
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_FALSE(fs::exists(stale_backup));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(other)) << "another output's temporaries are not this one's";
}

TEST(RequireSeparateFiles, AnOutputOntoAnInputNamesBothEvenThroughLinks) {
  const auto dir = scratch_dir("inputs");
  const std::string in = (dir / "in.csv").string();
  put_file(in, "t,v\n");
  fs::create_hard_link(in, dir / "hard.csv");
  fs::create_symlink(in, dir / "soft.csv");
  for (const std::string& out : {in, (dir / "hard.csv").string(), (dir / "soft.csv").string()}) {
    try {
      require_separate_files({{in, "--desired"}}, {{out, "-o"}});
      FAIL() << "expected a UsageError for " << out;
    } catch (const UsageError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("-o"), std::string::npos) << what;
      EXPECT_NE(what.find("--desired"), std::string::npos) << what;
    }
  }
  EXPECT_NO_THROW(require_separate_files({{in, "--desired"}, {"-", "--params"}, {"", "--x"}},
                                         {{(dir / "out.csv").string(), "-o"}, {"", "--trace"}, {"/dev/null", "--meta"}}));
  EXPECT_THROW(require_separate_files({}, {{(dir / "new.csv").string(), "-o"}, {(dir / "new.csv").string(), "--meta"}}),
               UsageError);
  EXPECT_EQ(read_file(in), "t,v\n");
}

// ---------------------------------------------------------------- declared before the work

TEST(OutputSet, CheckRefusesAnOutputOntoAnInputBeforeAnythingIsWritten) {
  const auto dir = scratch_dir("declared_input");
  const std::string params = (dir / "p.json").string();
  put_file(params, "{}\n");
  OutputSet out;
  out.add_input(params, "--params");
  out.declare((dir / "ok.csv").string(), "-o");
  out.declare(params, "--summary");
  try {
    out.check();
    FAIL() << "expected a UsageError";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("--summary " + params + " is the input --params"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read_file(params), "{}\n");
  EXPECT_EQ(entries_in(dir), 1u);
}

TEST(OutputSet, CheckRefusesTwoOutputsOnStdoutNamingBothFlags) {
  OutputSet out;
  out.declare("-", "-o");
  out.declare("/dev/stdout", "--summary");
  try {
    out.check();
    FAIL() << "expected a UsageError";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("-o - (stdout) and --summary /dev/stdout both go to stdout"), std::string::npos)
        << e.what();
  }
}

TEST(OutputSet, CheckRefusesAMissingFolderNamingTheOutput) {
  const auto dir = scratch_dir("missing_folder");
  OutputSet out;
  out.declare((dir / "a.csv").string(), "-o");
  out.declare((dir / "nodir" / "m.json").string(), "--metrics");
  try {
    out.check();
    FAIL() << "expected an OutputError";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("--metrics"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
}

TEST(OutputSet, ADeclaredOutputWithoutContentsIsAProgrammingError) {
  const auto dir = scratch_dir("unset");
  OutputSet out;
  out.declare((dir / "a.csv").string(), "-o");
  EXPECT_THROW(out.commit(), std::logic_error);
  EXPECT_EQ(entries_in(dir), 0u);
}

TEST(OutputSet, AFolderItMakesIsThereAfterACommitAndGoneAfterAFailedOne) {
  const auto dir = scratch_dir("folder");
  {
    OutputSet out;
    out.folder((dir / "rep" / "sub").string(), "-o");
    out.add((dir / "rep" / "sub" / "report.md").string(), "# r\n");
    out.commit();
    EXPECT_EQ(read_file((dir / "rep" / "sub" / "report.md").string()), "# r\n");
  }
  fs::create_directories(dir / "blocked" / "occupied");
  OutputSet out;
  out.folder((dir / "new" / "deep").string(), "-o");
  out.add((dir / "new" / "deep" / "report.md").string(), "# r\n");
  out.add((dir / "blocked").string(), "x\n");  // a folder as a file: refused
  EXPECT_THROW(out.commit(), OutputError);
  EXPECT_FALSE(fs::exists(dir / "new")) << "both levels the set made are removed again";
}

// report -o DIR/ (issue 15): the folder named with a trailing slash holds its files.
TEST(OutputSet, AFolderNamedWithATrailingSlashIsMadeAndHoldsItsFiles) {
  const auto dir = scratch_dir("folder_slash");
  OutputSet out;
  out.folder((dir / "rep").string() + "//", "-o");
  out.add((dir / "rep" / "report.md").string(), "# r\n");
  out.commit();
  EXPECT_EQ(read_file((dir / "rep" / "report.md").string()), "# r\n");
}

TEST(OutputSet, AForeignFileAtTheJournalPathIsRefusedAndKept) {
  const auto dir = scratch_dir("journal_foreign");
  const std::string path = (dir / "z.csv.partial").string();
  put_file(path, "{\"m\": 1, \"c_r\": 0.5, \"c_l\": -0.5}\n");
  OutputSet out;
  out.declare((dir / "z.csv").string(), "-o");
  Journal& j = out.journal(path, "the journal", "# marker\n");
  EXPECT_THROW(out.check(), OutputError);
  EXPECT_THROW(j.start("# marker\nrow\n"), OutputError);
  EXPECT_EQ(read_file(path), "{\"m\": 1, \"c_r\": 0.5, \"c_l\": -0.5}\n");
}

TEST(OutputSet, TheJournalIsRemovedByASuccessfulCommitOnlyAfterTheFilesAreInPlace) {
  const auto dir = scratch_dir("journal");
  const std::string table = (dir / "s.csv").string(), path = table + ".partial";
  {
    OutputSet out;
    out.declare(table, "-o");
    out.declare((dir / "nodir" / "s.json").string(), "--summary");
    Journal& j = out.journal(path, "the journal", "# marker\n");
    j.start("# marker\n");
    j.append("row 1\n");
    out.set(table, "table\n");
    out.set((dir / "nodir" / "s.json").string(), "{}\n");
    EXPECT_THROW(out.commit(), OutputError);
  }
  EXPECT_EQ(read_file(path), "# marker\nrow 1\n") << "a failed commit keeps the journal to resume from";
  EXPECT_FALSE(fs::exists(table));
  OutputSet out;
  out.declare(table, "-o");
  Journal& j = out.journal(path, "the journal", "# marker\n");
  out.check();  // its own journal: accepted
  j.resume_at(9);
  j.append("row 1 again\n");
  EXPECT_EQ(read_file(path), "# marker\nrow 1 again\n");
  out.set(table, "table\n");
  out.commit();
  EXPECT_EQ(read_file(table), "table\n");
  EXPECT_FALSE(fs::exists(path));
}

TEST(OutputSet, BesideNamesNoFileNextToStdoutOrADevice) {
  EXPECT_EQ(beside("run.csv", ".metrics.json"), "run.csv.metrics.json");
  EXPECT_EQ(beside("-", ".metrics.json"), "");
  EXPECT_EQ(beside("/dev/null", ".metrics.json"), "");
  EXPECT_EQ(beside("/dev/stdout", ".partial"), "");
}
