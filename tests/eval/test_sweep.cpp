// The sweep: grid and shards, the table (threads, shards + merge, resume from a torn
// journal give the same bytes), merge's refusals, failing points, the summary, and the
// paper's first experiment.
#include "cablelash/eval/sweep.hpp"
#include "cablelash/eval/sweep_confirm.hpp"
#include "cablelash/eval/sweep_summary.hpp"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <unistd.h>

#include <gtest/gtest.h>

#include "cablelash/core/cancel.hpp"
#include "cablelash/core/trajectory.hpp"
#include "cablelash/io/file_io.hpp"
#include "cablelash/io/params_io.hpp"
#include "error_message.hpp"
#include "put_file.hpp"
using testing_files::put_file;

namespace cablelash {
namespace {

namespace fs = std::filesystem;

/// A fresh folder per test.
fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("cablelash-sweep-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

SweepSettings small_sweep(double duration = 4.0, PlantKind plant = PlantKind::backlash) {
  SweepSettings s;
  EvaluationSetup& e = s.setup;
  e.plant = plant;
  e.scenario = load_scenario("laprotek", plant == PlantKind::cable ? std::vector<std::string>{"plant.N=6"}
                                                                     : std::vector<std::string>{});
  e.backlash = read_params_file(std::string(CABLELASH_SOURCE_DIR) + "/data/params/laprotek.json").params;
  e.load = cable_load_estimate(e.scenario.plant);
  const SampledTrajectory d = sample_trajectory(parse_trajectory("sine:amp=10,freq=0.25"), 1000.0, duration);
  e.t = d.t;
  e.u_d = d.value;
  e.settle_s = 1.0;
  s.desired_source = {{"trajectory", "sine:amp=10,freq=0.25"}};
  s.zeta = {0.5, 2.0, 3};
  s.omega = {10.0, 160.0, 3};
  s.spacing = Spacing::log;
  s.zhou_k = {0.5, 2.0};
  return s;
}

SweepReport sweep_to(const SweepSettings& s, const fs::path& out, unsigned threads = 1, Shard shard = {},
                     bool resume = false) {
  SweepRequest r;
  r.settings = s;
  r.threads = threads;
  r.shard = shard;
  r.output = out.string();
  r.resume = resume;
  return run_sweep(r);
}

TEST(Sweep, GridAxesHitTheirEndsAndLogSpacingHasAConstantRatio) {
  const GridAxis a = GridAxis::parse("5:500:5", "--omega");
  const std::vector<double> lin = a.values(Spacing::lin), log = a.values(Spacing::log);
  EXPECT_EQ(lin.front(), 5.0);
  EXPECT_EQ(lin.back(), 500.0);
  EXPECT_DOUBLE_EQ(lin[1], 5.0 + 495.0 / 4.0);
  EXPECT_EQ(log.back(), 500.0);
  for (std::size_t i = 1; i < log.size(); ++i) EXPECT_NEAR(log[i] / log[i - 1], std::sqrt(10.0), 1e-12);
  EXPECT_NE(testing::error_message<UsageError>([] { (void)GridAxis::parse("1:2", "--zeta"); }).find("LO:HI:N"),
            std::string::npos);
  EXPECT_THROW(GridAxis::parse("0:2:3", "--zeta").validate("--zeta", Spacing::lin), UsageError);
  EXPECT_THROW(GridAxis::parse("1:2:1", "--zeta").validate("--zeta", Spacing::lin), UsageError);
}

TEST(Sweep, ShardsComeFromTheFlagOrFromSlurmsArrayVariables) {
  EXPECT_EQ(Shard::parse("2/4").index, 2u);
  EXPECT_THROW((void)Shard::parse("4/4"), UsageError);
  EXPECT_THROW((void)Shard::parse("1"), UsageError);
  auto env = [](std::map<std::string, std::string> vars) {
    return [vars](const char* name) -> const char* {
      const auto it = vars.find(name);
      return it == vars.end() ? nullptr : it->second.c_str();
    };
  };
  EXPECT_FALSE(Shard::from_slurm_environment(env({})).has_value());
  const auto zero_based = Shard::from_slurm_environment(env({{"SLURM_ARRAY_TASK_ID", "3"}, {"SLURM_ARRAY_TASK_COUNT", "4"}}));
  ASSERT_TRUE(zero_based);
  EXPECT_EQ(zero_based->to_string(), "3/4");
  // --array=1-4: ids 1..4, shard = id - min.
  const auto from_one = Shard::from_slurm_environment(
      env({{"SLURM_ARRAY_TASK_ID", "1"}, {"SLURM_ARRAY_TASK_COUNT", "4"}, {"SLURM_ARRAY_TASK_MIN", "1"}}));
  EXPECT_EQ(from_one->to_string(), "0/4");
  // --array=10-16:2: ids 10, 12, 14, 16.
  const auto stepped = Shard::from_slurm_environment(env({{"SLURM_ARRAY_TASK_ID", "14"}, {"SLURM_ARRAY_TASK_COUNT", "4"},
                                                          {"SLURM_ARRAY_TASK_MIN", "10"}, {"SLURM_ARRAY_TASK_STEP", "2"}}));
  EXPECT_EQ(stepped->to_string(), "2/4");
  EXPECT_THROW((void)Shard::from_slurm_environment(
                   env({{"SLURM_ARRAY_TASK_ID", "9"}, {"SLURM_ARRAY_TASK_COUNT", "4"}, {"SLURM_ARRAY_TASK_MIN", "1"}})),
               UsageError);
  // One without the other: a job script mistake, not the whole sweep in every task.
  EXPECT_THROW((void)Shard::from_slurm_environment(env({{"SLURM_ARRAY_TASK_ID", "3"}})), UsageError);
  EXPECT_THROW((void)Shard::from_slurm_environment(env({{"SLURM_ARRAY_TASK_COUNT", "4"}})), UsageError);
}

TEST(Sweep, RunsAreBaselinesThenTheGridZetaMajor) {
  const std::vector<SweepPoint> p = sweep_points(small_sweep());
  ASSERT_EQ(p.size(), 4u + 9u);
  EXPECT_EQ(p[0].kind, InverseKind::none);
  EXPECT_EQ(p[1].kind, InverseKind::exact);
  EXPECT_EQ(p[3].kind, InverseKind::zhou);
  EXPECT_EQ(p[3].k, 2.0);
  EXPECT_EQ(p[4 + 5].zeta_index, 1);
  EXPECT_EQ(p[4 + 5].omega_index, 2);
  EXPECT_EQ(p[4 + 5].omega, 160.0);
  for (std::size_t i = 0; i < p.size(); ++i) EXPECT_EQ(p[i].run, i);
}

TEST(Sweep, TheTableIsTheSameWhateverTheThreadsAndShards) {
  const fs::path dir = scratch("same");
  const SweepSettings s = small_sweep();
  const SweepReport one = sweep_to(s, dir / "one.csv", 1);
  (void)sweep_to(s, dir / "two.csv", 2);
  const std::string text = read_file((dir / "one.csv").string());
  EXPECT_EQ(text, read_file((dir / "two.csv").string()));
  EXPECT_FALSE(fs::exists(dir / "one.csv.partial"));
  ASSERT_EQ(one.rows.size(), 13u);
  for (const SweepRow& r : one.rows) EXPECT_TRUE(r.ok()) << r.message;
  // Three shards, one of them on two threads, merged: the same bytes.
  std::vector<std::string> shards;
  for (std::size_t i = 0; i < 3; ++i) {
    shards.push_back((dir / ("shard-" + std::to_string(i) + ".csv")).string());
    const SweepReport r = sweep_to(s, shards.back(), i == 1 ? 2 : 1, Shard{i, 3});
    for (const SweepRow& row : r.rows) EXPECT_EQ(row.point.run % 3, i);
  }
  EXPECT_NE(read_file(shards[1]).find("# shard: 1/3\n"), std::string::npos);
  const MergeReport m = merge_sweep_files({shards[2], shards[0], shards[1]}, (dir / "merged.csv").string());
  EXPECT_EQ(m.runs, 13u);
  EXPECT_EQ(read_file((dir / "merged.csv").string()), text);
  // The merge's streamed summary is summarize_sweep over the whole sweep's rows held.
  OutputSet merged;
  for (const std::string& shard : shards) merged.add_input(shard, "the shard");
  const SweepObjective objective;
  const MergeReport ms = merge_sweep_files(shards, "", merged, objective);
  EXPECT_EQ(ms.summary, summarize_sweep(one.settings, one.rows, objective));
  // The table reads back as it was written.
  const SweepFile f = read_sweep_file((dir / "one.csv").string(), false);
  ASSERT_EQ(f.rows.size(), 13u);
  EXPECT_EQ(f.hash, one.hash);
  for (std::size_t i = 0; i < 13; ++i) {
    EXPECT_EQ(f.rows[i].metrics.max_error_deg, one.rows[i].metrics.max_error_deg);
    EXPECT_EQ(f.rows[i].metrics.saturation_fraction, one.rows[i].metrics.saturation_fraction);
  }
}

TEST(Sweep, MergeRefusesGapsDuplicatesAndShardsOfOtherSweeps) {
  const fs::path dir = scratch("refuse");
  const SweepSettings s = small_sweep();
  std::vector<std::string> shards;
  for (std::size_t i = 0; i < 3; ++i) {
    shards.push_back((dir / ("shard-" + std::to_string(i) + ".csv")).string());
    (void)sweep_to(s, shards.back(), 1, Shard{i, 3});
  }
  const std::string out = (dir / "merged.csv").string();
  auto merge_error = [&](const std::vector<std::string>& files) {
    return testing::data_error([&] { (void)merge_sweep_files(files, out); });
  };
  EXPECT_NE(merge_error({shards[0], shards[2]}).find("shards not given: 1/3"), std::string::npos);
  EXPECT_NE(merge_error({shards[0], shards[1], shards[1], shards[2]}).find("both shard 1/3"), std::string::npos);
  SweepSettings other = s;
  other.setup.settle_s = 1.5;
  const std::string foreign = (dir / "foreign.csv").string();
  (void)sweep_to(other, foreign, 1, Shard{1, 3});
  EXPECT_NE(merge_error({shards[0], foreign, shards[2]}).find("a shard of a different sweep"), std::string::npos);
  // A row copied into another shard's file: a duplicate grid point / wrong shard.
  std::string text = read_file(shards[0]);
  const std::string rows1 = read_file(shards[1]);
  text += rows1.substr(rows1.rfind('\n', rows1.size() - 2) + 1);
  const std::string tampered = (dir / "tampered.csv").string();
  put_file(tampered, text);
  EXPECT_NE(merge_error({tampered, shards[1], shards[2]}).find("does not belong to shard 0/3"), std::string::npos);
  // A row twice in its own shard's file.
  text = read_file(shards[0]);
  put_file(tampered, text + text.substr(text.rfind('\n', text.size() - 2) + 1));
  EXPECT_NE(merge_error({tampered, shards[1], shards[2]}).find("twice (duplicate grid point)"), std::string::npos);
  // Its last two rows swapped: merge reads shards side by side in run order, as sweep writes them.
  {
    const std::size_t last = text.rfind('\n', text.size() - 2) + 1;
    const std::size_t before = text.rfind('\n', last - 2) + 1;
    put_file(tampered, text.substr(0, before) + text.substr(last) + text.substr(before, last - before));
  }
  EXPECT_NE(merge_error({tampered, shards[1], shards[2]}).find("not in run order"), std::string::npos);
  // Edited settings no longer match their hash.
  std::string edited = read_file(shards[0]);
  edited.replace(edited.find("\"settle_s\":1"), 12, "\"settle_s\":2");
  put_file(tampered, edited);
  EXPECT_NE(merge_error({tampered, shards[1], shards[2]}).find("do not match their hash"), std::string::npos);
  EXPECT_FALSE(fs::exists(out));
}

TEST(Sweep, ResumeDropsATornLastLineAndRedoesIt) {
  const fs::path dir = scratch("resume");
  const SweepSettings s = small_sweep();
  const fs::path fresh = dir / "fresh.csv", out = dir / "sweep.csv";
  (void)sweep_to(s, fresh);
  // The journal of a killed run: the head, five whole rows in completion order, a torn row.
  const std::string table = read_file(fresh.string());
  const std::size_t body = table.find("\nrun,") + 1;
  const std::size_t head_end = table.find('\n', body) + 1;
  std::vector<std::string> lines;
  for (std::size_t p = head_end; p < table.size();) {
    const std::size_t nl = table.find('\n', p);
    lines.push_back(table.substr(p, nl + 1 - p));
    p = nl + 1;
  }
  std::string journal = table.substr(0, head_end) + lines[7] + lines[2] + lines[0] + lines[11] + lines[5];
  journal += lines[8].substr(0, lines[8].size() / 2);
  put_file(out.string() + ".partial", journal);
  const SweepReport r = sweep_to(s, out, 2, {}, true);
  EXPECT_EQ(r.resumed, 5u);
  EXPECT_EQ(r.torn_dropped, 1u);
  EXPECT_EQ(r.ran, 13u - 5u);
  EXPECT_EQ(read_file(out.string()), table);
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));
  // Resuming a finished table runs nothing; resuming with other settings is refused.
  EXPECT_EQ(sweep_to(s, out, 1, {}, true).ran, 0u);
  put_file(out.string() + ".partial", journal);
  SweepSettings other = s;
  other.zhou_k = {1.0};
  EXPECT_NE(testing::error_message<UsageError>([&] { (void)sweep_to(other, out, 1, {}, true); })
                .find("of a different sweep"),
            std::string::npos);
  EXPECT_EQ(read_file(out.string()), table) << "a refused resume leaves the finished table alone";
}

TEST(Sweep, AFailingPointIsARowWithItsStatusNotTheEndOfTheSweep) {
  const fs::path dir = scratch("fail");
  SweepSettings s = small_sweep(1.5, PlantKind::cable);
  s.setup.settle_s = 0.5;
  s.zeta = {1.0, 1.0, 1};
  s.omega = {50.0, 50.0, 1};
  s.zhou_k = {};
  s.setup.scenario.solver.max_steps = 3;  // CVODE gives up at once: CV_TOO_MUCH_WORK
  const SweepReport r = sweep_to(s, dir / "fail.csv");
  ASSERT_EQ(r.rows.size(), 3u);
  for (const SweepRow& row : r.rows) {
    EXPECT_EQ(row.status, "CV_TOO_MUCH_WORK");
    EXPECT_NE(row.message.find("t ="), std::string::npos) << row.message;
  }
  const SweepFile f = read_sweep_file((dir / "fail.csv").string(), false);
  EXPECT_EQ(f.rows[2].status, "CV_TOO_MUCH_WORK");
  const nlohmann::json summary = summarize_sweep(r.settings, r.rows, {});
  EXPECT_TRUE(summary["best"].is_null());
  EXPECT_EQ(summary["counts"]["failures"]["CV_TOO_MUCH_WORK"], 3);
}

TEST(Sweep, TheSummaryNamesTheBestFeasiblePointAndTheBaselinesRatios) {
  const fs::path dir = scratch("summary");
  const SweepReport r = sweep_to(small_sweep(), dir / "s.csv", 2);
  auto best_of = [&](const SweepObjective& o) {
    const SweepRow* best = nullptr;
    for (const SweepRow& row : r.rows)
      if (row.point.kind == InverseKind::smooth && o.feasible(row.metrics) &&
          (best == nullptr || o.value(row.metrics) < o.value(best->metrics)))
        best = &row;
    return best;
  };
  SweepObjective o;
  const nlohmann::json doc = summarize_sweep(r.settings, r.rows, o);
  const SweepRow* best = best_of(o);
  ASSERT_NE(best, nullptr);
  EXPECT_EQ(doc["best"]["run"], best->point.run);
  EXPECT_EQ(doc["baselines"].size(), 4u);
  EXPECT_DOUBLE_EQ(doc["baselines"][0]["ratio_to_best"].get<double>(),
                   r.rows[0].metrics.max_error_deg / best->metrics.max_error_deg);
  // A peak-rate limit below the best point's excludes it.
  o.max_rate_deg_s = best->metrics.peak_rate_deg_s * 0.999;
  const nlohmann::json limited = summarize_sweep(r.settings, r.rows, o);
  ASSERT_FALSE(limited["best"].is_null());
  EXPECT_NE(limited["best"]["run"], best->point.run);
  EXPECT_LE(limited["best"]["metrics"]["peak_rate_deg_s"].get<double>(), *o.max_rate_deg_s);
  EXPECT_EQ(limited["best"]["run"], best_of(o)->point.run);
  SweepObjective rms;
  rms.rms = true;
  EXPECT_EQ(summarize_sweep(r.settings, r.rows, rms)["objective"]["metric"], "rms_error_deg");
}

TEST(Sweep, TheStreamedSummaryIsTheHeldRowsSummaryAndNoRowIsHeld) {
  // The reference: summarize_sweep over every row held. The sweep streams its rows to the
  // table and sums them up as they pass (SweepSummarizer): the same document, key for key.
  const fs::path dir = scratch("streamed");
  const SweepSettings s = small_sweep();
  const SweepReport held = sweep_to(s, dir / "held.csv", 2);
  const SweepRow& best_max = *std::min_element(held.rows.begin() + 4, held.rows.end(), [](const SweepRow& a, const SweepRow& b) {
    return a.metrics.max_error_deg < b.metrics.max_error_deg;
  });
  SweepObjective plain, limited, rms;
  limited.max_rate_deg_s = best_max.metrics.peak_rate_deg_s * 0.999;  // excludes the best
  rms.rms = true;
  rms.max_saturation_fraction = 0.0;
  for (const SweepObjective& o : {plain, limited, rms}) {
    SweepRequest r;
    r.settings = s;
    r.threads = 2;
    r.output = (dir / "streamed.csv").string();
    r.keep_rows = false;
    r.summary = o;
    r.keep_best = 3;
    const SweepReport streamed = run_sweep(r);
    EXPECT_TRUE(streamed.rows.empty());
    EXPECT_EQ(streamed.runs, 13u);
    EXPECT_EQ(read_file(r.output), read_file((dir / "held.csv").string()));
    EXPECT_EQ(streamed.summary, summarize_sweep(held.settings, held.rows, o));
    // --confirm's rows: the baselines and the 3 best feasible grid rows (ties to the lower run).
    std::vector<const SweepRow*> ranked;
    for (const SweepRow& row : held.rows)
      if (row.point.kind == InverseKind::smooth && o.feasible(row.metrics)) ranked.push_back(&row);
    std::stable_sort(ranked.begin(), ranked.end(), [&](const SweepRow* a, const SweepRow* b) {
      return o.value(a->metrics) < o.value(b->metrics);
    });
    std::vector<std::size_t> want = {0, 1, 2, 3};
    for (std::size_t i = 0; i < 3 && i < ranked.size(); ++i) want.push_back(ranked[i]->point.run);
    std::sort(want.begin(), want.end());
    std::vector<std::size_t> got;
    for (const SweepRow& row : streamed.kept_rows) got.push_back(row.point.run);
    EXPECT_EQ(got, want);
  }
  // Failed rows, a tie, and the λ axis's best per λ, fed by hand.
  nlohmann::json settings = held.settings;
  settings["adaptive"] = {{"mode", "rls"}};
  settings["grid"]["lambda"] = {0.99, 0.999};
  std::vector<SweepRow> rows(held.rows.begin(), held.rows.begin() + 4);
  for (long l = 0; l < 2; ++l)
    for (std::size_t i = 4; i < held.rows.size(); ++i) {
      SweepRow row = held.rows[i];
      row.point.run = rows.size();
      row.point.forgetting = l == 0 ? 0.99 : 0.999;
      row.point.forgetting_index = l;
      if (l == 1) row.metrics.max_error_deg *= 0.5 + 0.1 * static_cast<double>(i % 3);
      if (i == 6) {
        row.status = "invalid";
        row.message = "a point that makes no sense";
      }
      rows.push_back(row);
    }
  rows[1].status = "CV_TOO_MUCH_WORK";  // a failed baseline
  rows.back().metrics.max_error_deg = rows[rows.size() - 2].metrics.max_error_deg;  // a tie: the lower run wins
  for (const SweepObjective& o : {plain, limited}) {
    SweepSummarizer streamed(settings, o);
    for (const SweepRow& row : rows) streamed.add(row);
    const nlohmann::json want = summarize_sweep(settings, rows, o);
    EXPECT_EQ(streamed.summary(), want);
    EXPECT_EQ(want["best_per_lambda"].size(), 2u);
    EXPECT_EQ(streamed.failed(), 3u);
  }
}

TEST(Sweep, CtrlCStopsTheSweepWithOnlyWholeRunsInItsJournal) {
  // Cancel (Ctrl-C in Python, cancel.hpp) after 3 rows: the runs in flight stop at their
  // next check and are not rows (they were "error: cancelled" rows, kept by --resume).
  // Exactly 3 rows, however the threads are scheduled (a loaded 2-core CI once finished
  // every run in flight before the third row was written).
  const fs::path dir = scratch("cancel");
  const SweepSettings s = small_sweep();
  (void)sweep_to(s, dir / "whole.csv", 2);
  SweepRequest r;
  r.settings = s;
  r.threads = 2;
  r.output = (dir / "c.csv").string();
  r.progress = [](std::size_t done, std::size_t) {
    if (done == 3) request_cancel();
  };
  EXPECT_THROW((void)run_sweep(r), Cancelled);
  reset_cancel();
  const SweepFile journal = read_sweep_file((dir / "c.csv.partial").string(), true);
  EXPECT_EQ(journal.rows.size(), 3u);  // the stop is checked after each row is written
  for (const SweepRow& row : journal.rows) EXPECT_TRUE(row.ok()) << row.point.run << ": " << row.message;
  EXPECT_FALSE(fs::exists(dir / "c.csv"));
  r.progress = {};
  r.resume = true;
  const SweepReport resumed = run_sweep(r);
  EXPECT_EQ(resumed.resumed, journal.rows.size());
  EXPECT_EQ(read_file(r.output), read_file((dir / "whole.csv").string()));
}

TEST(Sweep, ABestOnTheGridsEdgeSaysWhichFlagToWiden) {
  const nlohmann::json grid = {{"zeta", {{"lo", 0.5}, {"hi", 2.0}, {"n", 3}}},
                               {"omega_rad_s", {{"lo", 10.0}, {"hi", 160.0}, {"n", 3}}},
                               {"spacing", "log"}};
  SweepPoint inside{0, InverseKind::smooth, 0, 1.0, 40.0, 1, 1};
  EXPECT_TRUE(best_on_edge(grid, inside).is_null());
  SweepPoint high_omega{0, InverseKind::smooth, 0, 1.0, 160.0, 1, 2};
  const nlohmann::json e = best_on_edge(grid, high_omega);
  ASSERT_EQ(e["edges"].size(), 1u);
  EXPECT_EQ(e["edges"][0]["flag"], "--omega");
  EXPECT_EQ(e["edges"][0]["side"], "high");
  EXPECT_NE(e["message"].get<std::string>().find("widen --omega (now 10:160:3) above 160 rad/s"), std::string::npos)
      << e["message"];
  SweepPoint corner{0, InverseKind::smooth, 0, 0.5, 10.0, 0, 0};
  const nlohmann::json c = best_on_edge(grid, corner);
  ASSERT_EQ(c["edges"].size(), 2u);
  EXPECT_EQ(c["edges"][0]["flag"], "--zeta");
  EXPECT_EQ(c["edges"][0]["side"], "low");
  // An axis of one value is the user's choice: no edge.
  nlohmann::json fixed = grid;
  fixed["zeta"]["n"] = 1;
  SweepPoint one{0, InverseKind::smooth, 0, 0.5, 40.0, 0, 1};
  EXPECT_TRUE(best_on_edge(fixed, one).is_null());
}

// The K best screening points run again on the cable plant: each confirmed row is what
// the cable plant gives at that point (run_point on a cable setup, computed here), the
// ranks order the confirmed errors, and the recommendation is the confirmed best.
TEST(Sweep, ConfirmReEvaluatesTheBestPointsOnTheCablePlantAndRanksThem) {
  const fs::path dir = scratch("confirm");
  const SweepSettings s = small_sweep(3.0);
  const SweepReport r = sweep_to(s, dir / "s.csv", 2);
  SweepObjective o;
  const ConfirmReport c = confirm_sweep(s, r.rows, o, ConfirmRequest{3, PlantKind::cable});
  ASSERT_EQ(c.points.size(), 3u);
  EXPECT_EQ(c.baselines.size(), 2u);  // none, exact
  SweepSettings cable = s;
  cable.setup.plant = PlantKind::cable;
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    EXPECT_EQ(c.points[i].screening_rank, i + 1);
    if (i > 0) {
      EXPECT_LE(c.points[i - 1].screening.metrics.max_error_deg, c.points[i].screening.metrics.max_error_deg);
    }
    const SweepRow again = run_point(cable, c.points[i].screening.point);
    EXPECT_EQ(again.metrics.max_error_deg, c.points[i].confirmed.metrics.max_error_deg);
  }
  ASSERT_TRUE(c.best.has_value());
  EXPECT_EQ(c.points[*c.best].confirmed_rank.value_or(0), 1u);
  for (const ConfirmedPoint& p : c.points)
    if (p.confirmed_rank) {
      EXPECT_LE(c.points[*c.best].confirmed.metrics.max_error_deg, p.confirmed.metrics.max_error_deg);
    }
  const nlohmann::json j = to_json(c, o);
  EXPECT_EQ(j["plant"], "cable");
  EXPECT_EQ(j["screening_plant"], "backlash");
  EXPECT_EQ(j["points"].size(), 3u);
  EXPECT_EQ(j["best"]["run"], c.points[*c.best].screening.point.run);
  EXPECT_DOUBLE_EQ(j["baselines"][0]["ratio_to_best"].get<double>(),
                   c.baselines[0].confirmed.metrics.max_error_deg / c.points[*c.best].confirmed.metrics.max_error_deg);
  // Confirming on the sweep's own plant, or with K 0, is a usage error.
  EXPECT_THROW((void)confirm_sweep(s, r.rows, o, ConfirmRequest{3, PlantKind::backlash}), UsageError);
  EXPECT_THROW((void)confirm_sweep(s, r.rows, o, ConfirmRequest{0, PlantKind::cable}), UsageError);
}

/// small_sweep with online RLS from no knowledge, λ a third axis.
SweepSettings adaptive_sweep() {
  SweepSettings s = small_sweep(8.0);
  s.setup.settle_s = 4.0;  // RLS has seen both ways by then
  s.zeta = {0.7, 1.4, 2};
  s.omega = {30.0, 90.0, 2};
  s.zhou_k = {1.0};
  AdaptiveSweep a;
  a.options.initial = {1.0, 0.0, 0.0};
  a.options.update_rate_hz = 20.0;
  a.options.min_updates = 100;
  a.forgetting = {0.999, 0.9999};
  s.adaptive = a;
  return s;
}

TEST(AdaptiveSweep, TheForgettingAxisIsAListOrAGridWhoseLogSpacingIsOfTheMemory) {
  EXPECT_EQ(parse_forgetting_axis("0.999,0.9999,1", "--forgetting", Spacing::lin),
            (std::vector<double>{0.999, 0.9999, 1.0}));
  const std::vector<double> lin = parse_forgetting_axis("0.99:0.999:3", "--forgetting", Spacing::lin);
  ASSERT_EQ(lin.size(), 3u);
  EXPECT_DOUBLE_EQ(lin[1], 0.9945);
  // log: the memories 1/(1 − λ) 100, 1000, 10000.
  const std::vector<double> log = parse_forgetting_axis("0.99:0.9999:3", "--forgetting", Spacing::log);
  ASSERT_EQ(log.size(), 3u);
  EXPECT_EQ(log.front(), 0.99);
  EXPECT_EQ(log.back(), 0.9999);
  EXPECT_NEAR(1.0 / (1.0 - log[1]), 1000.0, 1e-9);
  auto error = [](const std::string& text, Spacing spacing) {
    return testing::error_message<UsageError>([&] { (void)parse_forgetting_axis(text, "--forgetting", spacing); });
  };
  EXPECT_NE(error("0.999,1.5", Spacing::lin).find("--forgetting: a forgetting factor must be in (0, 1], got 1.5"),
            std::string::npos);
  EXPECT_NE(error("0,0.9", Spacing::lin).find("(0, 1]"), std::string::npos);
  EXPECT_NE(error("0.9,abc", Spacing::lin).find("--forgetting: expected"), std::string::npos);
  EXPECT_NE(error("0.9:0.99", Spacing::lin).find("--forgetting: expected LO:HI:N"), std::string::npos);
  EXPECT_NE(error("0.9:1:3", Spacing::log).find("HI < 1"), std::string::npos);
  SweepSettings twice = adaptive_sweep();
  twice.adaptive->forgetting = {0.999, 0.999};
  EXPECT_NE(testing::error_message<UsageError>([&] { twice.validate(); }).find("given twice"), std::string::npos);
}

TEST(AdaptiveSweep, LambdaIsTheOutermostAxisAndEachRowIsTheAdaptiveLoopOnItsPoint) {
  const SweepSettings s = adaptive_sweep();
  const std::vector<SweepPoint> p = sweep_points(s);
  ASSERT_EQ(p.size(), 3u + 2u * 2u * 2u);
  // run = baselines + (i_λ n_ζ + i_ζ) n_ω + i_ω
  EXPECT_EQ(p[3 + (1 * 2 + 0) * 2 + 1].forgetting, 0.9999);
  EXPECT_EQ(p[3 + (1 * 2 + 0) * 2 + 1].forgetting_index, 1);
  EXPECT_EQ(p[3 + (1 * 2 + 0) * 2 + 1].zeta, 0.7);
  EXPECT_EQ(p[3 + (1 * 2 + 0) * 2 + 1].omega, 90.0);
  EXPECT_EQ(p[0].forgetting_index, -1);

  const fs::path dir = scratch("adaptive");
  const SweepReport one = sweep_to(s, dir / "one.csv", 1);
  ASSERT_EQ(one.rows.size(), p.size());
  for (const SweepRow& r : one.rows) {
    ASSERT_TRUE(r.ok()) << r.message;
    if (r.point.kind != InverseKind::smooth) {
      // Baselines: the fixed inverse of the setup's backlash, evaluate()'s bit for bit.
      EXPECT_FALSE(r.adaptive.has_value());
      const EvaluationMetrics ref = evaluate_metrics(s.setup, inverse_options(r.point));
      EXPECT_EQ(r.metrics.max_error_deg, ref.max_error_deg) << r.point.run;
      EXPECT_EQ(r.metrics.rms_error_deg, ref.rms_error_deg) << r.point.run;
      continue;
    }
    // Grid points: the adaptive loop with the λ of the axis as given.
    AdaptiveOptions o = s.adaptive->options;
    o.forgetting = r.point.forgetting_index == 0 ? 0.999 : 0.9999;
    InverseOptions inv;
    inv.zeta = r.point.zeta_index == 0 ? 0.7 : 1.4;
    inv.omega = r.point.omega_index == 0 ? 30.0 : 90.0;
    const AdaptiveReport ref = evaluate_adaptive(s.setup, inv, o);
    EXPECT_EQ(r.metrics.max_error_deg, ref.run.metrics.max_error_deg) << r.point.run;
    EXPECT_EQ(r.metrics.peak_torque_Nm, ref.run.metrics.peak_torque_Nm) << r.point.run;
    ASSERT_TRUE(r.adaptive.has_value());
    EXPECT_EQ(r.adaptive->accepted, ref.stats.accepted);
    EXPECT_EQ(r.adaptive->held_warmup, ref.stats.held_warmup);
    EXPECT_EQ(r.adaptive->final_estimate.c_r, ref.stats.final_estimate.c_r);
    EXPECT_GT(r.adaptive->accepted, 0u) << "RLS took over from no knowledge";
  }
  // The two λ differ (the axis is not ignored), and RLS from no knowledge beats none.
  EXPECT_NE(one.rows[3].metrics.rms_error_deg, one.rows[3 + 4].metrics.rms_error_deg);
  for (std::size_t run = 3; run < one.rows.size(); ++run)
    EXPECT_LT(one.rows[run].metrics.max_error_deg, 0.5 * one.rows[0].metrics.max_error_deg) << run;

  // Threads, shards + merge, a resumed journal: the same bytes; it reads back as written.
  const std::string text = read_file((dir / "one.csv").string());
  EXPECT_NE(text.find(",omega_index,lambda,lambda_index,status,"), std::string::npos);
  EXPECT_NE(text.find(",window_samples,rls_updates,offered,accepted,held_warmup,"), std::string::npos);
  (void)sweep_to(s, dir / "two.csv", 2);
  EXPECT_EQ(read_file((dir / "two.csv").string()), text);
  std::vector<std::string> shards;
  for (std::size_t i = 0; i < 3; ++i) {
    shards.push_back((dir / ("shard-" + std::to_string(i) + ".csv")).string());
    (void)sweep_to(s, shards.back(), i == 1 ? 2 : 1, Shard{i, 3});
  }
  (void)merge_sweep_files({shards[1], shards[2], shards[0]}, (dir / "merged.csv").string());
  EXPECT_EQ(read_file((dir / "merged.csv").string()), text);
  const std::size_t body = text.find("\nrun,") + 1, head_end = text.find('\n', body) + 1;
  const std::size_t row4 = [&] {
    std::size_t q = head_end;
    for (int i = 0; i < 4; ++i) q = text.find('\n', q) + 1;
    return q;
  }();
  // The head, rows 0-3, half of row 4: a killed sweep's journal.
  put_file((dir / "resumed.csv.partial").string(), text.substr(0, row4 + 20));
  const SweepReport resumed = sweep_to(s, dir / "resumed.csv", 2, {}, true);
  EXPECT_EQ(resumed.resumed, 4u);
  EXPECT_EQ(resumed.torn_dropped, 1u);
  EXPECT_EQ(read_file((dir / "resumed.csv").string()), text);
  const SweepFile f = read_sweep_file((dir / "one.csv").string(), false);
  EXPECT_TRUE(f.layout.adaptive);
  EXPECT_EQ(format_sweep_table(f.settings, f.rows), text.substr(head_end));
  // Another λ axis is another sweep.
  SweepSettings other = s;
  other.adaptive->forgetting = {0.999, 0.99999};
  EXPECT_NE(settings_hash(settings_json(other)), one.hash);
  // A sweep without it keeps its settings and columns.
  const nlohmann::json plain = settings_json(small_sweep());
  EXPECT_FALSE(plain.contains("adaptive"));
  EXPECT_FALSE(plain["grid"].contains("lambda"));
  EXPECT_EQ(sweep_file_head(plain, 13, std::nullopt).find("lambda"), std::string::npos);

  // The summary: the best over all λ, and each λ's best.
  const nlohmann::json doc = summarize_sweep(one.settings, one.rows, {});
  const SweepRow* best = nullptr;
  const SweepRow* best_of[2] = {nullptr, nullptr};
  for (const SweepRow& r : one.rows) {
    if (r.point.kind != InverseKind::smooth) continue;
    if (!best || r.metrics.max_error_deg < best->metrics.max_error_deg) best = &r;
    const SweepRow*& b = best_of[r.point.forgetting_index];
    if (!b || r.metrics.max_error_deg < b->metrics.max_error_deg) b = &r;
  }
  EXPECT_EQ(doc["best"]["run"], best->point.run);
  EXPECT_EQ(doc["best"]["lambda"], best->point.forgetting);
  EXPECT_EQ(doc["best"]["adaptive"]["accepted"], best->adaptive->accepted);
  ASSERT_EQ(doc["best_per_lambda"].size(), 2u);
  EXPECT_EQ(doc["best_per_lambda"][0]["run"], best_of[0]->point.run);
  EXPECT_EQ(doc["best_per_lambda"][1]["run"], best_of[1]->point.run);
  EXPECT_EQ(doc["grid"]["lambda"], (std::vector<double>{0.999, 0.9999}));
}

TEST(AdaptiveSweep, APiInversesRowsAreTheAdaptiveLoopOnTheirPointAndApproachThePlantsWeights) {
  // A PI inverse of wrong weights (r = 1, 3, 6 deg) on a PI plant of the same thresholds:
  // every grid row is evaluate_adaptive on its point, its final w_1..w_3, g, d those of
  // evaluate's estimates to the bit, and near the plant's (docs/models.md: 0.03 on w, g).
  const PiParams plant{{1.0, 3.0, 6.0}, {0.40, 0.30, 0.25}, 0.10, 0.5};
  const PiParams initial{{1.0, 3.0, 6.0}, {0.20, 0.50, 0.10}, 0.25, 0.0};
  SweepSettings s = small_sweep(30.0);
  const SampledTrajectory d = sample_trajectory(parse_trajectory("sine:amp=10,freq=0.1"), 1000.0, 30.0);
  s.setup.t = d.t;
  s.setup.u_d = d.value;
  s.desired_source = {{"trajectory", "sine:amp=10,freq=0.1"}};
  s.setup.settle_s = 20.0;
  s.setup.backlash = {1.0, 0.0, 0.0};
  s.setup.load.coulomb_torque = 0.0;  // a PI plant has no band for the cable's friction to act across
  s.setup.inverse_pi = initial;
  s.setup.plant_model = PlantModel{plant, "plant.json", "0"};
  s.zhou_k = {};
  s.zeta = {1.0, 1.0, 1};
  s.omega = {30.0, 50.0, 2};
  AdaptiveSweep a;
  a.forgetting = {0.9999};
  s.adaptive = a;
  const fs::path dir = scratch("adaptive-pi");
  const SweepReport one = sweep_to(s, dir / "one.csv", 1);
  ASSERT_EQ(one.rows.size(), 4u);
  const std::string text = read_file((dir / "one.csv").string());
  EXPECT_NE(text.find(",covariance_resets,final_w_1,final_w_2,final_w_3,final_g,final_d,message\n"), std::string::npos)
      << text.substr(0, 2000);
  for (const SweepRow& r : one.rows) {
    ASSERT_TRUE(r.ok()) << r.message;
    AdaptiveOptions o;
    o.rls = r.point.kind == InverseKind::smooth;
    if (!o.rls) {
      // Baselines: the params' PI fixed, through the same loop.
      EXPECT_FALSE(r.adaptive.has_value());
      const AdaptiveReport ref = evaluate_adaptive(s.setup, inverse_options(r.point), o);
      EXPECT_EQ(r.metrics.max_error_deg, ref.run.metrics.max_error_deg) << r.point.run;
      continue;
    }
    o.forgetting = 0.9999;
    InverseOptions inv;
    inv.zeta = 1.0;
    inv.omega = r.point.omega_index == 0 ? 30.0 : 50.0;
    const AdaptiveReport ref = evaluate_adaptive(s.setup, inv, o);
    EXPECT_EQ(r.metrics.max_error_deg, ref.run.metrics.max_error_deg) << r.point.run;
    ASSERT_TRUE(r.adaptive && r.adaptive->final_pi && ref.stats.final_pi);
    const PiParams& got = *r.adaptive->final_pi;
    EXPECT_EQ(got.weights, ref.stats.final_pi->weights);
    EXPECT_EQ(got.linear_gain, ref.stats.final_pi->linear_gain);
    EXPECT_EQ(got.offset, ref.stats.final_pi->offset);
    EXPECT_EQ(r.adaptive->accepted, ref.stats.accepted);
    // The row's text: the estimates CSV's last row in use (w_1..w_3, g, d) as numbers.
    std::string want;
    for (double w : ref.estimates.back().pi_used) want += "," + format_number(w);
    EXPECT_NE(text.find(want + ",\"\"\n"), std::string::npos) << want;
    for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(got.weights[i], plant.weights[i], 0.03) << "w_" << i + 1;
    EXPECT_NEAR(got.linear_gain, plant.linear_gain, 0.03);
    EXPECT_NEAR(got.offset, plant.offset, 0.2);
  }
  // Reads back as written; threads, shards + merge give the same bytes.
  const SweepFile f = read_sweep_file((dir / "one.csv").string(), false);
  ASSERT_TRUE(f.rows[2].adaptive && f.rows[2].adaptive->final_pi);
  EXPECT_EQ(f.rows[2].adaptive->final_pi->weights, one.rows[2].adaptive->final_pi->weights);
  EXPECT_EQ(format_sweep_table(f.settings, f.rows), format_sweep_table(one.settings, one.rows));
  (void)sweep_to(s, dir / "two.csv", 2);
  EXPECT_EQ(read_file((dir / "two.csv").string()), text);
  (void)sweep_to(s, dir / "s0.csv", 1, Shard{0, 2});
  (void)sweep_to(s, dir / "s1.csv", 2, Shard{1, 2});
  (void)merge_sweep_files({(dir / "s1.csv").string(), (dir / "s0.csv").string()}, (dir / "m.csv").string());
  EXPECT_EQ(read_file((dir / "m.csv").string()), text);
  // The settings: the initial PI, not a backlash's initial m, c_r, c_l.
  EXPECT_FALSE(one.settings["adaptive"].contains("initial_deg"));
  EXPECT_EQ(one.settings["adaptive"]["initial_pi"]["weights"], nlohmann::json(initial.weights));
  const nlohmann::json doc = summarize_sweep(one.settings, one.rows, {});
  EXPECT_EQ(doc["best"]["adaptive"]["final_pi"]["thresholds"], nlohmann::json(plant.thresholds));
  EXPECT_FALSE(doc["best"]["adaptive"].contains("final_estimate_deg"));
}

TEST(Sweep, ReproducesThePapersFirstExperiment) {
  // Paper, IV.A (laprotek, 10 deg at 0.1 Hz): about 2 deg without compensation, 1 deg with
  // the exact inverse, 0.2 deg with the smooth inverse at zeta = 1, omega = 50 rad/s. A sweep
  // on the cable plant over a grid that does not hold (1, 50) finds a point that is no worse
  // there and never saturates the motor. 15 s: reversals at 7.5 and 12.5 s after the settling.
  const fs::path dir = scratch("paper");
  SweepSettings s;
  EvaluationSetup& e = s.setup;
  e.plant = PlantKind::cable;
  e.scenario = load_scenario("laprotek");
  e.backlash = read_params_file(std::string(CABLELASH_SOURCE_DIR) + "/data/params/laprotek.json").params;
  e.load = cable_load_estimate(e.scenario.plant);
  const SampledTrajectory d = sample_trajectory(parse_trajectory("sine:amp=10,freq=0.1"), 1000.0, 15.0);
  e.t = d.t;
  e.u_d = d.value;
  e.settle_s = 5.0;
  s.zeta = {0.7, 1.4, 3};
  s.omega = {70.0, 280.0, 2};
  s.spacing = Spacing::log;
  s.zhou_k = {3.0};
  const SweepReport r = sweep_to(s, dir / "paper.csv", 2);
  SweepObjective limits;
  limits.max_saturation_fraction = 0.0;
  const nlohmann::json summary = summarize_sweep(r.settings, r.rows, limits);
  ASSERT_FALSE(summary["best"].is_null());
  const SweepRow& best = r.rows[summary["best"]["run"].get<std::size_t>()];
  EXPECT_EQ(best.metrics.saturation_fraction, 0.0);
  EXPECT_LT(best.metrics.peak_torque_Nm, e.scenario.plant.tau_max);

  InverseOptions paper;
  paper.zeta = 1.0;
  paper.omega = 50.0;
  const EvaluationMetrics paper_cable = evaluate_metrics(e, paper);
  EXPECT_LE(best.metrics.max_error_deg, paper_cable.max_error_deg);

  EvaluationSetup fast = e;
  fast.plant = PlantKind::backlash;
  auto fast_error = [&](const SweepPoint& p) { return evaluate_metrics(fast, inverse_options(p)).max_error_deg; };
  SweepPoint paper_point;
  paper_point.zeta = 1.0;
  paper_point.omega = 50.0;
  std::printf("%-26s %10s %10s %8s\n", "laprotek, 10 deg 0.1 Hz", "backlash", "cable", "paper");
  const char* paper_figure[] = {"2", "1", "-"};
  for (std::size_t i = 0; i < 3; ++i)
    std::printf("%-26s %10.3f %10.3f %8s\n", (to_string(r.rows[i].point.kind) + (i == 2 ? " k 3" : "")).c_str(),
                fast_error(r.rows[i].point), r.rows[i].metrics.max_error_deg, paper_figure[i]);
  std::printf("%-26s %10.3f %10.3f %8s\n", "smooth 1, 50 (paper's)", fast_error(paper_point),
              paper_cable.max_error_deg, "0.2");
  const std::string best_name = "smooth " + message_number(best.point.zeta) + ", " + message_number(best.point.omega);
  std::printf("%-26s %10.3f %10.3f %8s\n", best_name.c_str(), fast_error(best.point), best.metrics.max_error_deg, "-");
  // The paper's ordering: none > exact > smooth.
  EXPECT_NEAR(r.rows[0].metrics.max_error_deg, 2.0, 0.3);
  EXPECT_GT(r.rows[1].metrics.max_error_deg, 0.6);
  EXPECT_LT(r.rows[1].metrics.max_error_deg, 1.5);
  EXPECT_LT(paper_cable.max_error_deg, 0.2);
}

}  // namespace
}  // namespace cablelash

// ---------------------------------------------------------------- many plants (issue 15)

namespace cablelash {
namespace {

/// mm in, deg out on an ideal servo: the inverse's B and two plants, B shifted by 0.05 mm
/// and the PI of B shifted by 0.1 mm (under B's exact inverse: errors m delta = 0.1 and
/// 0.2 deg once the first stroke wiped the start).
SweepSettings catheter_like_sweep() {
  SweepSettings s;
  EvaluationSetup& e = s.setup;
  e.scenario = load_scenario("laprotek");
  e.servo = ServoParams::parse("ideal");
  e.input_unit = "mm";
  e.output_unit = "deg";
  e.backlash = {2.0, 14.0, 13.0};
  const SampledTrajectory d = sample_trajectory(parse_trajectory("sine:amp=6,freq=0.5,offset=30"), 200.0, 4.0);
  e.t = d.t;
  e.u_d = d.value;
  e.settle_s = 2.0;
  s.desired_source = {{"trajectory", "sine:amp=6,freq=0.5,offset=30"}};
  s.zeta = {0.7, 1.4, 2};
  s.omega = {20.0, 80.0, 2};
  s.zhou_k = {};
  s.plants = {PlantModel{BacklashParams{2.0, 14.05, 13.05}, "near.json", "h1"},
              PlantModel{PiParams::from_backlash(BacklashParams{2.0, 14.1, 13.1}), "far.json", "h2"}};
  return s;
}

TEST(Sweep, AServoSweepsSettingsHoldOnlyWhatItsRunsUse) {
  // A position servo drives the plant: the scenario motor's load and integrator are in
  // none of its runs, so neither in its settings nor its hash; a sweep of the motor keeps them.
  SweepSettings s = catheter_like_sweep();
  s.plants.clear();
  const nlohmann::json base = settings_json(s);
  EXPECT_FALSE(base.contains("backlash_plant"));
  SweepSettings other = s;
  other.setup.load = {0.002, 0.3};
  other.setup.integrator.exponential = false;
  other.setup.integrator.switch_steps = 8;
  EXPECT_EQ(settings_hash(settings_json(other)), settings_hash(base));
  SweepSettings motor = small_sweep();
  const nlohmann::json m = settings_json(motor);
  ASSERT_TRUE(m.contains("backlash_plant"));
  motor.setup.load.coulomb_torque *= 2.0;
  EXPECT_NE(settings_hash(settings_json(motor)), settings_hash(m));
  // A journal written before, its settings still with the load: the same sweep, resumed to
  // the same bytes (its rows written again under this head); another servo is another sweep.
  const fs::path dir = scratch("servo-journal");
  (void)sweep_to(s, dir / "whole.csv", 1);
  const std::string whole = read_file((dir / "whole.csv").string());
  nlohmann::json old = base;
  old["backlash_plant"] = {{"load_inertia_kg_m2", 0.0}, {"coulomb_torque_Nm", 0.0}, {"integrator", "exponential"},
                           {"switch_steps", 32}};
  const std::size_t settings_at = whole.find("# settings: "), hash_end = whole.find('\n', whole.find("# settings_hash: "));
  const std::size_t rows_at = whole.find("\n0,") + 1;
  std::string journal = whole.substr(0, settings_at) + "# settings: " + old.dump() + "\n# settings_hash: " +
                        settings_hash(old) + whole.substr(hash_end, rows_at - hash_end);
  std::size_t at = rows_at;
  for (int i = 0; i < 3; ++i) at = whole.find('\n', at) + 1;  // runs 0..2 done
  journal += whole.substr(rows_at, at - rows_at);
  put_file((dir / "r.csv.partial").string(), journal);
  const SweepReport resumed = sweep_to(s, dir / "r.csv", 2, {}, true);
  EXPECT_EQ(resumed.resumed, 3u);
  EXPECT_EQ(read_file((dir / "r.csv").string()), whole);
  SweepSettings bandwidth = s;
  bandwidth.setup.servo = ServoParams::parse("bandwidth=5");
  put_file((dir / "b.csv.partial").string(), journal);
  EXPECT_NE(testing::error_message<UsageError>([&] { (void)sweep_to(bandwidth, dir / "b.csv", 1, {}, true); })
                .find("is of a different sweep"),
            std::string::npos);
}

TEST(Sweep, ManyPlantsRunEveryPointOnEachAndTheTableSurvivesShardsAndMerge) {
  const fs::path dir = scratch("plants");
  const SweepSettings s = catheter_like_sweep();
  const SweepReport whole = sweep_to(s, dir / "whole.csv", 2);
  ASSERT_EQ(whole.rows.size(), 2u * (2u + 4u));
  for (const SweepRow& r : whole.rows) {
    EXPECT_TRUE(r.ok()) << r.message;
    EXPECT_EQ(r.point.plant_index, static_cast<long>(r.point.run / 6));
  }
  // B's exact inverse on each plant: m delta.
  EXPECT_NEAR(whole.rows[1].metrics.max_error_deg, 0.1, 1e-9);
  EXPECT_NEAR(whole.rows[7].metrics.max_error_deg, 0.2, 1e-9);
  std::vector<std::string> shards;
  for (std::size_t i = 0; i < 3; ++i) {
    shards.push_back((dir / ("s" + std::to_string(i) + ".csv")).string());
    (void)sweep_to(s, shards.back(), 1, Shard{i, 3});
  }
  (void)merge_sweep_files(shards, (dir / "merged.csv").string());
  const std::string text = read_file((dir / "whole.csv").string());
  EXPECT_EQ(text, read_file((dir / "merged.csv").string()));
  // The names say the units: errors in deg, the drive's tracking and rate in mm.
  EXPECT_NE(text.find(",plant,status,max_error_deg,rms_error_deg,max_tracking,peak_rate,"), std::string::npos);
  EXPECT_NE(text.find("max_tracking [mm], peak_rate [mm/s]"), std::string::npos);
  const SweepFile back = read_sweep_file((dir / "whole.csv").string(), false);
  ASSERT_EQ(back.rows.size(), whole.rows.size());
  for (std::size_t i = 0; i < back.rows.size(); ++i) EXPECT_EQ(back.rows[i].point.plant_index, whole.rows[i].point.plant_index);
}

TEST(Sweep, OverManyPlantsTheWorstOrTheMeanChoosesAndEachPlantIsListed) {
  const fs::path dir = scratch("plants-summary");
  const SweepSettings s = catheter_like_sweep();
  const SweepReport r = sweep_to(s, dir / "t.csv", 1);
  for (const bool mean : {false, true}) {
    SweepObjective o;
    o.mean_over_plants = mean;
    const nlohmann::json doc = summarize_sweep(r.settings, r.rows, o);
    // Written out here: each grid point's max error on plant 0 and 1 (runs i and i + 6).
    double best = 1e300;
    std::size_t best_run = 0;
    for (std::size_t i = 2; i < 6; ++i) {
      const double a = r.rows[i].metrics.max_error_deg, b = r.rows[i + 6].metrics.max_error_deg;
      const double v = mean ? 0.5 * (a + b) : std::max(a, b);
      if (v < best) {
        best = v;
        best_run = i;
      }
    }
    const nlohmann::json& over = doc["best"]["over_plants"];
    EXPECT_EQ(over["objective"], mean ? "mean" : "worst");
    EXPECT_DOUBLE_EQ(over["value"].get<double>(), best);
    EXPECT_EQ(doc["best"]["zeta"].get<double>(), r.rows[best_run].point.zeta);
    EXPECT_EQ(doc["best"]["omega_rad_s"].get<double>(), r.rows[best_run].point.omega);
    ASSERT_EQ(over["plants"].size(), 2u);
    EXPECT_EQ(over["plants"][1]["file"], "far.json");
    EXPECT_EQ(over["plants"][1]["model"], "pi");
    EXPECT_DOUBLE_EQ(over["plants"][1]["metrics"]["max_error_deg"].get<double>(),
                     r.rows[best_run + 6].metrics.max_error_deg);
    EXPECT_EQ(over["plants"][0]["metrics"]["units"]["tracking"], "mm");
    // The exact baseline: 0.1 and 0.2 deg, so worst 0.2 and mean 0.15.
    const nlohmann::json& exact = doc["baselines"][1];
    ASSERT_EQ(exact["inverse"], "exact");
    EXPECT_NEAR(exact["over_plants"]["value"].get<double>(), mean ? 0.15 : 0.2, 1e-9);
    EXPECT_NEAR(exact["ratio_to_best"].get<double>(), (mean ? 0.15 : 0.2) / best, 1e-9);
    EXPECT_EQ(doc["provenance"]["plant_params_hashes"], nlohmann::json::array({"h1", "h2"}));
  }
}

TEST(Sweep, APiInverseSweepsWithoutZhouAndRecordsItsModel) {
  SweepSettings s = catheter_like_sweep();
  s.plants.clear();
  s.setup.inverse_pi = PiParams::from_backlash(s.setup.backlash);
  const nlohmann::json settings = settings_json(s);
  EXPECT_EQ(settings["model"], "pi");
  EXPECT_FALSE(settings.contains("backlash_deg"));
  EXPECT_FALSE(settings.contains("backlash"));
  // The one-operator PI's inverse on its own plant is the backlash's on its own: exact 0.
  const std::vector<SweepPoint> points = sweep_points(s);
  ASSERT_EQ(points.size(), 2u + 4u);
  EXPECT_LT(run_point(s, points[1]).metrics.max_error_deg, 1e-9);
  // Online RLS estimates the PI's weights, gain and offset (AdaptiveSweep.APiInverses...);
  // the PI plant (its own params) does not drift by a model: refused before the grid.
  s.adaptive = AdaptiveSweep{};
  EXPECT_NO_THROW(s.validate());
  s.adaptive->drift.kind = BacklashDrift::Kind::relaxation;
  s.adaptive->drift.alpha = 0.1;
  s.adaptive->drift.tau_s = 10.0;
  EXPECT_NE(testing::error_message<UsageError>([&] { s.validate(); }).find("the plant model is a PI"),
            std::string::npos);
}

}  // namespace
}  // namespace cablelash

TEST(SweepSettings, HashIsFnv1a64OfTheCompactJsonWithThePublishedOffsetBasis) {
  // FNV-1a 64 (offset basis 14695981039346656037, prime 1099511628211) of the bytes
  // "null" and {"a":1}, computed apart in Python; a basis one digit short gives others.
  EXPECT_EQ(cablelash::settings_hash(nlohmann::json(nullptr)), "5b9bc4ba528108e4");
  EXPECT_EQ(cablelash::settings_hash(nlohmann::json{{"a", 1}}), "9c3e82dd6fcae8b1");
}
