#include "cablelash/io/export_options.hpp"

#include "cablelash/core/inverse_option_rows.hpp"

namespace cablelash {

namespace {

OptionTable<ExportRequest> make_table() {
  using R = ExportRequest;
  OptionTable<R> t;
  t.push_back({.flags = "--params", .keyword = "params", .fields = {"params_file"},
               .field = FieldRef<R, std::string>([](R& r) -> std::string& { return r.params_file; }),
               .help = "parameter JSON (from identify): backlash, PI or rate-dependent PI", .required = true,
               .show_default = false});
  for (OptionRow<R>& row : inverse_option_rows<R>([](R& r) -> InverseOptions& { return r.inverse; }))
    t.push_back(std::move(row));
  t.push_back(rate_from_option_row<R>([](R& r) -> std::string& { return r.rate_from; }));
  t.push_back({.flags = "--rate", .keyword = "rate", .fields = {"rate"},
               .field = FieldRef<R, double>([](R& r) -> double& { return r.rate_hz; }), .unit = "Hz",
               .help = "the controller's fixed sample rate [Hz]", .check = OptionCheck::positive,
               .required = true, .show_default = false});
  t.push_back({.flags = "--float", .keyword = "float", .fields = {"precision"},
               .field = FieldFns<R, bool>{
                   [](R& r, const bool& single) {
                     r.precision = single ? ExportPrecision::float32 : ExportPrecision::float64;
                   },
                   [](const R& r) -> std::optional<bool> { return r.precision == ExportPrecision::float32; }},
               .help = "single precision (a backlash only; within docs/export.md's bound)", .show_default = false});
  t.push_back({.flags = "--prefix", .keyword = "prefix", .fields = {"prefix"},
               .field = FieldRef<R, std::string>([](R& r) -> std::string& { return r.prefix; }),
               .help = "prefix of the C identifiers (PREFIX_state, PREFIX_step, ...)"});
  t.push_back({.flags = "-o,--output", .keyword = "output", .fields = {"output"},
               .field = FieldRef<R, std::string>([](R& r) -> std::string& { return r.output; }),
               .help = "the C source FILE.c (its header FILE.h is written beside it)", .required = true,
               .show_default = false, .message_flag = "-o"});
  t.push_back(quiet_option_row<R>());
  return t;
}

}  // namespace

const OptionTable<ExportRequest>& export_options() {
  static const OptionTable<ExportRequest> table = make_table();
  return table;
}

}  // namespace cablelash
