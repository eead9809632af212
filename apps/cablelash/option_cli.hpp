#pragma once
// A command's option table (core/option_table.hpp) as its CLI11 options: each row one
// option bound to its request field, with the row's check as the validator whose message
// every numeric flag has ("--rate: must be a finite number > 0, got -5"), its choices,
// default and exclusions. The field -> flag names of run_with_flags come from the same rows.
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

#include "cablelash/core/option_table.hpp"
#include "cli_common.hpp"

namespace cablelash::cli {

/// The validator of a numeric check (cli_common's: one message shape).
inline CLI::Validator check_validator(OptionCheck check, double lo, double hi) {
  switch (check) {
    case OptionCheck::finite: return finite();
    case OptionCheck::positive: return positive();
    case OptionCheck::non_negative: return non_negative();
    case OptionCheck::range: return in_range(lo, hi);
    case OptionCheck::none: break;
  }
  throw std::logic_error("check_validator: no check");
}

/// Declares every row of `table` on `cmd`, bound to `request` (which must outlive the
/// parse); `app_flags` binds the rows that are the command's own (AppFlag: "--quiet").
template <class R>
void add_table_options(CLI::App& cmd, const OptionTable<R>& table, R& request,
                       const std::map<std::string, bool*>& app_flags = {}) {
  std::map<std::string, CLI::Option*> declared;  // long flag -> option, for the exclusions
  for (const OptionRow<R>& row : table) {
    const std::string flag = long_flag(row.flags);
    CLI::Option* opt = std::visit(
        [&](const auto& f) -> CLI::Option* {
          using F = std::decay_t<decltype(f)>;
          if constexpr (std::is_same_v<F, AppFlag>) {
            const auto it = app_flags.find(flag);
            if (it == app_flags.end()) throw std::logic_error("add_table_options: " + flag + " is not bound");
            return cmd.add_flag(row.flags, *it->second, row.help);
          } else if constexpr (std::is_same_v<F, FieldRef<R, bool>>) {
            return cmd.add_flag(row.flags, f(request), row.help);
          } else if constexpr (std::is_same_v<F, FieldFns<R, bool>>) {
            auto set = f.set;
            return cmd.add_flag_function(
                row.flags, [set, &request](std::int64_t count) { set(request, count > 0); }, row.help);
          } else if constexpr (std::is_same_v<F, FieldRef<R, AngleUnit>>) {
            return add_angle_units_option(cmd, f(request), row.help);
          } else if constexpr (std::is_same_v<F, FieldFns<R, AngleUnit>>) {
            auto set = f.set;
            return cmd.add_option_function<AngleUnit>(
                       row.flags, [set, &request](const AngleUnit& unit) { set(request, unit); }, row.help)
                ->transform(CLI::CheckedTransformer(angle_unit_names()))
                ->default_str("deg");
          } else if constexpr (std::is_same_v<F, FieldRef<R, double>>) {
            if (row.memory_size) return add_max_memory_option(cmd, f(request));
            return cmd.add_option(row.flags, f(request), row.help);
          } else if constexpr (std::is_same_v<F, FieldFns<R, std::string>> || std::is_same_v<F, FieldFns<R, double>>) {
            using T = std::decay_t<decltype(*f.get(request))>;
            auto set = f.set;
            CLI::Option* o = cmd.add_option_function<T>(
                row.flags, [set, &request](const T& value) { set(request, value); }, row.help);
            if (row.show_default) o->default_str(option_default(row));
            return o;
          } else {
            CLI::Option* o = cmd.add_option(row.flags, f(request), row.help);
            if (flag.rfind("-", 0) != 0) o->required();  // a positional: the input
            return o;
          }
        },
        row.field);
    if (row.check != OptionCheck::none) opt->check(check_validator(row.check, row.lo, row.hi));
    const bool angle = std::holds_alternative<FieldRef<R, AngleUnit>>(row.field) ||
                       std::holds_alternative<FieldFns<R, AngleUnit>>(row.field);
    if (!row.choices.empty() && !angle) opt->check(CLI::IsMember(row.choices));
    const bool bound = std::visit([](const auto& f) { return !is_field_fns<std::decay_t<decltype(f)>>::value; },
                                  row.field) &&
                       !option_is_switch(row);
    if (row.show_default && bound && !angle && !row.memory_size) opt->capture_default_str();
    if (row.required) opt->required();
    declared[flag] = opt;
  }
  for (const OptionRow<R>& row : table)
    for (const std::string& other : row.excludes) declared.at(long_flag(row.flags))->excludes(declared.at(other));
}

/// The field -> flag names run_with_flags maps a library problem with.
template <class R>
FlagNames table_flag_names(const OptionTable<R>& table) {
  return option_flag_names(table);
}

}  // namespace cablelash::cli
