#include "cablelash/identify/validate_options.hpp"

namespace cablelash {

namespace {

template <class T>
using Ref = FieldRef<ValidateRequest, T>;
using R = ValidateRequest;

OptionRow<R> text_row(const char* flags, const char* keyword, std::vector<std::string> fields,
                      std::function<std::string&(R&)> field, const char* help, bool show_default = false) {
  return {.flags = flags, .keyword = keyword, .fields = std::move(fields), .field = Ref<std::string>(std::move(field)),
          .help = help, .show_default = show_default};
}

OptionTable<R> make_table() {
  OptionTable<R> t;
  t.push_back({.flags = "logs", .keyword = "logs", .fields = {"logs"},
               .field = Ref<std::vector<std::string>>([](R& r) -> std::vector<std::string>& { return r.logs; }),
               .help = "Logged CSV(s) to score on", .required = true, .show_default = false, .message_flag = "LOG",
               .python_argument = true});
  t.push_back({.flags = "--params", .keyword = "params", .fields = {"params_file"},
               .field = Ref<std::string>([](R& r) -> std::string& { return r.params_file; }),
               .help = "Parameter file to score (from identify)", .show_default = false, .python_argument = true});
  t.push_back({.flags = "--cross", .keyword = "cross", .field = Ref<bool>([](R& r) -> bool& { return r.cross; }),
               .help = "Fit each log and score each fit on every log (a matrix)", .show_default = false});
  t.push_back({.flags = "--leave-one-out", .keyword = "leave_one_out",
               .field = Ref<bool>([](R& r) -> bool& { return r.leave_one_out; }),
               .help = "Fit the joint --model (pi or pi:rate: one shape, each log its own offset) on all logs but one, "
                       "score that one, for every log (a table; mean and worst)",
               .show_default = false});
  t.push_back(text_row("--model", "model", {"model", "operators"}, [](R& r) -> std::string& { return r.read.model; },
                       "--cross, --leave-one-out: the model fitted, backlash | pi[:n=K] | pi:rate[,n=K][,window=S] | "
                       "auto (--leave-one-out: pi or pi:rate)",
                       true));
  t.push_back(text_row("--offset", "offset", {"offset"}, [](R& r) -> std::string& { return r.offset; },
                       "fixed (the file's offset) | first:SECONDS (calibrated on the first SECONDS, scored after) | "
                       "track[:SECONDS] (the causal mean of measured - model over the last SECONDS, default one input "
                       "period, scored after the first)",
                       true));
  t.push_back(text_row("--input-col", "input_col", {"input_column"},
                       [](R& r) -> std::string& { return r.read.input_column; },
                       "Input column (default: the params file's)"));
  t.push_back(text_row("--output-col", "output_col", {"output_column"},
                       [](R& r) -> std::string& { return r.read.output_column; },
                       "Output column (default: the params file's)"));
  t.push_back(text_row("--time-col", "time_col", {"time_column"}, [](R& r) -> std::string& { return r.read.time_column; },
                       "Time column [s] (default: the params file's, or time/t)"));
  t.push_back({.flags = "--sample-rate", .keyword = "sample_rate", .fields = {"sample_rate_hz"},
               .field = Ref<double>([](R& r) -> double& { return r.read.sample_rate_hz; }), .unit = "Hz",
               .help = "Uniform rate [Hz] when the log has no time column", .check = OptionCheck::positive,
               .show_default = false});
  t.push_back({.flags = "--from", .keyword = "from_", .fields = {"from_s"},
               .field = Ref<std::optional<double>>([](R& r) -> std::optional<double>& { return r.read.from_s; }),
               .unit = "s", .help = "Use the rows with time >= this [s]", .check = OptionCheck::finite,
               .show_default = false});
  t.push_back({.flags = "--to", .keyword = "to", .fields = {"to_s"},
               .field = Ref<std::optional<double>>([](R& r) -> std::optional<double>& { return r.read.to_s; }),
               .unit = "s", .help = "Use the rows with time < this [s]", .check = OptionCheck::finite,
               .show_default = false});
  t.push_back({.flags = "--method", .keyword = "method", .fields = {"method"},
               .field = Ref<std::string>([](R& r) -> std::string& { return r.read.method; }),
               .help = "--cross: batch | output-error | rls | windowed",
               .choices = {"batch", "output-error", "rls", "windowed"}});
  t.push_back(text_row("--loss", "loss", {"loss"}, [](R& r) -> std::string& { return r.read.loss; },
                       "--cross: robust loss none | huber:DELTA | cauchy:DELTA", true));
  t.push_back(text_row("--input-units", "input_units", {}, [](R& r) -> std::string& { return r.input_unit; },
                       "--cross: unit of the input column (recorded; default deg)"));
  t.push_back(text_row("--output-units", "output_units", {}, [](R& r) -> std::string& { return r.output_unit; },
                       "--cross: unit of the output column (recorded; default deg)"));
  t.push_back({.flags = "-o,--output", .keyword = "output",
               .field = Ref<std::string>([](R& r) -> std::string& { return r.output; }),
               .help = "Validation JSON (every log's scores and cycles; --cross: the matrix) ('-' = stdout)",
               .python_argument = true});
  t.push_back({.flags = "--table", .keyword = "table",
               .field = Ref<std::string>([](R& r) -> std::string& { return r.table; }),
               .help = "CSV: one row per cycle of each log, or --cross's matrix", .show_default = false,
               .python_argument = true});
  t.push_back({.flags = "--threads", .keyword = "threads",
               .field = Ref<unsigned>([](R& r) -> unsigned& { return r.threads; }),
               .help = "Worker threads (0: all cores); results do not depend on it", .show_default = false});
  t.push_back(quiet_option_row<R>());
  return t;
}

}  // namespace

const OptionTable<ValidateRequest>& validate_options() {
  static const OptionTable<ValidateRequest> table = make_table();
  return table;
}

}  // namespace cablelash
