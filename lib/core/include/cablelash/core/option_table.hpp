#pragma once
// One declaration per option of a command (docs/cli.md, "Options of"): a row gives the flag(s), the
// request field it sets, its Python keyword, type and unit, default (the request's own, as
// default-constructed), help, check and whether provenance records it. The command line
// (apps/: CLI11 options), the messages (a library field named as its flag), the Python
// keywords (python/src) and docs/cli.md's options section are all walked from the table,
// so an option added here is an option everywhere. Standard library only.
#include <array>
#include <charconv>
#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "cablelash/core/format.hpp"
#include "cablelash/core/units.hpp"

namespace cablelash {

/// What a numeric value must satisfy; the messages are the command line's
/// ("--rate: must be a finite number > 0, got -5").
enum class OptionCheck { none, finite, positive, non_negative, range };

/// A field of the request, reached from the request (nested fields: `r.inverse.zeta`).
template <class R, class T>
using FieldRef = std::function<T&(R&)>;

/// A field that is not one value of the request's: set and read through functions
/// (`--inverse`'s name onto InverseKind; `--m` into an optional BacklashParams).
template <class R, class T>
struct FieldFns {
  std::function<void(R&, const T&)> set;
  std::function<std::optional<T>(const R&)> get;  //!< nullopt: not set (not recorded)
};

/// Whether F is a FieldFns (set and get functions).
template <class F>
struct is_field_fns : std::false_type {};
template <class R, class T>
struct is_field_fns<FieldFns<R, T>> : std::true_type {};

/// The command's own switch, not the request's (`-q,--quiet`: what the command prints):
/// the app binds it, Python accepts and ignores it (a Python call prints nothing).
struct AppFlag {};

template <class R>
using OptionField =
    std::variant<AppFlag, FieldRef<R, std::string>, FieldRef<R, double>, FieldRef<R, int>, FieldRef<R, bool>,
                 FieldRef<R, std::optional<double>>, FieldRef<R, AngleUnit>, FieldFns<R, std::string>,
                 FieldFns<R, double>, FieldFns<R, bool>, FieldFns<R, AngleUnit>,
                 FieldRef<R, std::vector<std::string>>, FieldRef<R, unsigned>>;

template <class R>
struct OptionRow {
  std::string flags{};              //!< as CLI11 takes them: "-o,--output", "--rate", "input" (positional)
  std::string keyword{};            //!< the Python keyword ("" = not one: the wrapper's own argument)
  std::vector<std::string> fields{};  //!< the library's names of the field, in its messages ("rate_hz")
  OptionField<R> field{};
  std::string unit{};               //!< "s", "Hz", "rad/s", "-", "" (text)
  std::string help{};
  OptionCheck check = OptionCheck::none;
  double lo = 0.0, hi = 0.0;         //!< OptionCheck::range's bounds
  std::vector<std::string> choices{};  //!< the values a text (or the angle unit) takes; {} = any
  std::vector<std::string> excludes{}; //!< flags (long names) this one cannot be given with
  bool memory_size = false;          //!< a double given as a size ("4G", "500M", bytes)
  bool required = false;             //!< the command refuses to run without it
  bool show_default = true;          //!< --help shows the default
  bool recorded = true;              //!< in the recorded command line (provenance argv, last_command)
  std::string default_text{};        //!< "" = the default-constructed request's value
  std::string message_flag{};        //!< how messages name it ("-o"); "" = its long flag
  bool python_argument = false;      //!< a named parameter of the Python function (params, output), not **options
};

template <class R>
using OptionTable = std::vector<OptionRow<R>>;

/// `--max-memory SIZE` onto the request's max_memory_bytes: the same row in every command that
/// estimates its memory before the work.
template <class R>
OptionRow<R> max_memory_option_row() {
  return {.flags = "--max-memory", .keyword = "max_memory", .fields = {"max_memory_bytes"},
          .field = FieldRef<R, double>([](R& r) -> double& { return r.max_memory_bytes; }), .unit = "bytes",
          .help = "refuse runs estimated to need more memory than this (4G, 500M, 1e9 bytes; default: half of RAM)",
          .memory_size = true, .show_default = false, .default_text = "half of RAM"};
}

/// `-q,--quiet`: the command's own switch (no messages but errors), the same in every command.
template <class R>
OptionRow<R> quiet_option_row() {
  return {.flags = "-q,--quiet", .keyword = "quiet", .field = AppFlag{}, .help = "No messages but errors",
          .show_default = false};
}

/// "--output" of "-o,--output"; the positional's name as it is.
inline std::string long_flag(const std::string& flags) {
  std::string best;
  std::size_t start = 0;
  while (start <= flags.size()) {
    const std::size_t comma = flags.find(',', start);
    const std::string name = flags.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (best.empty() || (name.rfind("--", 0) == 0 && best.rfind("--", 0) != 0)) best = name;
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return best;
}

/// "a finite number > 0": the rule a check states in messages and in the docs.
inline std::string check_rule(OptionCheck check, double lo, double hi) {
  switch (check) {
    case OptionCheck::finite: return "a finite number";
    case OptionCheck::positive: return "a finite number > 0";
    case OptionCheck::non_negative: return "a finite number >= 0";
    case OptionCheck::range: return "a number in [" + message_number(lo) + ", " + message_number(hi) + "]";
    case OptionCheck::none: break;
  }
  return {};
}

/// Whether `x` passes `check`.
inline bool check_holds(OptionCheck check, double lo, double hi, double x) {
  switch (check) {
    case OptionCheck::none: return true;
    case OptionCheck::finite: return std::isfinite(x);
    case OptionCheck::positive: return std::isfinite(x) && x > 0.0;
    case OptionCheck::non_negative: return std::isfinite(x) && x >= 0.0;
    case OptionCheck::range: return x >= lo && x <= hi;
  }
  return false;
}

/// A value as one command-line word: numbers in the shortest text that reads back exactly.
inline std::string option_word(double x) {
  if (!std::isfinite(x)) return message_number(x);
  std::array<char, 32> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), x);
  return std::string(buf.data(), res.ptr);
}
inline std::string option_word(const std::string& s) { return s; }
inline std::string option_word(int x) { return std::to_string(x); }
inline std::string option_word(unsigned x) { return std::to_string(x); }
inline std::string option_word(AngleUnit u) { return u == AngleUnit::rad ? "rad" : "deg"; }

/// The row's value in `r` as its command-line word; nullopt where it is not set (an empty
/// text, an unset optional, an app flag) or is a switch that is off. A switch on is "".
template <class R>
std::optional<std::string> option_value_word(const OptionRow<R>& row, const R& r) {
  R& m = const_cast<R&>(r);  // FieldRef reaches the field through a non-const request; only read here
  return std::visit(
      [&](const auto& f) -> std::optional<std::string> {
        using F = std::decay_t<decltype(f)>;
        if constexpr (std::is_same_v<F, AppFlag>) {
          return std::nullopt;
        } else if constexpr (std::is_same_v<F, FieldRef<R, bool>>) {
          return f(m) ? std::optional<std::string>("") : std::nullopt;
        } else if constexpr (std::is_same_v<F, FieldFns<R, bool>>) {
          return f.get(r).value_or(false) ? std::optional<std::string>("") : std::nullopt;
        } else if constexpr (std::is_same_v<F, FieldRef<R, std::optional<double>>>) {
          const std::optional<double>& v = f(m);
          return v ? std::optional<std::string>(option_word(*v)) : std::nullopt;
        } else if constexpr (std::is_same_v<F, FieldRef<R, std::string>>) {
          return f(m).empty() ? std::nullopt : std::optional<std::string>(f(m));
        } else if constexpr (std::is_same_v<F, FieldRef<R, std::vector<std::string>>>) {
          std::string joined;  // a repeated option's values (the docs' and the comparison's word)
          for (const std::string& v : f(m)) joined += (joined.empty() ? "" : " ") + v;
          return f(m).empty() ? std::nullopt : std::optional<std::string>(joined);
        } else if constexpr (is_field_fns<F>::value) {
          const auto v = f.get(r);
          return v ? std::optional<std::string>(option_word(*v)) : std::nullopt;
        } else {
          return option_word(f(m));
        }
      },
      row.field);
}

/// The default as --help and the docs show it: the row's `default_text`, else the value of
/// a default-constructed request ("" where there is none).
template <class R>
std::string option_default(const OptionRow<R>& row) {
  if (!row.default_text.empty()) return row.default_text;
  const R fresh{};
  return option_value_word(row, fresh).value_or("");
}

/// A switch: given alone, no value.
template <class R>
bool option_is_switch(const OptionRow<R>& row) {
  return std::holds_alternative<AppFlag>(row.field) || std::holds_alternative<FieldRef<R, bool>>(row.field) ||
         std::holds_alternative<FieldFns<R, bool>>(row.field);
}

/// The command line that makes `r` again: `command` and, in the table's order, each
/// recorded option whose value is set and differs from the default, by its first spelling
/// ("-o"; a switch alone, a positional's value without its name).
template <class R>
std::vector<std::string> option_command_line(const OptionTable<R>& table, const R& r,
                                             const std::vector<std::string>& command) {
  std::vector<std::string> argv = command;
  const R fresh{};
  for (const OptionRow<R>& row : table) {
    if (!row.recorded) continue;
    const std::optional<std::string> word = option_value_word(row, r);
    if (!word || word == option_value_word(row, fresh)) continue;
    const std::string flag = row.flags.substr(0, row.flags.find(','));  // the first spelling: "-o"
    const bool positional = flag.rfind("-", 0) != 0;
    if (const auto* many = std::get_if<FieldRef<R, std::vector<std::string>>>(&row.field)) {
      for (const std::string& v : (*many)(const_cast<R&>(r))) {  // read only: once per value
        if (!positional) argv.push_back(flag);
        argv.push_back(v);
      }
      continue;
    }
    if (positional) {
      argv.push_back(*word);
      continue;
    }
    argv.push_back(flag);
    if (!option_is_switch(row)) argv.push_back(*word);
  }
  return argv;
}

/// The table's field -> flag names for messages ({"rate_hz", "--rate"}), every name a row's field has.
template <class R>
std::vector<std::pair<std::string, std::string>> option_flag_names(const OptionTable<R>& table) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const OptionRow<R>& row : table)
    for (const std::string& f : row.fields)
      out.emplace_back(f, row.message_flag.empty() ? long_flag(row.flags) : row.message_flag);
  return out;
}

/// The row whose flags include `flag` ("--rate", "-o"), or nullptr.
template <class R>
const OptionRow<R>* find_option(const OptionTable<R>& table, const std::string& flag) {
  for (const OptionRow<R>& row : table) {
    std::size_t start = 0;
    while (start <= row.flags.size()) {
      const std::size_t comma = row.flags.find(',', start);
      if (row.flags.substr(start, comma == std::string::npos ? std::string::npos : comma - start) == flag) return &row;
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  return nullptr;
}

/// The type of a row's value as the docs name it.
template <class R>
std::string option_type_name(const OptionRow<R>& row) {
  if (row.memory_size) return "size";
  if (!row.choices.empty()) {
    std::string s;
    for (const std::string& c : row.choices) s += (s.empty() ? "" : " \\| ") + c;
    return s;
  }
  return std::visit(
      [](const auto& f) -> std::string {
        using F = std::decay_t<decltype(f)>;
        if constexpr (std::is_same_v<F, AppFlag> || std::is_same_v<F, FieldRef<R, bool>> ||
                      std::is_same_v<F, FieldFns<R, bool>>)
          return "switch";
        else if constexpr (std::is_same_v<F, FieldRef<R, std::string>> || std::is_same_v<F, FieldFns<R, std::string>>)
          return "text";
        else if constexpr (std::is_same_v<F, FieldRef<R, std::vector<std::string>>>)
          return "text, repeated";
        else if constexpr (std::is_same_v<F, FieldRef<R, int>> || std::is_same_v<F, FieldRef<R, unsigned>>)
          return "integer";
        else return "number";
      },
      row.field);
}

/// The options section of docs/cli.md for a command: one table row per option.
template <class R>
std::string options_markdown(const std::string& command, const OptionTable<R>& table) {
  std::string md = "| `" + command + "` option | Python | value [unit] | default | |\n|---|---|---|---|---|\n";
  for (const OptionRow<R>& row : table) {
    std::string flags;
    std::size_t start = 0;
    while (start <= row.flags.size()) {
      const std::size_t comma = row.flags.find(',', start);
      flags += (flags.empty() ? "`" : ", `") +
               row.flags.substr(start, comma == std::string::npos ? std::string::npos : comma - start) + "`";
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    std::string value = option_type_name(row);
    if (!row.unit.empty()) value += " [" + row.unit + "]";
    if (row.check != OptionCheck::none) value += ", " + check_rule(row.check, row.lo, row.hi);
    std::string help{};
    for (const char c : row.help) help += c == '|' ? std::string("\\|") : std::string(1, c);  // a table cell
    if (row.required) help = "required; " + help;
    for (std::size_t i = 0; i < row.excludes.size(); ++i)
      help += (i == 0 ? "; not with `" : ", `") + row.excludes[i] + "`";
    const std::string def = option_default(row);
    md += "| " + flags + " | " + (row.keyword.empty() ? "" : "`" + row.keyword + "`") + " | " + value + " | " +
          (def.empty() ? "" : "`" + def + "`") + " | " + help + " |\n";
  }
  return md;
}

}  // namespace cablelash
