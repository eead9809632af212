#include "cablelash/io/compensate_options.hpp"

#include <cmath>
#include <limits>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/core/inverse_option_rows.hpp"

namespace cablelash {

namespace {

using Row = OptionRow<CompensateRequest>;

/// --m, --c-r, --c-l: one value of `params` each (the three make the model; NaN: not given yet).
Row backlash_value_row(const char* flags, const char* key, double BacklashParams::*value, const char* unit,
                       const char* help) {
  return {.flags = flags, .keyword = key, .fields = {key},
          .field = FieldFns<CompensateRequest, double>{
              [value](CompensateRequest& r, const double& x) {
                constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();
                if (!r.params) r.params = BacklashParams{kUnset, kUnset, kUnset};
                (*r.params).*value = x;
              },
              [value](const CompensateRequest& r) -> std::optional<double> {
                if (!r.params || std::isnan((*r.params).*value)) return std::nullopt;
                return (*r.params).*value;
              }},
          .unit = unit, .help = help, .check = OptionCheck::finite, .show_default = false};
}

OptionTable<CompensateRequest> make_table() {
  using R = CompensateRequest;
  OptionTable<R> t;
  t.push_back({.flags = "--desired", .keyword = "desired", .fields = {"desired_file"},
               .field = FieldRef<R, std::string>([](R& r) -> std::string& { return r.desired_file; }),
               .help = "CSV file with the desired output", .excludes = {"--trajectory"}, .show_default = false});
  t.push_back({.flags = "--time-col", .keyword = "time_col",
               .field = FieldRef<R, std::string>([](R& r) -> std::string& { return r.time_column; }),
               .help = "time column of --desired, name or 1-based index [s]"});
  t.push_back({.flags = "--value-col", .keyword = "value_col",
               .field = FieldRef<R, std::string>([](R& r) -> std::string& { return r.value_column; }),
               .help = "desired-output column of --desired, name or 1-based index"});
  t.push_back({.flags = "--trajectory", .keyword = "trajectory", .fields = {"trajectory"},
               .field = FieldRef<R, std::string>([](R& r) -> std::string& { return r.trajectory; }),
               .help = "desired output as a trajectory spec", .excludes = {"--desired"}, .show_default = false});
  t.push_back({.flags = "--rate", .keyword = "rate", .fields = {"rate"},
               .field = FieldRef<R, double>([](R& r) -> double& { return r.rate_hz; }), .unit = "Hz",
               .help = "sample rate for --trajectory [Hz]", .check = OptionCheck::positive});
  t.push_back({.flags = "--duration", .keyword = "duration", .fields = {"duration", "duration_s"},
               .field = FieldRef<R, std::optional<double>>([](R& r) -> std::optional<double>& { return r.duration_s; }),
               .unit = "s", .help = "duration for --trajectory [s]", .check = OptionCheck::positive,
               .show_default = false});
  t.push_back({.flags = "--params", .keyword = "params", .fields = {"params_file"},
               .field = FieldRef<R, std::string>([](R& r) -> std::string& { return r.params_file; }),
               .help = "backlash parameter JSON (from identify)", .excludes = {"--m", "--c-r", "--c-l"},
               .show_default = false, .python_argument = true});
  t.push_back(backlash_value_row("--m", "m", &BacklashParams::m, "output unit/input unit",
                                 "backlash slope [output unit / input unit]"));
  t.push_back(backlash_value_row("--c-r", "c_r", &BacklashParams::c_r, "input unit", "right offset [input unit]"));
  t.push_back(backlash_value_row("--c-l", "c_l", &BacklashParams::c_l, "input unit", "left offset [input unit]"));
  t.push_back({.flags = "--angle-units", .keyword = "angle_units",
               .field = FieldRef<R, AngleUnit>([](R& r) -> AngleUnit& { return r.angle_unit; }),
               .help = "units of --m/--c-r/--c-l values, recorded in the output", .choices = {"deg", "rad"}});
  for (Row& row : inverse_option_rows<R>([](R& r) -> InverseOptions& { return r.inverse; })) t.push_back(std::move(row));
  t.push_back(rate_from_option_row<R>([](R& r) -> std::string& { return r.rate_from; }));
  t.push_back({.flags = "-o,--output", .keyword = "output",
               .field = FieldRef<R, std::string>([](R& r) -> std::string& { return r.output; }),
               .help = "output CSV (t, u_d, v, ...) ('-' = stdout)", .python_argument = true});
  t.push_back(max_memory_option_row<R>());
  t.push_back(quiet_option_row<R>());
  return t;
}

}  // namespace

const OptionTable<CompensateRequest>& compensate_options() {
  static const OptionTable<CompensateRequest> table = make_table();
  return table;
}

void check_compensate_usage(const CompensateRequest& r, const std::function<bool(const std::string&)>& given) {
  if (!r.desired_t && !given("--desired") && !given("--trajectory"))
    throw UsageError("give --desired FILE or --trajectory SPEC");
  if (given("--trajectory") && !given("--duration")) throw UsageError("--trajectory needs --duration (seconds)");
  // --angle-units labels --m, --c-r, --c-l; a params file carries its own units (it was
  // taken and ignored).
  if (!r.params_file.empty() && given("--angle-units"))
    throw UsageError("--angle-units: is the unit of --m, --c-r, --c-l; --params " + quote_for_message(r.params_file, 200) +
                     " records its own units");
  if (r.params_file.empty()) {
    const bool all = r.params && !std::isnan(r.params->m) && !std::isnan(r.params->c_r) && !std::isnan(r.params->c_l);
    if (!all) throw UsageError("give --params FILE or all of --m, --c-r, --c-l");
  }
}

}  // namespace cablelash
