#pragma once
// `simulate`'s options, declared once (core/option_table.hpp): the command line, the
// Python keywords of cablelash.simulate, the messages' flag names, the recorded command
// line and docs/cli.md's options section are walked from this table.
#include "cablelash/core/option_table.hpp"
#include "cablelash/plant/simulate.hpp"

namespace cablelash {

/// Every option of `cablelash simulate` / `cablelash.simulate`, in --help's order.
[[nodiscard]] const OptionTable<SimulateRequest>& simulate_options();

}  // namespace cablelash
