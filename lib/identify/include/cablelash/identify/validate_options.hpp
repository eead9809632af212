#pragma once
// `validate`'s options, declared once (core/option_table.hpp): the command line, the
// Python keywords of cablelash.validate, the messages' flag names, the recorded command
// line and docs/cli.md's options section are walked from this table.
#include "cablelash/core/option_table.hpp"
#include "cablelash/identify/validate_logs.hpp"

namespace cablelash {

/// Every option of `cablelash validate` / `cablelash.validate`, in --help's order.
[[nodiscard]] const OptionTable<ValidateRequest>& validate_options();

}  // namespace cablelash
