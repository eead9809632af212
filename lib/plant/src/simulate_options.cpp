#include "cablelash/plant/simulate_options.hpp"

namespace cablelash {

namespace {

OptionTable<SimulateRequest> make_table() {
  using R = SimulateRequest;
  OptionTable<R> t;
  t.push_back({.flags = "--scenario", .keyword = "scenario",
               .field = FieldRef<R, std::string>([](R& r) -> std::string& { return r.scenario; }),
               .help = "Bundled scenario (laprotek, polymer) or a scenario JSON file", .python_argument = true});
  t.push_back({.flags = "--command", .keyword = "command", .fields = {"command_file"},
               .field = FieldRef<R, std::string>([](R& r) -> std::string& { return r.command_file; }),
               .help = "CSV with the motor command (columns --time-col, --command-col)", .excludes = {"--trajectory"},
               .show_default = false});
  t.push_back({.flags = "--time-col", .keyword = "time_col",
               .field = FieldRef<R, std::string>([](R& r) -> std::string& { return r.time_column; }),
               .help = "Time column of --command [s]"});
  t.push_back({.flags = "--command-col", .keyword = "command_col",
               .field = FieldRef<R, std::string>([](R& r) -> std::string& { return r.command_column; }),
               .help = "Command column of --command"});
  t.push_back({.flags = "--trajectory", .keyword = "trajectory", .fields = {"trajectory"},
               .field = FieldRef<R, std::string>([](R& r) -> std::string& { return r.trajectory; }),
               .help = "Motor command as a trajectory spec, e.g. sine:amp=10,freq=0.1 (default: the scenario's)",
               .show_default = false});
  t.push_back({.flags = "--duration", .keyword = "duration", .fields = {"duration_s"},
               .field = FieldRef<R, std::optional<double>>([](R& r) -> std::optional<double>& { return r.duration_s; }),
               .unit = "s", .help = "Simulated time [s] (default: the scenario's, or the end of --command)",
               .check = OptionCheck::positive, .show_default = false});
  t.push_back({.flags = "--rate", .keyword = "rate", .fields = {"rate_hz"},
               .field = FieldRef<R, std::optional<double>>([](R& r) -> std::optional<double>& { return r.rate_hz; }),
               .unit = "Hz", .help = "Log sample rate [Hz] (default: the scenario's)", .check = OptionCheck::positive,
               .show_default = false});
  t.push_back({.flags = "--set", .keyword = "set", .fields = {"overrides"},
               .field = FieldRef<R, std::vector<std::string>>(
                   [](R& r) -> std::vector<std::string>& { return r.overrides; }),
               .help = "Override any scenario key (docs/scenario-keys.md), e.g. --set plant.mu=0.2 --set "
                       "solver.rtol=1e-8",
               .show_default = false});
  t.push_back({.flags = "--truth", .keyword = "truth",
               .field = FieldRef<R, bool>([](R& r) -> bool& { return r.truth; }),
               .help = "Also log the true states, rates, cable end tensions and motor torque", .show_default = false});
  t.push_back({.flags = "--angle-units", .keyword = "angle_units",
               .field = FieldFns<R, AngleUnit>{
                   [](R& r, const AngleUnit& unit) { r.radians = unit == AngleUnit::rad; },
                   [](const R& r) -> std::optional<AngleUnit> { return r.radians ? AngleUnit::rad : AngleUnit::deg; }},
               .help = "Angle unit of the files and --trajectory", .choices = {"deg", "rad"}});
  t.push_back({.flags = "-o,--output", .keyword = "output",
               .field = FieldRef<R, std::string>([](R& r) -> std::string& { return r.output; }),
               .help = "Log CSV ('-' = stdout)", .python_argument = true});
  t.push_back({.flags = "--meta", .keyword = "meta",
               .field = FieldRef<R, std::string>([](R& r) -> std::string& { return r.metadata; }),
               .help = "Metadata JSON (default: <output>.meta.json; none for stdout or a device)",
               .show_default = false});
  t.push_back(max_memory_option_row<R>());
  t.push_back(quiet_option_row<R>());
  return t;
}

}  // namespace

const OptionTable<SimulateRequest>& simulate_options() {
  static const OptionTable<SimulateRequest> table = make_table();
  return table;
}

}  // namespace cablelash
