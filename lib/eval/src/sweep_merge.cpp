// Merging a sweep's shards into one table and summary, streamed (merge_sweep_files, sweep.hpp).
#include "cablelash/eval/sweep.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include <fcntl.h>
#include <unistd.h>

#include "cablelash/core/budget.hpp"
#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/io/file_io.hpp"
#include "cablelash/io/open_files.hpp"
#include "cablelash/eval/sweep_summary.hpp"
#include "sweep_parts.hpp"

namespace cablelash {

using namespace sweep_detail;

// ---------------------------------------------------------------- merge

MergeReport merge_sweep_files(const std::vector<std::string>& paths, const std::string& output) {
  OutputSet out;
  for (const std::string& p : paths) out.add_input(p, "the shard");
  out.declare(output, "-o");
  out.check();
  MergeReport report = merge_sweep_files(paths, output, out);
  out.commit();
  return report;
}

namespace {

/// An unnamed file for a table being made: in `output`'s folder where it can be (the
/// space is the output's), else in the temporary folder (stdout, devices).
int unnamed_spool(const std::string& output) {
  std::error_code ec;
  const std::string folder =
      output == "-" ? std::string() : std::filesystem::absolute(output, ec).parent_path().string();
  int fd = folder.empty() ? -1 : ::open(folder.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
  if (fd < 0) {
    std::FILE* spool = std::tmpfile();
    fd = spool != nullptr ? ::dup(::fileno(spool)) : -1;
    if (spool != nullptr) std::fclose(spool);
  }
  if (fd < 0) throw OutputError(output + ": cannot make a temporary file for the table: " + std::strerror(errno));
  return fd;
}

void write_whole(int fd, std::string_view text, const std::string& path) {
  while (!text.empty()) {
    const ssize_t n = ::write(fd, text.data(), text.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw OutputError(path + ": cannot write the table's temporary file: " + std::strerror(errno));
    text.remove_prefix(static_cast<std::size_t>(n));
  }
}

}  // namespace

MergeReport merge_sweep_files(const std::vector<std::string>& paths, const std::string& output, OutputSet& out,
                              const std::optional<SweepObjective>& summary, double max_memory_bytes) {
  if (paths.empty()) throw UsageError("merge: no shard files given");
  // The second pass reads every shard side by side: one open file each, the output's
  // and the program's own besides (a 1000-task Slurm array is at the usual soft limit).
  (void)require_open_files(paths.size() + 32, "merge: " + std::to_string(paths.size()) + " shards read side by side");
  // First pass: every shard's head and rows checked, one file at a time, no row held.
  // Shard I holds runs I, I + N, ... (Shard::holds), in run order as sweep writes them.
  MergeReport report;
  std::string first_path;
  std::size_t count = 1, runs = 0;
  std::map<std::size_t, std::string> shard_file;  // shard index -> file
  std::size_t missing = 0;
  std::vector<std::size_t> few_missing;  // the first few of each shard, for the message
  auto note_missing = [&](std::size_t from, std::size_t below, std::size_t step, std::size_t& shown) {
    for (std::size_t run = from; run < below; run += step, ++missing)
      if (shown < 5) few_missing.push_back(run), ++shown;
  };
  for (const std::string& path : paths) {
    SweepTableReader reader(path, false);
    const SweepFile& f = reader.head();
    const Shard s = f.shard.value_or(Shard{});
    if (first_path.empty()) {
      first_path = f.path;
      report.settings = f.settings;
      report.hash = f.hash;
      count = s.count;
      runs = f.runs;
      // Bounds before work: a reader's buffer a shard, and with many plants the
      // summary's every row (a point's objective needs its row on every plant).
      const bool held = summary && f.layout.plants;
      const double bytes = static_cast<double>(paths.size()) * 70e3 + (held ? static_cast<double>(runs) * 1200.0 : 0.0);
      require_memory({bytes,
                      message_number(static_cast<double>(paths.size())) + " shards x 70 kB" +
                          (held ? " + " + message_number(static_cast<double>(runs)) +
                                      " rows x 1200 B (the summary over plants holds every row)"
                                : std::string()),
                      {}},
                     max_memory_bytes);
    } else if (f.hash != report.hash) {
      throw DataError(f.path + ": a shard of a different sweep (settings hash " + f.hash + ", " + first_path +
                      " has " + report.hash + ")");
    }
    if (s.count != count)
      throw DataError(f.path + ": shard " + s.to_string() + " of " + std::to_string(s.count) + " shards, " +
                      first_path + " is one of " + std::to_string(count));
    if (auto [it, fresh] = shard_file.emplace(s.index, f.path); !fresh)
      throw DataError(f.path + " and " + it->second + " are both shard " + s.to_string());
    std::size_t expected = s.index;  // the next run this shard holds
    std::size_t shown = 0;
    SweepRow row;
    while (reader.next(row)) {
      const std::size_t run = row.point.run;
      if (!s.holds(run))
        throw DataError(f.path + ": run " + std::to_string(run) + " does not belong to shard " + s.to_string());
      if (run < expected)
        throw DataError(run + s.count == expected
                            ? "run " + std::to_string(run) + " is in " + f.path + " twice (duplicate grid point)"
                            : f.path + ": run " + std::to_string(run) + " after run " +
                                  std::to_string(expected - s.count) +
                                  ": the rows are not in run order (sweep writes them so; an edited table?)");
      note_missing(expected, run, s.count, shown);
      expected = run + s.count;
    }
    note_missing(expected, runs, s.count, shown);
  }
  std::string absent;
  for (std::size_t i = 0; i < count; ++i)
    if (shard_file.count(i) == 0) {
      absent += (absent.empty() ? "" : ", ") + Shard{i, count}.to_string();
      std::size_t shown = 0;
      note_missing(i, runs, count, shown);
    }
  if (missing > 0) {
    std::sort(few_missing.begin(), few_missing.end());
    const std::size_t shown = std::min<std::size_t>(5, few_missing.size());
    std::string msg = "merge: " + std::to_string(missing) + " of " + std::to_string(runs) + " runs are missing (runs";
    for (std::size_t k = 0; k < shown; ++k) msg += " " + std::to_string(few_missing[k]);
    msg += missing > shown ? " ...)" : ")";
    msg += absent.empty() ? ": a shard file is incomplete" : "; shards not given: " + absent;
    throw DataError(msg);
  }

  // Second pass: the shards side by side, run r from shard r mod N, each row to the table
  // and the summary as it is read: the table is on disk, the rows never held.
  std::vector<std::unique_ptr<SweepTableReader>> readers;
  for (const auto& [index, path] : shard_file) {
    readers.push_back(std::make_unique<SweepTableReader>(path, false));
    (void)readers.back()->head();
  }
  const TableLayout layout = TableLayout::of(report.settings);
  std::optional<SweepSummarizer> summarizer;
  if (summary) summarizer.emplace(report.settings, *summary);
  int fd = -1;
  if (!output.empty()) {
    fd = unnamed_spool(output);
    out.set_from_fd(output, fd, true);
  }
  std::string text = sweep_file_head(report.settings, runs, std::nullopt);
  SweepRow row;
  for (std::size_t run = 0; run < runs; ++run) {
    SweepTableReader& reader = *readers[run % count];
    if (!reader.next(row) || row.point.run != run)
      throw DataError(reader.file().path + ": changed while being merged (run " + std::to_string(run) + ")");
    if (fd >= 0) {
      text += format_sweep_row(row, layout);
      if (text.size() >= (std::size_t{1} << 16)) write_whole(fd, text, output), text.clear();
    }
    if (summarizer) summarizer->add(row);
  }
  if (fd >= 0) write_whole(fd, text, output);
  report.runs = runs;
  report.shards = paths.size();
  if (summarizer) report.summary = summarizer->summary();
  return report;
}

}  // namespace cablelash
