// `cablelash merge`: shard tables of one sweep into the whole table (and its summary).
#include <iostream>

#include "cablelash/core/format.hpp"
#include "cablelash/core/version.hpp"
#include "cablelash/eval/sweep.hpp"
#include "cablelash/io/output_set.hpp"
#include "cablelash/io/params_io.hpp"
#include "commands.hpp"
#include "sweep_options.hpp"

namespace cablelash::cli {

namespace {

struct MergeArgs {
  std::vector<std::string> inputs;
  std::string output;
  ObjectiveArgs objective;
  double max_memory_bytes = 0.0;  //!< [bytes] --max-memory
  bool quiet = false;
};

void run_merge(const MergeArgs& a) {
  const SweepObjective objective = a.objective.objective_value();
  OutputSet out;
  for (const std::string& shard : a.inputs) out.add_input(shard, "the shard");
  out.declare(a.output, "-o");
  out.declare(a.objective.summary, "--summary");
  out.check();
  // Rows stream from the shards to the table and the summary's running reductions.
  const bool summarize = !a.objective.summary.empty();
  const MergeReport r = merge_sweep_files(a.inputs, a.output, out,
                                          summarize ? std::optional<SweepObjective>(objective) : std::nullopt,
                                          a.max_memory_bytes);
  if (summarize) {
    nlohmann::json doc = r.summary;
    doc["tool"] = "cablelash merge";
    doc["version"] = kVersion;
    doc["table"] = a.output;
    doc["merged_from"] = a.inputs;
    out.set(a.objective.summary, format_json(doc, a.objective.summary));
  }
  out.commit();
  if (!a.quiet)
    std::cerr << "cablelash merge: " << r.shards << " shard files, " << r.runs << " runs -> " << quote_for_message(a.output, 200)
              << "\n";
}

}  // namespace

void add_merge_command(CLI::App& app) {
  auto args = std::make_shared<MergeArgs>();
  CLI::App* cmd = app.add_subcommand("merge", "Join the shard tables of one sweep (refuses gaps, duplicates, "
                                              "shards of other sweeps)");
  cmd->footer("Example:\n  cablelash merge shard-*.csv -o sweep.csv --summary sweep.json\n"
              "The merged table is byte for byte the table the unsharded sweep writes. Rows stream\n"
              "(the shards read side by side), so memory does not grow with them (docs/sweep.md).");
  cmd->add_option("shards", args->inputs, "shard tables (from sweep --shard I/N)")->required();
  cmd->add_option("-o,--output", args->output, "merged table CSV ('-' = stdout)")->required();
  add_objective_options(cmd, args->objective);
  add_max_memory_option(*cmd, args->max_memory_bytes);
  cmd->add_flag("-q,--quiet", args->quiet, "no messages but errors");
  cmd->callback([args] {
    run_with_flags({{"max_saturation_fraction", "--max-saturation-fraction"}, {"max_rate_deg_s", "--max-rate"},
                    {"max_torque_Nm", "--max-torque"}, {"max_memory_bytes", "--max-memory"}},
                   [&] { run_merge(*args); });
  });
}

}  // namespace cablelash::cli
