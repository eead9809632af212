#pragma once
// `compensate`'s options, declared once (core/option_table.hpp): the command line, the
// Python keywords, the messages' flag names, the recorded command line and docs/cli.md's
// options section are walked from this table.
#include <functional>
#include <string>

#include "cablelash/core/option_table.hpp"
#include "cablelash/io/compensate.hpp"

namespace cablelash {

/// Every option of `cablelash compensate` / `cablelash.compensate`, in --help's order.
[[nodiscard]] const OptionTable<CompensateRequest>& compensate_options();

/// The rules between options the table's rows cannot state alone, in the command's words
/// (UsageError): a desired output (file, trajectory with its duration, or samples in the
/// request); --params or all of --m, --c-r, --c-l; --angle-units only with the values.
/// `given(flag)`: whether the caller gave that option (a flag or its keyword).
void check_compensate_usage(const CompensateRequest& request, const std::function<bool(const std::string&)>& given);

}  // namespace cablelash
