// `cablelash compensate`: flags to a CompensateRequest (io/compensate.hpp), the report to
// a message.
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "cablelash/core/format.hpp"
#include "cablelash/core/error.hpp"
#include "cablelash/io/compensate.hpp"
#include "cablelash/io/output_set.hpp"
#include "cli_common.hpp"
#include "commands.hpp"
#include "inverse_options.hpp"

namespace cablelash::cli {

namespace {

struct CompensateArgs {
  CompensateRequest request;
  std::string inverse = "smooth";
  double duration_s = 0.0;
  std::optional<double> m, c_r, c_l;
  bool quiet = false;
};


void run(CompensateArgs& a, const CLI::App& cmd) {
  CompensateRequest request = a.request;
  if (cmd.count("--desired") == 0 && cmd.count("--trajectory") == 0)
    throw UsageError("give --desired FILE or --trajectory SPEC");
  if (cmd.count("--trajectory") > 0 && cmd.count("--duration") == 0)
    throw UsageError("--trajectory needs --duration (seconds)");
  if (cmd.count("--duration") > 0) request.duration_s = a.duration_s;
  // --angle-units labels --m, --c-r, --c-l; a params file carries its own units (it was
  // taken and ignored).
  if (!request.params_file.empty() && cmd.count("--angle-units") > 0)
    throw UsageError("--angle-units: is the unit of --m, --c-r, --c-l; --params " +
                     quote_for_message(request.params_file, 200) + " records its own units");
  if (request.params_file.empty()) {
    if (!a.m || !a.c_r || !a.c_l) throw UsageError("give --params FILE or all of --m, --c-r, --c-l");
    request.params = BacklashParams{*a.m, *a.c_r, *a.c_l};
  }
  request.inverse.kind = parse_inverse_kind(a.inverse);
  const CompensateReport report = run_compensate(request);
  if (!a.quiet && request.output != "-")
    std::cerr << "cablelash compensate: " << report.samples << " samples, " << report.settings << " -> "
              << quote_for_message(request.output, 200) << "\n";
}

}  // namespace

const FlagNames kCompensateFlags{{"desired_file", "--desired"}, {"trajectory", "--trajectory"}, {"rate", "--rate"},
                       {"duration", "--duration"},    {"duration_s", "--duration"},    {"params_file", "--params"},
                       {"m", "--m"},                   {"c_r", "--c-r"},                {"c_l", "--c-l"},
                       {"inverse", "--inverse"},       {"k", "--k"},                    {"zeta", "--zeta"},
                       {"omega", "--omega"},           {"dead_band", "--dead-band"},
                       {"max_memory_bytes", "--max-memory"}, {"rate_from", "--rate-from"}};

void add_compensate_command(CLI::App& app) {
  auto args = std::make_shared<CompensateArgs>();
  CompensateRequest& r = args->request;
  CLI::App* cmd = app.add_subcommand("compensate", "Motor command from a desired output through a backlash inverse");
  cmd->footer(
      "Examples:\n"
      "  cablelash compensate --trajectory 'sine:amp=10,freq=0.1' --duration 30 --params params.json "
      "--inverse smooth --zeta 1 --omega 50 -o command.csv\n"
      "  cablelash compensate --desired wanted.csv --time-col 'Time' --value-col 'Angle x' "
      "--m 1 --c-r 2.4 --c-l -2.4 --inverse exact\n"
      "Trajectory terms (joined by '+'): sine:amp,freq[,phase,offset]  "
      "trapezoid:amp,start,end[,ramp]  chirp:amp,f0,f1,duration[,phase]");

  auto* desired = cmd->add_option("--desired", r.desired_file, "CSV file with the desired output");
  cmd->add_option("--time-col", r.time_column, "time column of --desired, name or 1-based index [s]")
      ->capture_default_str();
  cmd->add_option("--value-col", r.value_column, "desired-output column of --desired, name or 1-based index")
      ->capture_default_str();
  auto* traj = cmd->add_option("--trajectory", r.trajectory, "desired output as a trajectory spec");
  cmd->add_option("--rate", r.rate_hz, "sample rate for --trajectory [Hz]")->check(positive())->capture_default_str();
  cmd->add_option("--duration", args->duration_s, "duration for --trajectory [s]")->check(positive());
  desired->excludes(traj);
  traj->excludes(desired);

  auto* pfile = cmd->add_option("--params", r.params_file, "backlash parameter JSON (from identify)");
  auto* m = cmd->add_option("--m", args->m, "backlash slope [output unit / input unit]")->check(finite());
  auto* cr = cmd->add_option("--c-r", args->c_r, "right offset [input unit]")->check(finite());
  auto* cl = cmd->add_option("--c-l", args->c_l, "left offset [input unit]")->check(finite());
  pfile->excludes(m)->excludes(cr)->excludes(cl);
  add_angle_units_option(*cmd, r.angle_unit, "units of --m/--c-r/--c-l values, recorded in the output");

  add_inverse_options(*cmd, args->inverse, r.inverse);
  add_rate_from_option(*cmd, r.rate_from);
  add_output_option(*cmd, r.output, "output CSV (t, u_d, v, ...)");
  add_max_memory_option(*cmd, r.max_memory_bytes);
  add_quiet_flag(*cmd, args->quiet);

  cmd->callback([args, cmd] { run_with_flags(kCompensateFlags, [&] { run(*args, *cmd); }); });
}

}  // namespace cablelash::cli
