#pragma once
// `export`'s options, declared once (core/option_table.hpp): the command line, the
// messages' flag names and docs/cli.md's options section are walked from this table; the
// inverse's rows are compensate's (core/inverse_option_rows.hpp).
#include "cablelash/core/option_table.hpp"
#include "cablelash/io/export_c.hpp"

namespace cablelash {

/// Every option of `cablelash export`, in --help's order.
[[nodiscard]] const OptionTable<ExportRequest>& export_options();

}  // namespace cablelash
