// Running a sweep: one point, and the whole grid through a TBB pipeline into the journal (sweep.hpp).
#include "cablelash/eval/sweep.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <map>
#include <mutex>
#include <regex>

#include <sys/statvfs.h>
#include <unistd.h>

#include <tbb/parallel_pipeline.h>
#include <tbb/task_arena.h>

#include "cablelash/core/budget.hpp"
#include "cablelash/core/cancel.hpp"
#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/core/problem.hpp"
#include "cablelash/eval/sweep_summary.hpp"
#include "sweep_parts.hpp"

namespace cablelash {

using namespace sweep_detail;

InverseOptions inverse_options(const SweepPoint& p) {
  InverseOptions o;
  o.kind = p.kind;
  if (p.kind == InverseKind::zhou) o.k = p.k;
  if (p.kind == InverseKind::smooth) {
    o.zeta = p.zeta;
    o.omega = p.omega;
  }
  return o;
}

SweepRow run_point(const SweepSettings& settings, const SweepPoint& point) {
  SweepRow row;
  row.point = point;
  auto fail = [&row](std::string status, const std::string& message) {
    row.status = std::move(status);
    row.message = message;
    std::replace(row.message.begin(), row.message.end(), '\n', ' ');
    row.metrics = {};
    row.adaptive.reset();
  };
  try {
    if (settings.adaptive) {
      // Baselines: the fixed inverse of the setup's backlash through the same loop (and
      // drift); grid points: online RLS with the point's λ.
      AdaptiveOptions o = settings.adaptive->options;
      o.rls = point.forgetting_index >= 0;
      if (o.rls) {
        o.forgetting = point.forgetting;
      } else {
        o.initial = settings.setup.backlash;
        if (const auto pi = adaptive_pi(settings.setup)) o.initial_pi = pi;
      }
      AdaptiveReport r = evaluate_adaptive(settings.setup, inverse_options(point), o, settings.adaptive->drift);
      row.metrics = r.run.metrics;
      if (o.rls) row.adaptive = r.stats;
    } else if (point.plant_index >= 0) {
      EvaluationSetup on = settings.setup;  // validated with each plant in settings.validate()
      on.plant_model = settings.plants.at(static_cast<std::size_t>(point.plant_index));
      row.metrics = evaluate_metrics(on, inverse_options(point), true);
    } else {
      row.metrics = evaluate_metrics(settings.setup, inverse_options(point), true);
    }
  } catch (const Cancelled&) {
    throw;  // Ctrl-C (cancel.hpp) stops the sweep: not a failed run's row in the journal
  } catch (const SolverError& e) {
    static const std::regex flag("CV_[A-Z_]+");
    std::smatch m;
    const std::string what = e.what();
    fail(std::regex_search(what, m, flag) ? m.str() : "solver", what);
  } catch (const DataError& e) {
    fail("invalid", e.what());
  } catch (const UsageError& e) {
    fail("invalid", e.what());
  } catch (const std::exception& e) {
    fail("error", e.what());
  }
  return row;
}
// ---------------------------------------------------------------- running

SweepReport run_sweep(const SweepRequest& request) {
  OutputSet out;
  out.declare(request.output, "-o");
  SweepReport report = run_sweep(request, out);
  out.commit();
  return report;
}

SweepReport run_sweep(const SweepRequest& request, OutputSet& out) {
  const SweepSettings& settings = request.settings;
  settings.validate();
  if (request.shard.count < 1 || request.shard.index >= request.shard.count)
    throw UsageError("shard: " + request.shard.to_string() + " is not I/N with 0 <= I < N");
  if (request.output.empty()) throw UsageError("sweep: an output (-o) is needed");
  SweepReport report;
  report.settings = settings_json(settings);
  report.hash = settings_hash(report.settings);
  const SweepGrid grid(settings);
  const std::size_t total = grid.size();
  const TableLayout layout = TableLayout::of(report.settings);
  const Shard& me = request.shard;
  const std::optional<Shard> shard = me.count > 1 ? std::optional<Shard>(me) : std::nullopt;
  auto same_shard = [&](const std::optional<Shard>& s) {
    const Shard x = s.value_or(Shard{}), y = shard.value_or(Shard{});
    return x.index == y.index && x.count == y.count;
  };
  const std::string head = sweep_file_head(report.settings, total, shard);
  // This shard's runs, in run order: me.index, me.index + N, ...
  const std::size_t mine = me.index < total ? (total - me.index + me.count - 1) / me.count : 0;

  // Every row goes through here, in run order: the table (the journal, or the spool of an
  // output that has none), the summary's running reductions, the rows kept for callers.
  std::optional<SweepSummarizer> summary;
  if (request.summary) summary.emplace(report.settings, *request.summary, request.keep_best);
  std::function<void(std::string_view)> write_line;
  auto take = [&](const SweepRow& r) {
    if (summary) summary->add(r);
    if (request.keep_rows) report.rows.push_back(r);
    ++report.runs;
    if (!r.ok()) ++report.failed;
  };

  // Bounds before work: the table is on disk (the journal, then its copy at the end; or
  // the spool of stdout in the temporary folder), so the grid's size is bounded by the
  // free space there, checked with rows of the longest numbers this layout writes.
  {
    SweepRow widest;
    widest.point = {total, InverseKind::smooth, 0.0, 0.12345678901234567, 0.12345678901234567,
                    1000000, 1000000, 0.12345678901234567, 1000000, 1000000};
    for (double* x : {&widest.metrics.max_error_deg, &widest.metrics.rms_error_deg, &widest.metrics.max_tracking_deg,
                      &widest.metrics.peak_rate_deg_s, &widest.metrics.peak_torque_Nm, &widest.metrics.saturation_fraction})
      *x = 0.12345678901234567;
    widest.metrics.window_samples = 100000000;
    if (layout.adaptive) {
      AdaptiveStats a;
      a.rls_updates = a.offered = a.accepted = a.held_warmup = a.held_covariance = a.held_invalid = a.held_change =
          a.covariance_resets = 100000000;
      a.final_estimate = {0.12345678901234567, 0.12345678901234567, 0.12345678901234567};
      if (layout.pi_terms > 0)
        a.final_pi = PiParams{layout.pi_thresholds, std::vector<double>(layout.pi_terms, 0.12345678901234567),
                              0.12345678901234567, 0.12345678901234567};
      widest.adaptive = a;
    }
    if (layout.plant == PlantKind::cable) widest.metrics.solver = CvodeStats{100000000, 100000000, 100000000, 100000000,
                                                                            100000000, 100000000, 100000000};
    const double row_bytes = static_cast<double>(format_sweep_row(widest, layout).size());
    const std::string journal_at = beside(request.output, ".partial");
    const std::string folder = journal_at.empty()
                                   ? std::filesystem::temp_directory_path().string()
                                   : std::filesystem::absolute(request.output).parent_path().string();
    const double copies = journal_at.empty() ? 1.0 : 2.0;
    const double need = (static_cast<double>(head.size()) + static_cast<double>(mine) * row_bytes) * copies;
    struct statvfs fs {};
    if (::statvfs(folder.c_str(), &fs) == 0) {
      const double free_bytes = static_cast<double>(fs.f_bavail) * static_cast<double>(fs.f_frsize);
      if (need > free_bytes)
        throw OutputError(std::string(journal_at.empty() ? "-o " + quote_for_message(request.output, 200) + ": the table spooled in "
                                                         : "-o " + quote_for_message(request.output, 200) + ": the table in ") +
                          quote_for_message(folder, 200) + " needs about " + bytes_for_message(need) + " (" +
                          std::to_string(mine) + " rows of up to " + message_number(row_bytes) + " B" +
                          (journal_at.empty() ? "" : ", the journal and its copy at the end") + "), and " +
                          bytes_for_message(free_bytes) + " are free there: a smaller grid (--zeta, --omega" +
                          (layout.adaptive ? ", --forgetting" : "") + ") or --shard I/N");
    }
  }

  // Rows already done: `in_order` of them (this shard's first runs, in run order, in the
  // journal as the table has them) and `held` ones out of order (a journal of a version
  // that wrote rows in completion order), each written again in its place.
  std::size_t in_order = 0;
  std::map<std::size_t, SweepRow> held;
  // A journal goes beside a file; stdout, devices and FIFOs get none (and cannot resume).
  const std::string journal_path = beside(request.output, ".partial");
  Journal* journal = nullptr;
  if (journal_path.empty()) {
    if (request.resume) throw FieldError(Problem{"resume", "", "needs an output file, not stdout or a device"});
    out.check();
    // The table goes to an unnamed temporary file and from there to the output at commit.
    std::FILE* spool = std::tmpfile();
    const int fd = spool != nullptr ? ::dup(::fileno(spool)) : -1;
    if (spool != nullptr) std::fclose(spool);
    if (fd < 0) throw OutputError(request.output + ": cannot make a temporary file for the table: " + std::strerror(errno));
    out.set_from_fd(request.output, fd, true);
    write_line = [fd, path = request.output](std::string_view text) {
      while (!text.empty()) {
        const ssize_t n = ::write(fd, text.data(), text.size());
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) throw OutputError(path + ": cannot write the table's temporary file: " + std::strerror(errno));
        text.remove_prefix(static_cast<std::size_t>(n));
      }
    };
    write_line(head);
  } else {
    journal = &out.journal(journal_path, "the journal (-o + .partial)", kSweepTableMarker);
    out.check();  // the journal with the outputs and inputs, before any run
    write_line = [journal](std::string_view text) { journal->append(text); };
    std::error_code ec;
    const bool have_journal = journal->exists();
    const bool have_output = std::filesystem::exists(request.output, ec);
    // A table or journal to continue from: read twice, rows never all held. First whether
    // its rows are this shard's first runs in order, then the rows themselves.
    auto adopt = [&](const std::string& path, const std::string& what, bool allow_torn, bool carry) -> SweepFile {
      std::size_t expected = me.index;
      bool ordered = true;
      std::optional<std::size_t> foreign;
      SweepFile f = read_sweep_file(path, allow_torn, [&](SweepRow&& r) {
        if (!me.holds(r.point.run) && !foreign) foreign = r.point.run;
        if (ordered && r.point.run == expected) expected += me.count;
        else ordered = false;
      });
      if (!f.header) return f;
      // A journal of the same sweep whose settings still held the unused load: its rows
      // are this sweep's, written again under this head (held, as out of order).
      if (f.hash != report.hash && same_sweep_but_unused_load(f.settings, report.settings)) ordered = false;
      else if (f.hash != report.hash)
        throw UsageError(what + " is of a different sweep (settings hash " + f.hash + ", this sweep " + report.hash +
                         "): remove it or run without resuming");
      if (!same_shard(f.shard))
        throw UsageError(what + " is shard " + f.shard.value_or(Shard{}).to_string() + ", this run is shard " +
                         me.to_string());
      if (foreign)
        throw DataError(what + ": run " + std::to_string(*foreign) + " is not in shard " + me.to_string());
      (void)read_sweep_file(path, allow_torn, [&](SweepRow&& r) {
        if (ordered) {
          if (carry) journal->append(format_sweep_row(r, layout));
          take(r);
          ++in_order;
        } else {
          held.emplace(r.point.run, std::move(r));  // a duplicate (same settings: same row) counts once
        }
      });
      report.resumed = ordered ? in_order : held.size();
      return f;
    };
    if (request.resume && have_journal) {
      SweepFile f;
      try {
        f = adopt(journal_path, journal_path, true, false);
      } catch (const DataError& e) {
        throw DataError(std::string(e.what()) + "; this journal cannot be resumed: delete " + journal_path +
                        " to start the sweep over");
      }
      if (f.header && f.torn_tail) report.torn_dropped = 1;
      if (!f.header || in_order == 0) journal->start(head);  // killed in its head, or rows to write again in order
      else journal->resume_at(f.complete_bytes);
    } else {
      journal->start(head);
      // Rows of a finished table being resumed: carried into the new journal.
      if (request.resume && have_output) (void)adopt(request.output, request.output, false, true);
    }
    out.set_from_fd(request.output, journal->fd());
  }

  // The held rows go in their place among the new ones.
  auto flush_held_before = [&](std::size_t run) {
    while (!held.empty() && held.begin()->first < run) {
      write_line(format_sweep_row(held.begin()->second, layout));
      take(held.begin()->second);
      held.erase(held.begin());
    }
  };
  std::size_t finished = report.resumed;
  const auto start = std::chrono::steady_clock::now();
  const int threads = request.threads == 0 ? tbb::task_arena::automatic : static_cast<int>(request.threads);
  tbb::task_arena arena(threads);
  report.threads = static_cast<unsigned>(arena.max_concurrency());
  if (request.progress) request.progress(finished, mine);
  // A pipeline: the runs in order, evaluated in parallel, written in order. At most
  // `window` rows are in flight or finished and waiting for an earlier one: the reorder
  // window, bounded whatever the grid's size (docs/sweep.md).
  const std::size_t window = 8 * static_cast<std::size_t>(std::max(1u, report.threads));
  std::size_t next = me.index + in_order * me.count;
  struct Finished {
    SweepRow row;
    std::string line;
  };
  // Nothing is thrown through the pipeline: TBB does not destroy the rows waiting between
  // its filters when a filter throws (LeakSanitizer found them). A stop (Ctrl-C,
  // cancel.hpp) or an error is noted instead; no run starts after it, the rows after it
  // are not written, and it is thrown once the pipeline has drained. A stop is looked at
  // after each row is written, so the journal keeps exactly the rows before it, however
  // the threads ran (on a loaded machine every run in flight may finish first).
  std::atomic<bool> stopped{false};
  std::exception_ptr failure;  // the first error of a run or of writing (serial filters only)
  std::mutex failure_mutex;
  auto fail_with = [&](std::exception_ptr e) {
    const std::lock_guard<std::mutex> lock(failure_mutex);
    if (!failure) failure = std::move(e);
    stopped = true;
  };
  arena.execute([&] {
    tbb::parallel_pipeline(
        window,
        tbb::make_filter<void, SweepPoint>(tbb::filter_mode::serial_in_order,
                                           [&](tbb::flow_control& fc) {
                                             while (next < total && held.count(next) != 0) next += me.count;
                                             if (next >= total || stopped || cancel_requested()) {
                                               fc.stop();
                                               return SweepPoint{};
                                             }
                                             const SweepPoint p = grid.point(next);
                                             next += me.count;
                                             return p;
                                           }) &
            tbb::make_filter<SweepPoint, std::shared_ptr<Finished>>(
                tbb::filter_mode::parallel,
                [&](const SweepPoint& p) {
                  auto f = std::make_shared<Finished>();
                  if (stopped) return f;  // not run: dropped below
                  try {
                    f->row = run_point(settings, p);
                    f->line = format_sweep_row(f->row, layout);
                  } catch (const Cancelled&) {
                    stopped = true;
                  } catch (...) {
                    fail_with(std::current_exception());
                  }
                  return f;
                }) &
            tbb::make_filter<std::shared_ptr<Finished>, void>(tbb::filter_mode::serial_in_order,
                                                              [&](const std::shared_ptr<Finished>& f) {
                                                                if (stopped) return;  // nothing after a stop
                                                                try {
                                                                  flush_held_before(f->row.point.run);
                                                                  write_line(f->line);
                                                                  take(f->row);
                                                                  ++report.ran;
                                                                  ++finished;
                                                                  if (request.progress) request.progress(finished, mine);
                                                                } catch (...) {
                                                                  fail_with(std::current_exception());
                                                                }
                                                                if (cancel_requested()) stopped = true;
                                                              }));
  });
  if (failure) std::rethrow_exception(failure);
  if (stopped) throw Cancelled();
  flush_held_before(total);
  report.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (summary) {
    report.summary = summary->summary();
    if (request.keep_best > 0) report.kept_rows = summary->kept_rows();
  }
  return report;  // the caller's commit copies the table into place and removes the journal
}

}  // namespace cablelash
