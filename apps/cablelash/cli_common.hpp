#pragma once
// What every subcommand shares: the input file argument, `-o FILE` ('-' = stdout), `-q`,
// `--angle-units deg|rad`, validators on numeric flags with one message shape
// ("--rate: must be a finite number > 0, got -5"), deprecated spellings that still work
// for one version with a note on stderr, and the mapping of the library's field problems
// to the flags that set those fields (exit 2 naming the flag).
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "cablelash/core/units.hpp"

namespace cablelash::cli {

// ---------------------------------------------------------------- validators

/// A finite number.
[[nodiscard]] CLI::Validator finite();
/// A finite number > 0.
[[nodiscard]] CLI::Validator positive();
/// A finite number >= 0.
[[nodiscard]] CLI::Validator non_negative();
/// A finite number in [lo, hi].
[[nodiscard]] CLI::Validator in_range(double lo, double hi);

// ---------------------------------------------------------------- shared options

/// A whole finite number, as every numeric flag takes it ("+1.5" too; no "nan", "inf").
bool parse_finite(const std::string& text, double& x);

/// The input file as the first positional argument (required).
CLI::Option* add_input_argument(CLI::App& cmd, std::string& path, const std::string& what);

/// `-o,--output FILE`; "-" (the default unless `required`) writes to stdout.
CLI::Option* add_output_option(CLI::App& cmd, std::string& path, const std::string& what);

/// `-q,--quiet`: no messages but errors.
CLI::Option* add_quiet_flag(CLI::App& cmd, bool& quiet);

/// `--max-memory SIZE` ("4G", "500M", "2GiB", "1e9" bytes): refuse a run estimated to need
/// more (default: half of physical memory). Sets `bytes`.
CLI::Option* add_max_memory_option(CLI::App& cmd, double& bytes);

/// deg and rad by name, as --angle-units takes them.
const std::map<std::string, AngleUnit>& angle_unit_names();

/// `--angle-units deg|rad` (default deg).
CLI::Option* add_angle_units_option(CLI::App& cmd, AngleUnit& unit, const std::string& what);

/// An old spelling of an option that still works: sets `target` and notes on stderr that
/// `old_name` is deprecated in favour of `new_name` (removed in the next minor version).
CLI::Option* add_deprecated_option(CLI::App& cmd, const std::string& old_name, const std::string& new_name,
                                   std::string& target);

// ---------------------------------------------------------------- field problems

/// Which flag sets which library field: {"omega", "--omega"}, {"moving.window_s", "--moving-window"}.
using FlagNames = std::vector<std::pair<std::string, std::string>>;

/// Runs `work`. A FieldError about a field in `flags` that did not come from a file
/// becomes a UsageError naming the flag ("--omega: must be a finite number > 0 [rad/s],
/// got -5", exit 2); problems in files keep their file and key (exit 65).
void run_with_flags(const FlagNames& flags, const std::function<void()>& work);

}  // namespace cablelash::cli
