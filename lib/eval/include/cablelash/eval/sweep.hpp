#pragma once
// The ζ/ω sweep of the smooth inverse, with the baselines none / exact / zhou(k) in the
// same table: every run is one closed-loop evaluation (evaluation.hpp); a failing run is
// a row with its status, never the end of the sweep.
//
// Runs are numbered: 0 none, 1 exact, 2.. zhou for each k, then the grid ζ-major
// (run = baselines + i_ζ · n_ω + i_ω). A shard I/N holds the runs with run % N == I: a
// fixed partition whatever the thread count, balanced across the grid.
//
// An adaptive sweep (AdaptiveSweep, `sweep --adaptive rls`) runs every point through the
// adaptive loop (adaptive.hpp): the baselines with RLS off (the fixed inverse of the
// setup's backlash), the grid with online RLS, the forgetting factor λ a third axis,
// outermost: run = baselines + (i_λ · n_ζ + i_ζ) · n_ω + i_ω, each λ a whole ζ × ω grid.
//
// The table (docs/sweep.md): `#` lines (tool, the settings as one JSON line, their hash,
// the run count, the shard of a shard file, the units), a header row, one row per run in
// run order. Nothing in it depends on timing, host or threads, so an unsharded sweep and
// the merge of its shards are the same bytes. While a sweep runs its rows go to
// `<output>.partial` in run order as they finish (appended whole, one write each, through
// a bounded reorder window: no row is held longer than the runs before it take), so the
// journal is the table so far; `--resume` continues from it (a torn last line is dropped
// and redone); at the end it is copied to `<output>` (temp + rename) and removed. Rows
// are not held: the summary comes from running reductions (sweep_summary.hpp).
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cablelash/io/output_set.hpp"

#include "cablelash/core/inverse.hpp"
#include "cablelash/eval/adaptive.hpp"
#include "cablelash/eval/evaluation.hpp"
#include "cablelash/io/provenance_json.hpp"

namespace cablelash {

enum class Spacing { lin, log };
[[nodiscard]] Spacing parse_spacing(const std::string& name);  //!< "lin" | "log", UsageError otherwise
[[nodiscard]] std::string to_string(Spacing spacing);

/// One axis of the grid: n values from lo to hi (both included).
struct GridAxis {
  double lo = 1.0;
  double hi = 1.0;
  std::size_t n = 1;

  /// "LO:HI:N" (N >= 1; N = 1 needs LO = HI). UsageError naming `name` otherwise.
  [[nodiscard]] static GridAxis parse(const std::string& text, const std::string& name);
  void validate(const std::string& name, Spacing spacing) const;  //!< UsageError; log needs lo > 0
  /// lin: lo + (hi − lo) i/(n−1); log: lo (hi/lo)^(i/(n−1)); the last value is exactly hi.
  [[nodiscard]] std::vector<double> values(Spacing spacing) const;
};

/// Which share of the runs a process does.
struct Shard {
  std::size_t index = 0;  //!< [-] 0-based, < count
  std::size_t count = 1;  //!< [-] >= 1

  /// "I/N" with 0 <= I < N. UsageError otherwise.
  [[nodiscard]] static Shard parse(const std::string& text);
  /// From SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT (index = (ID − MIN) / STEP with
  /// SLURM_ARRAY_TASK_MIN and SLURM_ARRAY_TASK_STEP when set); nullopt when ID or COUNT
  /// is unset. `getenv` is injectable for tests. UsageError for values that make no shard.
  [[nodiscard]] static std::optional<Shard> from_slurm_environment(
      const std::function<const char*(const char*)>& getenv);
  [[nodiscard]] bool holds(std::size_t run) const noexcept { return run % count == index; }
  [[nodiscard]] std::string to_string() const;
};

/// The λ axis: "λ1,λ2,..." (a list, in the order given) or "LO:HI:N" (lin: λ evenly
/// spaced; log: the memories 1/(1 − λ) in a constant ratio, so HI < 1). UsageError naming
/// `name` for anything else or a λ outside (0, 1].
[[nodiscard]] std::vector<double> parse_forgetting_axis(const std::string& text, const std::string& name,
                                                        Spacing spacing);

/// The adaptive loop in a sweep: its options (the forgetting factor is the axis), the
/// plant's drift, and the λ values.
struct AdaptiveSweep {
  AdaptiveOptions options;          //!< rls, forgetting: per run (ignored here)
  BacklashDrift drift;              //!< backlash plant only
  std::vector<double> forgetting = {0.9999};  //!< [-] the λ axis, each in (0, 1], no duplicates

  void validate() const;  //!< UsageError naming the field
};

/// What defines a sweep: everything that changes its rows (recorded, hashed).
struct SweepSettings {
  EvaluationSetup setup;
  nlohmann::json desired_source;    //!< how u_d was made ({"trajectory": spec, ...} or {"file": ...})
  GridAxis zeta{0.5, 2.0, 4};       //!< [-]
  GridAxis omega{10.0, 200.0, 4};   //!< [rad/s]
  Spacing spacing = Spacing::lin;
  bool baseline_none = true;
  bool baseline_exact = true;
  std::vector<double> zhou_k = {1.0};  //!< [s/deg] one zhou baseline per k
  std::optional<AdaptiveSweep> adaptive;  //!< the adaptive loop with online RLS, λ a third axis
  /// Model plants (--plant params:A.json,params:B.json,...): every run on each, the plant
  /// outermost (run = i_plant · runs per plant + the run on one plant). Empty: the setup's
  /// own plant. Not with `adaptive` nor setup.plant_model.
  std::vector<PlantModel> plants;

  void validate() const;  //!< UsageError / DataError naming the field
};

/// The settings as recorded in the table's header (sorted keys), and their hash
/// (FNV-1a 64 of the compact JSON, 16 hex digits).
[[nodiscard]] nlohmann::json settings_json(const SweepSettings& settings);
[[nodiscard]] std::string settings_hash(const nlohmann::json& settings);

/// One run of the sweep.
struct SweepPoint {
  std::size_t run = 0;
  InverseKind kind = InverseKind::smooth;
  double k = 0.0;              //!< [s/deg] zhou only
  double zeta = 0.0;           //!< [-] smooth only
  double omega = 0.0;          //!< [rad/s] smooth only
  long zeta_index = -1;        //!< grid indices, -1 for baselines
  long omega_index = -1;
  double forgetting = 0.0;     //!< [-] λ: adaptive grid points only
  long forgetting_index = -1;  //!< -1: baselines, or not an adaptive sweep
  long plant_index = -1;       //!< index into SweepSettings::plants; -1: the setup's own plant
};
[[nodiscard]] std::vector<SweepPoint> sweep_points(const SweepSettings& settings);
[[nodiscard]] InverseOptions inverse_options(const SweepPoint& point);

/// One row of the table.
struct SweepRow {
  SweepPoint point;
  std::string status = "ok";  //!< "ok", a CVODE flag ("CV_TOO_MUCH_WORK"), "invalid" or "error"
  std::string message;        //!< why it failed ("" when ok)
  EvaluationMetrics metrics;  //!< meaningful only when ok
  std::optional<AdaptiveStats> adaptive;  //!< adaptive grid points when ok: the RLS and guard counts
  [[nodiscard]] bool ok() const noexcept { return status == "ok"; }
};

/// Evaluates one point of validated `settings` (validate() once before); failures become
/// the row's status, never an exception.
[[nodiscard]] SweepRow run_point(const SweepSettings& settings, const SweepPoint& point);

/// The params and scenario hashes of a sweep's settings (io/provenance_json.hpp), the
/// same as evaluate records for the same parameters and scenario.
[[nodiscard]] Provenance sweep_provenance(const nlohmann::json& settings);

/// The table's text pieces (each line ends with '\n').
[[nodiscard]] std::string sweep_file_head(const nlohmann::json& settings, std::size_t runs,
                                          const std::optional<Shard>& shard);
/// The columns depend on the plant (CVODE statistics) and on an adaptive sweep (λ and the
/// RLS counts), both recorded in the settings.
struct TableLayout {
  PlantKind plant = PlantKind::backlash;
  bool adaptive = false;
  bool plants = false;             //!< a "plant" column (settings "plants")
  std::string input_unit = "deg";  //!< settings "units" (absent: degrees); names the columns
  std::string output_unit = "deg";
  /// An adaptive sweep of a PI inverse (settings "pi"): its final w_1..w_K, g, d columns.
  std::size_t pi_terms = 0;
  std::vector<double> pi_thresholds;  //!< [input unit] the settings' pi thresholds (kept by RLS)
  [[nodiscard]] static TableLayout of(const nlohmann::json& settings);  //!< DataError for bad settings
};
[[nodiscard]] std::string format_sweep_row(const SweepRow& row, const TableLayout& layout);

/// A sweep table (or journal) read back.
struct SweepFile {
  std::string path;
  nlohmann::json settings;
  std::string hash;
  nlohmann::json provenance;          //!< the '# provenance:' line (null in tables written before it)
  TableLayout layout;
  std::size_t runs = 0;               //!< [-] runs of the whole sweep
  std::optional<Shard> shard;         //!< nullopt: a whole sweep
  std::vector<SweepRow> rows;         //!< in file order
  std::size_t complete_bytes = 0;     //!< [byte] length up to the last whole line
  bool torn_tail = false;             //!< the last line had no '\n' (dropped)
  bool header = false;                //!< the header row was read (a journal killed in its head has none)
};
/// Reads a table. DataError naming file:line for anything but a torn last line, which is
/// dropped (torn_tail) when `allow_torn_tail`, an error otherwise.
[[nodiscard]] SweepFile read_sweep_file(const std::string& path, bool allow_torn_tail);
/// The same, each row handed to `each` in file order instead of kept (rows stays empty):
/// a table of any size read in bounded memory.
SweepFile read_sweep_file(const std::string& path, bool allow_torn_tail, const std::function<void(SweepRow&&)>& each);

/// What "best" means: the objective, and the actuator limits a run must respect.
struct SweepObjective {
  bool rms = false;                              //!< false: max error, true: RMS error
  bool mean_over_plants = false;                 //!< many plants: false the worst plant's, true their mean
  std::optional<double> max_saturation_fraction; //!< [-]
  std::optional<double> max_rate_deg_s;          //!< [deg/s]
  std::optional<double> max_torque_Nm;           //!< [N m]
  [[nodiscard]] double value(const EvaluationMetrics& m) const noexcept {
    return rms ? m.rms_error_deg : m.max_error_deg;
  }
  [[nodiscard]] bool feasible(const EvaluationMetrics& m) const noexcept;
  void validate() const;  //!< UsageError naming the limit
};

/// Progress: (rows done, rows of this shard). Called from worker threads, serialized.
using SweepProgress = std::function<void(std::size_t done, std::size_t total)>;

struct SweepRequest {
  SweepSettings settings;
  Shard shard;                  //!< which runs
  bool shard_given = false;     //!< record the shard in the header (shard files)
  unsigned threads = 0;         //!< 0: all cores
  std::string output;           //!< the table; "-": stdout (no journal, no resume)
  bool resume = false;          //!< continue from <output>.partial
  SweepProgress progress;       //!< may be empty
  bool keep_rows = true;        //!< hold every row in SweepReport::rows (false: rows streamed only)
  /// Given: the summary by running reductions into SweepReport::summary (rows not held).
  std::optional<SweepObjective> summary;
  std::size_t keep_best = 0;    //!< with summary: keep the K best grid rows (--confirm K) in kept_rows
};

struct SweepReport {
  nlohmann::json settings;
  std::string hash;
  std::vector<SweepRow> rows;   //!< this shard's rows, in run order (request.keep_rows)
  std::size_t runs = 0;         //!< rows in the table (this shard's)
  std::size_t failed = 0;       //!< of them not ok
  nlohmann::json summary;       //!< request.summary: summarize_sweep of the rows, key for key
  std::vector<SweepRow> kept_rows;  //!< request.keep_best: the K best grid rows and the baselines
  std::size_t resumed = 0;      //!< rows taken from the journal
  std::size_t torn_dropped = 0; //!< torn last lines dropped from the journal
  std::size_t ran = 0;          //!< rows evaluated now
  unsigned threads = 0;         //!< threads used
  double wall_time_s = 0.0;     //!< [s] of the runs (metadata only)
};

/// Runs the sweep (TBB, `threads`) as described at the top: the journal is `out`'s
/// (checked with the outputs before any run), the table is given to `out` as the
/// contents of `request.output`, which the caller declared in `out` and commits.
[[nodiscard]] SweepReport run_sweep(const SweepRequest& request, OutputSet& out);

/// The same in an output set of its own (the table only), committed.
[[nodiscard]] SweepReport run_sweep(const SweepRequest& request);

/// The first line of every sweep table and journal: a journal path holding a file that
/// does not start so is not cablelash's and is never truncated or removed.
inline constexpr const char* kSweepTableMarker = "# cablelash sweep table (docs/sweep.md)\n";

/// Joins shard tables into the whole table: refuses tables of different sweeps (hash),
/// duplicate or missing runs, a row in the wrong shard, rows out of run order. Gives `out`
/// the table as the contents of `output` (declared by the caller, who commits) unless
/// `output` is "". Streams: each shard is checked in a first pass, then the shards are
/// read side by side (run r from shard r mod N) and each row goes to an unnamed file that
/// is the output at commit, and to the summary's running reductions (`summary` given), so
/// no row is held (many plants with a summary: every row, counted in the estimate against
/// `max_memory_bytes`, 0 the default limit).
struct MergeReport {
  nlohmann::json settings;
  std::string hash;
  std::size_t runs = 0;         //!< rows of the merged table (every run)
  std::size_t shards = 0;
  nlohmann::json summary;       //!< `summary` given: summarize_sweep of every row, key for key
};
[[nodiscard]] MergeReport merge_sweep_files(const std::vector<std::string>& paths, const std::string& output,
                                            OutputSet& out, const std::optional<SweepObjective>& summary = std::nullopt,
                                            double max_memory_bytes = 0.0);
/// The same in an output set of its own (the shards its inputs), committed.
[[nodiscard]] MergeReport merge_sweep_files(const std::vector<std::string>& paths, const std::string& output);

/// The whole table's text (head without shard + rows in run order).
[[nodiscard]] std::string format_sweep_table(const nlohmann::json& settings, const std::vector<SweepRow>& rows);

[[nodiscard]] nlohmann::json to_json(const EvaluationMetrics& metrics);
/// {"model": "backlash", "m", "c_r", "c_l"} or {"model": "pi", "thresholds", "weights",
/// "linear_gain", "offset"}: the numbers in their file's units.
[[nodiscard]] nlohmann::json to_json(const ModelParams& params);
[[nodiscard]] nlohmann::json to_json(const SweepRow& row);

/// Where `best` lies on an edge of the grid (settings "grid"): {"edges": [{axis, side,
/// value, flag, grid}], "message": "... widen --omega (now 10:500:20) above 500 rad/s"},
/// or null when it lies inside (an axis of one value has no edge).
[[nodiscard]] nlohmann::json best_on_edge(const nlohmann::json& grid, const SweepPoint& best);

/// The metrics' JSON keys in the params' units: a "_deg" key that would label another
/// unit loses it ("max_tracking" for mm) and "units" says each (nothing changes in degrees).
void label_metric_units(nlohmann::json& metrics, const std::string& input_unit, const std::string& output_unit);

/// The summary document: best feasible grid point, baselines beside it and the ratio
/// baseline / best of the objective, counts. With many plants (settings "plants") a grid
/// point is feasible where it is on every plant, its objective is the worst plant's (or
/// the mean over them), and "best" and each baseline carry "over_plants": the objective's
/// value and each plant's error at that point. Only the table's information (reproducible);
/// the caller adds execution details and refinement.
[[nodiscard]] nlohmann::json summarize_sweep(const nlohmann::json& settings, const std::vector<SweepRow>& rows,
                                             const SweepObjective& objective);

}  // namespace cablelash
