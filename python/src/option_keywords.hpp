#pragma once
// A command's option table (core/option_table.hpp) as Python keywords: each keyword is a
// row's, converted to the row's type and checked by the row's check, in the command
// line's words ("--rate: must be a finite number > 0, got -5", "--inverse: foo not in
// {none,exact,zhou,smooth}", "--zeta: cannot take 'x' (str)"), and set on the request;
// the rows' exclusions as CLI11 words them ("--desired excludes --trajectory").
#include <algorithm>
#include <set>
#include <string>
#include <variant>
#include <vector>

#include <nanobind/nanobind.h>
#include <nanobind/stl/vector.h>

#include "cablelash/core/budget.hpp"
#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/core/option_table.hpp"
#include "cablelash/core/problem.hpp"

namespace cablelash::py {

namespace nb = nanobind;

/// What the command's CLI11 check says of a value not among `choices`.
inline void require_choice(const std::string& flag, const std::string& value, const std::vector<std::string>& choices) {
  std::string list;
  for (const std::string& c : choices) {
    if (value == c) return;
    list += (list.empty() ? "" : ",") + c;
  }
  throw UsageError(flag + ": " + value + " not in {" + list + "}");
}

/// The keywords of `table` the function takes as **options, in its order ("desired, time_col, ...").
template <class R>
std::string table_keywords(const OptionTable<R>& table) {
  std::string out;
  for (const OptionRow<R>& row : table)
    if (!row.keyword.empty() && !row.python_argument) out += (out.empty() ? "" : ", ") + row.keyword;
  return out;
}

/// Sets each keyword of `options` on `request` by its row of `table`; returns the long
/// flags given. An unknown keyword names itself as the flag it would be.
template <class R>
std::set<std::string> set_from_keywords(const OptionTable<R>& table, R& request, const nb::dict& options,
                                        const std::string& command) {
  std::set<std::string> given;
  for (auto [k, value] : options) {
    const std::string key = nb::cast<std::string>(k);
    const OptionRow<R>* row = nullptr;
    for (const OptionRow<R>& r : table)
      if (!r.keyword.empty() && r.keyword == key) row = &r;
    if (row == nullptr) {
      std::string flag = key;
      while (!flag.empty() && flag.back() == '_') flag.pop_back();
      std::replace(flag.begin(), flag.end(), '_', '-');
      throw UsageError("--" + flag + ": not an option of " + command + " (its keywords: " + table_keywords(table) + ")");
    }
    const std::string flag = long_flag(row->flags);
    const auto text = [&] { return nb::cast<std::string>(nb::str(value)); };
    const auto number = [&] {
      double x = 0.0;
      if (row->memory_size && nb::isinstance<nb::str>(value)) {
        try {
          x = parse_memory_size(text());
        } catch (const FieldError& e) {
          throw UsageError(e.problem().renamed(flag).message());
        }
      } else {
        x = nb::cast<double>(value);
      }
      if (!check_holds(row->check, row->lo, row->hi, x))
        throw UsageError(flag + ": must be " + check_rule(row->check, row->lo, row->hi) + ", got " + message_number(x));
      return x;
    };
    const auto choice = [&] {
      std::string s = text();
      if (!row->choices.empty()) require_choice(flag, s, row->choices);
      return s;
    };
    try {
      std::visit(
          [&](const auto& f) {
            using F = std::decay_t<decltype(f)>;
            if constexpr (std::is_same_v<F, AppFlag>) {
              // the command's own (--quiet): a Python call prints nothing anyway
            } else if constexpr (std::is_same_v<F, FieldRef<R, bool>>) {
              f(request) = nb::cast<bool>(value);
            } else if constexpr (std::is_same_v<F, FieldFns<R, bool>>) {
              f.set(request, nb::cast<bool>(value));
            } else if constexpr (std::is_same_v<F, FieldRef<R, int>>) {
              f(request) = nb::cast<int>(value);
            } else if constexpr (std::is_same_v<F, FieldRef<R, unsigned>>) {
              f(request) = nb::cast<unsigned>(value);
            } else if constexpr (std::is_same_v<F, FieldRef<R, double>> ||
                                 std::is_same_v<F, FieldRef<R, std::optional<double>>>) {
              f(request) = number();
            } else if constexpr (std::is_same_v<F, FieldFns<R, double>>) {
              f.set(request, number());
            } else if constexpr (std::is_same_v<F, FieldRef<R, AngleUnit>>) {
              f(request) = choice() == "rad" ? AngleUnit::rad : AngleUnit::deg;
            } else if constexpr (std::is_same_v<F, FieldFns<R, AngleUnit>>) {
              f.set(request, choice() == "rad" ? AngleUnit::rad : AngleUnit::deg);
            } else if constexpr (std::is_same_v<F, FieldRef<R, std::vector<std::string>>>) {
              std::vector<std::string>& values = f(request);  // one text, or a list of them
              values.clear();
              if (nb::isinstance<nb::str>(value)) values.push_back(text());
              else
                for (nb::handle item : value) values.push_back(nb::cast<std::string>(nb::str(item)));
            } else if constexpr (std::is_same_v<F, FieldFns<R, std::string>>) {
              f.set(request, choice());
            } else {
              f(request) = choice();
            }
          },
          row->field);
    } catch (const nb::cast_error&) {
      const std::string got = nb::cast<std::string>(nb::repr(value));
      const std::string type = nb::cast<std::string>(nb::str(value.type().attr("__name__")));
      throw UsageError(flag + ": cannot take " + got + " (" + type + ")");
    }
    given.insert(flag);
  }
  for (const OptionRow<R>& row : table)  // the exclusions, in the table's order
    if (given.count(long_flag(row.flags)) > 0)
      for (const std::string& other : row.excludes)
        if (given.count(other) > 0) throw UsageError(long_flag(row.flags) + " excludes " + other);
  return given;
}

/// The table's rows for help() and the agreement tests: flags, keyword, type, unit,
/// default, help, recorded, check (its rule), choices, excludes each.
template <class R>
nb::list table_rows(const OptionTable<R>& table) {
  nb::list rows;
  for (const OptionRow<R>& row : table) {
    nb::dict d;
    d["flags"] = row.flags;
    d["keyword"] = row.keyword;
    d["type"] = option_type_name(row);
    d["unit"] = row.unit;
    d["default"] = option_default(row);
    d["help"] = row.help;
    d["recorded"] = row.recorded;
    d["check"] = check_rule(row.check, row.lo, row.hi);  // "" = none
    d["choices"] = row.choices;
    d["excludes"] = row.excludes;
    d["python_argument"] = row.python_argument;
    rows.append(d);
  }
  return rows;
}

}  // namespace cablelash::py
