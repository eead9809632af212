#include "cablelash/io/file_io.hpp"

#include <filesystem>
#include <fstream>
#include <thread>

#include <sys/stat.h>

#include <gtest/gtest.h>

#include "cablelash/core/error.hpp"
#include "put_file.hpp"
using testing_files::put_file;

namespace fs = std::filesystem;
using namespace cablelash;

namespace {
fs::path scratch_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("cablelash_test_file_io_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}
std::size_t files_in(const fs::path& dir) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}
}  // namespace

TEST(FileIo, AtomicWriteThenReadGivesTheSameBytes) {
  const auto dir = scratch_dir("roundtrip");
  const std::string path = (dir / "out.txt").string();
  const std::string bytes = std::string("line 1\nzero byte: ") + '\0' + "\nend";
  put_file(path, bytes);
  EXPECT_EQ(read_file(path), bytes);
  EXPECT_EQ(files_in(dir), 1u) << "no temporary file may be left beside the output";
}

TEST(FileIo, OverwriteReplacesTheWholeFile) {
  const auto dir = scratch_dir("overwrite");
  const std::string path = (dir / "out.txt").string();
  put_file(path, std::string(10000, 'a'));
  put_file(path, "short");
  EXPECT_EQ(read_file(path), "short");
}

TEST(FileIo, UnwritableFolderIsAnOutputErrorNamingThePath) {
  const std::string path = "/nonexistent-folder-cablelash/out.csv";
  try {
    put_file(path, "x");
    FAIL() << "expected OutputError";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_EQ(e.code(), ExitCode::cannot_create);
  }
}

TEST(FileIo, MissingInputIsAnInputError) {
  EXPECT_THROW((void)read_file("/nonexistent-folder-cablelash/in.csv"), InputError);
  const auto dir = scratch_dir("dir");
  EXPECT_THROW((void)read_file(dir.string()), InputError);
}

TEST(FileIo, AFifoIsReadOnceToItsEnd) {
  const auto dir = scratch_dir("fifo");
  const std::string fifo = (dir / "in.fifo").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::thread writer([&] { std::ofstream(fifo) << "{\"m\": 1}\n"; });
  EXPECT_EQ(read_file(fifo), "{\"m\": 1}\n");
  writer.join();
}
