// Tests of the CSV reader: the dialects real logs come in, and the errors a user sees.
#include "cablelash/io/csv_reader.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>
#include <random>
#include <algorithm>
#include <cstring>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "error_message.hpp"
#include "shared_data.hpp"
#include <tbb/global_control.h>

#include "cablelash/io/csv_writer.hpp"
#include "cablelash/core/error.hpp"
#include "put_file.hpp"
using testing_files::put_file;
static void put_csv(const std::string& path, const std::vector<cablelash::CsvColumn>& c,
                    const std::vector<std::string>& comments = {}) {
  put_file(path, cablelash::format_csv(c, comments));
}

namespace cablelash {
namespace {

std::vector<ColumnSelector> cols(std::initializer_list<const char*> specs) {
  std::vector<ColumnSelector> out;
  for (const char* s : specs) out.push_back(ColumnSelector::parse(s));
  return out;
}

using testing::data_error;

TEST(CsvReader, ReadsCommaSeparatedColumnsByName) {
  const auto t = read_csv_text("t,v,u\n0,1.5,-2\n0.1,2.5,3e-3\n", "a.csv", cols({"u", "t"}));
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.names, (std::vector<std::string>{"u", "t"}));
  EXPECT_EQ(t.positions, (std::vector<std::size_t>{3, 1}));
  EXPECT_EQ(t.column("u"), (std::vector<double>{-2.0, 3e-3}));
  EXPECT_EQ(t.column("t"), (std::vector<double>{0.0, 0.1}));
  EXPECT_EQ(t.header, (std::vector<std::string>{"t", "v", "u"}));
}

// A comment line ends at its newline whatever quotes it holds: the provenance line of a
// command run with -o 'r"q.csv' holds one escaped '"' (issue 28: "a quoted field is not
// closed" on the tool's own file). Quoted fields in rows are still quoted fields.
TEST(CsvReader, ACommentLineWithAnOddQuoteEndsAtItsNewline) {
  const std::string text =
      "# provenance: {\"argv\":[\"cablelash\",\"-o\",\"r\\\"q.csv\"]}\n"
      "t,v\n0,1\n  # a \" odd quote\n0.1,\"2\"\n";
  const auto t = read_csv_text(text, "r\"q.csv", cols({"t", "v"}));
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.column("v"), (std::vector<double>{1.0, 2.0}));
  // Through a file (the windowed reader) as well.
  const std::string path = ::testing::TempDir() + "/quote_comment.csv";
  put_file(path, text);
  EXPECT_EQ(read_csv(path, cols({"t", "v"})).column("t"), (std::vector<double>{0.0, 0.1}));
}

TEST(CsvReader, NamesWithSpacesAndDotsAsInTheCatheterLog) {
  const auto t = read_csv_text("Time,Tendon Disp.,Angle x\n0,0.25,30\n", "c.csv",
                               cols({"Tendon Disp.", "Angle x"}));
  EXPECT_EQ(t.column("Tendon Disp.")[0], 0.25);
  EXPECT_EQ(t.column("Angle x")[0], 30.0);
}

TEST(CsvReader, DetectsSemicolonAndTab) {
  const auto s = read_csv_text("a;b\n1;2\n", "s.csv", cols({"b"}));
  EXPECT_EQ(s.delimiter, ';');
  EXPECT_EQ(s.columns[0][0], 2.0);
  const auto t = read_csv_text("a\tb c\n1\t2\n3\t4\n", "t.tsv", cols({"b c"}));
  EXPECT_EQ(t.delimiter, '\t');
  EXPECT_EQ(t.columns[0], (std::vector<double>{2.0, 4.0}));
}

TEST(CsvReader, ExplicitDelimiterOverridesDetection) {
  CsvReadOptions o;
  o.delimiter = ';';
  const auto t = read_csv_text("a,b;c\n1;2\n", "x.csv", cols({"a,b"}), o);
  EXPECT_EQ(t.columns[0][0], 1.0);
}

TEST(CsvReader, QuotedFieldsCrlfCommentsBlankLinesAndBom) {
  const std::string text =
      "\xEF\xBB\xBF# logged by rig 3\r\n"
      "\"time, s\",\"say \"\"hi\"\"\",v\r\n"
      "\r\n"
      "0,\"1.5\",  7 \r\n"
      "  # a comment in the middle\r\n"
      "1,\"2,5\",+8\r\n";
  // Column 2 holds "2,5" (quoted): not a number, so read only columns 1 and 3.
  const auto t = read_csv_text(text, "q.csv", cols({"time, s", "v"}));
  EXPECT_EQ(t.header[1], "say \"hi\"");
  EXPECT_EQ(t.columns[0], (std::vector<double>{0.0, 1.0}));
  EXPECT_EQ(t.columns[1], (std::vector<double>{7.0, 8.0}));
  // Lines: 1 comment, 2 header, 3 blank, 4 row 0, 5 comment, 6 row 1.
  EXPECT_EQ(t.line_of(0), 4u);
  EXPECT_EQ(t.line_of(1), 6u);
  EXPECT_EQ(t.where(1, 1), "q.csv:6:3");
}

TEST(CsvReader, QuotedFieldWithNewlineKeepsLineNumbers) {
  const std::string text = "note,v\n\"two\nlines\",1\nx,oops\n";
  const std::string msg = data_error([&] { (void)read_csv_text(text, "n.csv", cols({"v"})); });
  EXPECT_NE(msg.find("n.csv:4:2: 'oops' is not a number (column \"v\")"), std::string::npos) << msg;
}

TEST(CsvReader, ColumnsByIndexAndDigitNamesWin) {
  const auto t = read_csv_text("a,b,c\n1,2,3\n", "i.csv", {ColumnSelector::by_index(3), ColumnSelector::parse("2")});
  EXPECT_EQ(t.columns[0][0], 3.0);
  EXPECT_EQ(t.columns[1][0], 2.0);
  EXPECT_EQ(t.names[0], "c");
  // A header literally named "1" is chosen by name, not as position 1.
  const auto n = read_csv_text("x,1\n5,6\n", "d.csv", cols({"1"}));
  EXPECT_EQ(n.columns[0][0], 6.0);
}

TEST(CsvReader, MissingColumnListsTheColumnsThatExist) {
  const std::string msg = data_error([] { (void)read_csv_text("t,v,y\n1,2,3\n", "log.csv", cols({"u"})); });
  EXPECT_EQ(msg, "log.csv: column \"u\" not found; columns are: t, v, y");
  const std::string idx = data_error([] { (void)read_csv_text("t,v\n1,2\n", "log.csv", cols({"5"})); });
  EXPECT_NE(idx.find("column 5 does not exist"), std::string::npos) << idx;
}

TEST(CsvReader, BadCellsNameFileLineAndColumn) {
  EXPECT_EQ(data_error([] { (void)read_csv_text("t,v\n0,1\n1,abc\n", "log.csv", cols({"t", "v"})); }),
            "log.csv:3:2: 'abc' is not a number (column \"v\")");
  EXPECT_EQ(data_error([] { (void)read_csv_text("t,v\n0,nan\n", "log.csv", cols({"v"})); }),
            "log.csv:2:2: 'nan' is not a finite number (column \"v\")");
  EXPECT_EQ(data_error([] { (void)read_csv_text("t,v\n0,-inf\n", "log.csv", cols({"v"})); }),
            "log.csv:2:2: '-inf' is not a finite number (column \"v\")");
  EXPECT_EQ(data_error([] { (void)read_csv_text("t,v\n0,\n", "log.csv", cols({"v"})); }),
            "log.csv:2:2: empty cell (column \"v\")");
  EXPECT_EQ(data_error([] { (void)read_csv_text("t,v\n0,1.5x\n", "log.csv", cols({"v"})); }),
            "log.csv:2:2: '1.5x' is not a number (column \"v\")");
  EXPECT_EQ(data_error([] { (void)read_csv_text("t,v\n0,1e999\n", "log.csv", cols({"v"})); }),
            "log.csv:2:2: '1e999' is out of range (column \"v\")");
  EXPECT_EQ(data_error([] { (void)read_csv_text("t,v\n0,1 2\n", "log.csv", cols({"v"})); }),
            "log.csv:2:2: '1 2' is not a number (column \"v\")");
}

TEST(CsvReader, WrongFieldCountIsAnError) {
  EXPECT_EQ(data_error([] { (void)read_csv_text("t,v,u\n0,1\n", "log.csv", cols({"t"})); }),
            "log.csv:2: 2 fields, the header has 3");
  EXPECT_EQ(data_error([] { (void)read_csv_text("t,v\n0,1,2\n", "log.csv", cols({"t"})); }),
            "log.csv:2: 3 fields, the header has 2");
}

TEST(CsvReader, EmptyHeaderOnlyAndTooFewRows) {
  EXPECT_EQ(data_error([] { (void)read_csv_text("", "e.csv", cols({"t"})); }),
            "e.csv: the file is empty (no header row)");
  EXPECT_EQ(data_error([] { (void)read_csv_text("# only a comment\n\n", "e.csv", cols({"t"})); }),
            "e.csv: the file is empty (no header row)");
  EXPECT_EQ(data_error([] { (void)read_csv_text("t,v\n", "h.csv", cols({"t"})); }),
            "h.csv: has a header but no data rows");
  CsvReadOptions o;
  o.min_rows = 3;
  EXPECT_EQ(data_error([] { (void)read_csv_text("t\n1\n2\n", "r.csv", cols({"t"}), CsvReadOptions{'\0', '#', 3}); }),
            "r.csv: 2 data rows, at least 3 needed");
}

TEST(CsvReader, PlainDecimalsAreCorrectlyRounded) {
  // The fast path's own decimal parser (Clinger: up to 19 digits, mantissa <= 2^53, up to
  // 22 decimals) against strtod, bit for bit, on random decimals of every length around
  // those limits; longer ones and exponents go to from_chars. Both parsers' paths.
  std::mt19937_64 rng(99);
  std::string text = "x\n";
  std::vector<std::string> fields;
  for (int i = 0; i < 60000; ++i) {
    const int int_digits = static_cast<int>(rng() % 12), frac_digits = static_cast<int>(rng() % 24);
    std::string f = (rng() % 2) ? "-" : "";
    for (int k = 0; k < int_digits; ++k) f += static_cast<char>('0' + rng() % 10);
    if (frac_digits > 0 || int_digits == 0) {
      if (int_digits == 0 && rng() % 2) f += '0';
      f += '.';
      for (int k = 0; k < std::max(frac_digits, 1); ++k) f += static_cast<char>('0' + rng() % 10);
    }
    if (i % 97 == 0) f += "e-" + std::to_string(rng() % 30);
    fields.push_back(f);
    text += f + '\n';
  }
  for (bool fast : {true, false}) {
    CsvReadOptions o;
    o.fast_path = fast;
    o.chunk_bytes = 4096;
    const auto t = read_csv_text(text, "d.csv", cols({"x"}), o);
    ASSERT_EQ(t.rows(), fields.size());
    for (std::size_t i = 0; i < fields.size(); ++i) {
      const double want = std::strtod(fields[i].c_str(), nullptr);
      ASSERT_EQ(std::memcmp(&t.columns[0][i], &want, sizeof want), 0) << fields[i] << (fast ? " (fast)" : "");
    }
  }
}

/// A text with everything the fast path hands back to the general parser, spread so that
/// pieces of 64 bytes meet each of them: comments, blank lines, CRLF, blanks around fields,
/// '+', exponents, and a quoted stretch (which sends its window to the general parser).
std::string mixed_log(std::size_t rows) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> x(-50.0, 50.0);
  std::string s = "# rig 7\ntime,note,u,v\n";
  for (std::size_t i = 0; i < rows; ++i) {
    char buf[160];
    const double t = static_cast<double>(i) * 1e-3;
    const int form = static_cast<int>(rng() % 40);
    if (form == 0) s += "# pause\n";
    if (form == 1) s += "\n";
    if (form == 2)
      std::snprintf(buf, sizeof buf, "%.3f, a , %.6e ,+%.4f\r\n", t, x(rng), std::abs(x(rng)));
    else if (form == 3 && i > rows / 2 && i < rows / 2 + 50)
      std::snprintf(buf, sizeof buf, "%.3f,\"say, \"\"x\"\"\n two lines\",%.4f,%.4f\n", t, x(rng), x(rng));
    else
      std::snprintf(buf, sizeof buf, "%.3f,n%d,%.4f,%.17g\n", t, form, x(rng), x(rng));
    s += buf;
  }
  return s;
}

TEST(CsvReader, ParallelPiecesGiveTheGeneralParsersResultOnAnyThreadCount) {
  const std::string text = mixed_log(20000);
  CsvReadOptions general;
  general.fast_path = false;
  const auto ref = read_csv_text(text, "m.csv", cols({"v", "time", "u", "v"}), general);
  ASSERT_EQ(ref.rows(), 20000u);
  ASSERT_FALSE(ref.line_marks.empty());
  for (int threads : {1, 2}) {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    for (std::size_t chunk : {std::size_t{1}, std::size_t{64}, std::size_t{0}}) {
      CsvReadOptions o;
      o.chunk_bytes = chunk;
      const auto t = read_csv_text(text, "m.csv", cols({"v", "time", "u", "v"}), o);
      for (std::size_t c = 0; c < 4; ++c)
        ASSERT_EQ(std::memcmp(t.columns[c].data(), ref.columns[c].data(), ref.rows() * sizeof(double)), 0)
            << "column " << c << ", " << threads << " threads, pieces of " << chunk;
      EXPECT_EQ(t.line_marks, ref.line_marks);
      EXPECT_EQ(t.rows(), ref.rows());
    }
  }
}

TEST(CsvReader, ErrorsInParallelPiecesNameTheSameLine) {
  // One bad line at several places of a long file: the message, line number included,
  // is the general parser's on every path and thread count.
  const std::string base = mixed_log(6000);
  const char* bad_lines[] = {"1.0,x,abc,2\n", "1.0,x,2\n", "1.0,x,nan,2\n", "1.0,x,,2\n", "1.0,x,1,2,3\n", "1.0,x,1 2,2\n"};
  std::size_t at = 0;
  for (const char* bad : bad_lines) {
    at = base.find('\n', (at + base.size() / 7) % base.size()) + 1;
    const std::string text = base.substr(0, at) + bad + base.substr(at);
    CsvReadOptions general;
    general.fast_path = false;
    const std::string want = data_error([&] { (void)read_csv_text(text, "e.csv", cols({"u"}), general); });
    ASSERT_FALSE(want.empty());
    const auto line = 1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
    EXPECT_EQ(want.rfind("e.csv:" + std::to_string(line) + ":", 0), 0u) << want;
    for (int threads : {1, 2}) {
      tbb::global_control gc(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
      CsvReadOptions o;
      o.chunk_bytes = 64;
      EXPECT_EQ(data_error([&] { (void)read_csv_text(text, "e.csv", cols({"u"}), o); }), want);
    }
  }
}

TEST(CsvReader, RequireIncreasingNamesTheLine) {
  const auto t = read_csv_text("t,v\n0,1\n# pause\n1,2\n1,3\n", "log.csv", cols({"t"}));
  EXPECT_EQ(data_error([&] { require_increasing(t, 0); }),
            "log.csv:5:1: \"t\" is not increasing: 1 after 1 (line 4)");
  const auto ok = read_csv_text("t\n0\n0.5\n", "ok.csv", cols({"t"}));
  EXPECT_NO_THROW(require_increasing(ok, 0));
}

TEST(CsvReader, MissingFileIsAnInputError) {
  EXPECT_THROW((void)read_csv("/nonexistent/dir/log.csv", cols({"t"})), InputError);
}

TEST(CsvReader, RoundTripsWhatCsvWriterWritesAcrossBlocks) {
  // Enough rows that the file spans several 4 MiB read blocks, so records are split
  // at block edges; values are random doubles, which must come back bit for bit.
  std::mt19937_64 rng(20240611);
  std::normal_distribution<double> n(0.0, 1e3);
  const std::size_t rows = 300000;
  std::vector<CsvColumn> columns{{"time", {}}, {"Tendon Disp.", {}}, {"Angle x", {}}};
  for (std::size_t i = 0; i < rows; ++i) {
    columns[0].values.push_back(static_cast<double>(i) * 1e-3);
    columns[1].values.push_back(n(rng));
    columns[2].values.push_back(n(rng) * 1e-9);
  }
  const auto path = std::filesystem::temp_directory_path() / ("cablelash_csv_rt_" + std::to_string(::getpid()) + ".csv");
  put_csv(path.string(), columns, {"round trip"});
  const auto t = read_csv(path.string(), cols({"Angle x", "time", "Tendon Disp."}));
  std::filesystem::remove(path);
  ASSERT_EQ(t.rows(), rows);
  EXPECT_EQ(t.columns[0], columns[2].values);
  EXPECT_EQ(t.columns[1], columns[0].values);
  EXPECT_EQ(t.columns[2], columns[1].values);
  EXPECT_EQ(t.line_of(rows - 1), rows + 2);  // the comment line, the header, then the rows
}

TEST(CsvReader, ReadsTheHeaderOnly) {
  const auto path = std::filesystem::temp_directory_path() / ("cablelash_csv_h_" + std::to_string(::getpid()) + ".csv");
  { std::ofstream(path) << "a;b c;d\n1;2;3\n"; }
  EXPECT_EQ(read_csv_header(path.string()), (std::vector<std::string>{"a", "b c", "d"}));
  std::filesystem::remove(path);
}

TEST(CsvReader, ReadsTheMeasuredCatheterLog) {
  const std::string path = testing::shared_file("data/tendon-catheter/data_1_1.csv");
  CABLELASH_SKIP_WITHOUT(path);
  const auto t = read_csv(path, cols({"Time", "Tendon Disp.", "Angle x"}));
  EXPECT_EQ(t.rows(), 34061u);  // the README's row count
  EXPECT_EQ(t.header.size(), 9u);
  EXPECT_EQ(t.columns[2][0], 30.0);  // first row, as in the file
  EXPECT_NO_THROW(require_increasing(t, 0));
}

// The measured log's shape without the shared folder: nine columns whose names have
// spaces and dots, time jittered around 2 ms, values as a rig writes them (%.7g).
TEST(CsvReader, ReadsALogShapedLikeTheCatheterLog) {
  const auto path = std::filesystem::temp_directory_path() / ("cablelash_catheter_shape_" + std::to_string(::getpid()) + ".csv");
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> jitter(0.0015, 0.0025);  // [s]
  std::vector<std::vector<double>> want(3);
  {
    std::ofstream out(path);
    out << "Time,Tendon Disp.,Motor Curr.,Pos x,Pos y,Pos z,Angle x,Angle y,Angle z\n";
    double t = 0.0;
    char line[256];
    for (int k = 0; k < 5000; ++k, t += jitter(rng)) {
      const double disp = 3.0 * std::sin(0.6 * t), angle = 30.0 + 12.0 * std::sin(0.6 * t - 0.2);
      std::snprintf(line, sizeof line, "%.10g,%.7g,%d,157.3784,15.8496,-13.1826,%.7g,5.752,16.216\n", t, disp,
                    64 + k % 3, angle);
      out << line;
      // The reference: the same text parsed by strtod.
      char* p = line;
      want[0].push_back(std::strtod(p, &p));
      want[1].push_back(std::strtod(p + 1, &p));
      for (int skip = 0; skip < 4; ++skip) (void)std::strtod(p + 1, &p);
      want[2].push_back(std::strtod(p + 1, &p));
    }
  }
  const auto t = read_csv(path.string(), cols({"Time", "Tendon Disp.", "Angle x"}));
  std::filesystem::remove(path);
  EXPECT_EQ(t.rows(), 5000u);
  EXPECT_EQ(t.header.size(), 9u);
  EXPECT_EQ(t.names, (std::vector<std::string>{"Time", "Tendon Disp.", "Angle x"}));
  for (std::size_t c = 0; c < 3; ++c) EXPECT_EQ(t.columns[c], want[c]) << t.names[c];
  EXPECT_NO_THROW(require_increasing(t, 0));
}

/// Writes `text` into the FIFO at `path` from a thread (once a reader opens it).
class FifoWriter {
 public:
  FifoWriter(std::filesystem::path path, std::string text) : path_(std::move(path)) {
    thread_ = std::thread([this, text = std::move(text)] {
      const int fd = ::open(path_.c_str(), O_WRONLY | O_CLOEXEC);  // waits for a reader
      if (fd < 0) return;
      std::size_t done = 0;
      while (done < text.size()) {
        const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
        if (n <= 0) break;  // EPIPE: the reader went away early (SIGPIPE is ignored)
        done += static_cast<std::size_t>(n);
      }
      ::close(fd);
    });
  }
  ~FifoWriter() {
    // A writer still waiting in open() for a reader is let go by a non-blocking reader.
    const int fd = ::open(path_.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    thread_.join();
    if (fd >= 0) ::close(fd);
  }

 private:
  std::filesystem::path path_;
  std::thread thread_;
};

TEST(CsvReader, AFifoIsReadOnceByAHeaderLookUpAndTheReadThatFollows) {
  // Issue 10, item 12: a look-up of the header that opened the FIFO, read a block and
  // closed it left the read of the columns waiting for a writer that was gone. With a
  // timeout, so that a hang fails the test instead of blocking CI.
  const auto old_pipe = std::signal(SIGPIPE, SIG_IGN);
  const auto dir = std::filesystem::temp_directory_path() / ("cablelash_fifo_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto fifo = dir / "log.csv";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
  std::string text = "# a comment\nt,v,u\n";
  const std::size_t rows = 20000;  // ~400 KB: more than a pipe holds, so a reader that stops early is seen
  for (std::size_t i = 0; i < rows; ++i) text += std::to_string(i) + "," + std::to_string(2 * i) + ",1.5\n";
  {
    FifoWriter writer(fifo, text);
    auto work = std::async(std::launch::async, [&] {
      const std::vector<std::string> header = read_csv_header(fifo.string());
      const std::vector<std::string> again = read_csv_header(fifo.string());  // the kept bytes, no second open
      const CsvTable table = read_csv(fifo.string(), cols({"v", "t"}));
      return std::make_tuple(header, again, table);
    });
    if (work.wait_for(std::chrono::seconds(10)) != std::future_status::ready) {
      // Let a reader waiting in open() go: a read-write open counts as a writer; then EOF.
      const int fd = ::open(fifo.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      if (fd >= 0) ::close(fd);
      work.wait();
      ADD_FAILURE() << "reading the header and then the columns of a FIFO hangs";
    } else {
      const auto [header, again, table] = work.get();
      EXPECT_EQ(header, (std::vector<std::string>{"t", "v", "u"}));
      EXPECT_EQ(again, header);
      ASSERT_EQ(table.rows(), rows);
      EXPECT_EQ(table.columns[0].back(), 2.0 * static_cast<double>(rows - 1));
      EXPECT_EQ(table.columns[1].back(), static_cast<double>(rows - 1));
      EXPECT_EQ(table.line_of(rows - 1), rows + 2);
    }
  }
  std::filesystem::remove_all(dir);
  std::signal(SIGPIPE, old_pipe);
}

}  // namespace
}  // namespace cablelash
