#include "cli_common.hpp"

#include <charconv>
#include <cmath>
#include <iostream>

#include "cablelash/core/budget.hpp"
#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/core/problem.hpp"

namespace cablelash::cli {

bool parse_finite(const std::string& text, double& x) {
  const char* b = text.data();
  const char* e = text.data() + text.size();
  if (b != e && *b == '+') ++b;
  const auto r = std::from_chars(b, e, x);
  return r.ec == std::errc() && r.ptr == e && std::isfinite(x);
}

namespace {

/// A validator whose message is "must be <rule>, got <text>".
CLI::Validator number_rule(std::function<bool(double)> holds, const std::string& rule, const std::string& short_rule) {
  return CLI::Validator(
      [holds = std::move(holds), rule](std::string& s) -> std::string {
        double x = 0.0;
        if (!parse_finite(s, x) || !holds(x)) return "must be " + rule + ", got " + s;
        return {};
      },
      short_rule);
}

}  // namespace

CLI::Validator finite() {
  return number_rule([](double) { return true; }, "a finite number", "NUMBER");
}

CLI::Validator positive() {
  return number_rule([](double x) { return x > 0.0; }, "a finite number > 0", "> 0");
}

CLI::Validator non_negative() {
  return number_rule([](double x) { return x >= 0.0; }, "a finite number >= 0", ">= 0");
}

CLI::Validator in_range(double lo, double hi) {
  const std::string range = "[" + message_number(lo) + ", " + message_number(hi) + "]";
  return number_rule([lo, hi](double x) { return x >= lo && x <= hi; }, "a number in " + range, range);
}

CLI::Option* add_input_argument(CLI::App& cmd, std::string& path, const std::string& what) {
  return cmd.add_option("input", path, what)->required();
}

CLI::Option* add_output_option(CLI::App& cmd, std::string& path, const std::string& what) {
  return cmd.add_option("-o,--output", path, what + " ('-' = stdout)")->capture_default_str();
}

CLI::Option* add_quiet_flag(CLI::App& cmd, bool& quiet) {
  return cmd.add_flag("-q,--quiet", quiet, "No messages but errors");
}

CLI::Option* add_max_memory_option(CLI::App& cmd, double& bytes) {
  return cmd
      .add_option_function<std::string>(
          "--max-memory", [&bytes](const std::string& text) {
            try {
              bytes = parse_memory_size(text);
            } catch (const FieldError& e) {
              throw CLI::ValidationError(e.problem().renamed("--max-memory").message());
            }
          },
          "Refuse runs estimated to need more memory than this (4G, 500M, 1e9 bytes; default: half of RAM, " +
              bytes_for_message(default_memory_limit_bytes()) + ")")
      ->type_name("SIZE");
}

const std::map<std::string, AngleUnit>& angle_unit_names() {
  static const std::map<std::string, AngleUnit> names{{"deg", AngleUnit::deg}, {"rad", AngleUnit::rad}};
  return names;
}

CLI::Option* add_angle_units_option(CLI::App& cmd, AngleUnit& unit, const std::string& what) {
  return cmd.add_option("--angle-units", unit, what)->transform(CLI::CheckedTransformer(angle_unit_names()))->default_str("deg");
}

CLI::Option* add_deprecated_option(CLI::App& cmd, const std::string& old_name, const std::string& new_name,
                                   std::string& target) {
  const std::string command = cmd.get_name();
  return cmd
      .add_option(old_name, target, "Deprecated: use " + new_name)
      ->each([command, old_name, new_name](const std::string&) {
        std::cerr << "cablelash " << command << ": " << old_name << " is deprecated, use " << new_name
                  << " (the old spelling goes away in the next minor version)\n";
      })
      ->group("Deprecated");
}

void run_with_flags(const FlagNames& flags, const std::function<void()>& work) {
  try {
    work();
  } catch (const FieldError& e) {
    if (!e.where().empty()) throw;
    auto flag_of = [&](const std::string& field) -> const std::string* {
      for (const auto& [f, flag] : flags)
        if (f == field) return &flag;
      return nullptr;
    };
    // "thresholds[1]" is the flag's second value: "--thresholds[1]" (it named no flag).
    const std::string& field = e.problem().field;
    const std::size_t bracket = field.find('[');
    const std::string base = bracket == std::string::npos ? field : field.substr(0, bracket);
    const std::string index = bracket == std::string::npos ? "" : field.substr(bracket);
    if (const std::string* flag = flag_of(base)) {
      Problem p = e.problem().renamed(*flag + index);
      for (std::string& r : p.related)
        if (const std::string* other = flag_of(r)) r = *other;
      throw UsageError(p.message());
    }
    throw;
  }
}

}  // namespace cablelash::cli
