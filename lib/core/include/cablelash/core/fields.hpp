#pragma once
// One field table per parameter struct: key, member, unit, rule, one line of description.
// The table drives validation (check_fields), reading and writing (io/field_json.hpp),
// `--set KEY=VALUE` (set_field_text) and the generated docs table (fields_markdown), so a
// new parameter is one line:
//
//   inline const FieldTable<SensorSettings> kSensorFields{"sensors", {
//       {"noise_std_deg", &SensorSettings::noise_std_deg, "deg", Rule::at_least(0),
//        "noise standard deviation on both angles"}, ...}};
//
// Rules are intervals (with the text messages show, "must be > 0, got -1"); rules that
// join two fields stay in the struct's own check().
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "cablelash/core/format.hpp"
#include "cablelash/core/problem.hpp"

namespace cablelash {

/// Where a number must lie; always finite. `text` is what messages say after "must be ".
struct Rule {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  std::string text = "finite";

  [[nodiscard]] bool holds(double x) const noexcept {
    return std::isfinite(x) && (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
  }
  static Rule any() { return {}; }
  static Rule above(double lo, std::string note = "") {
    return {lo, std::numeric_limits<double>::infinity(), true, false, "> " + message_number(lo) + note};
  }
  static Rule at_least(double lo, std::string note = "") {
    return {lo, std::numeric_limits<double>::infinity(), false, false, ">= " + message_number(lo) + note};
  }
  /// An integer range "in 2..10000".
  static Rule integers(double lo, double hi) {
    return {lo, hi, false, false, "in " + message_number(lo) + ".." + message_number(hi)};
  }
  /// An interval with its own text ("in (0, 1]").
  static Rule interval(double lo, bool lo_open, double hi, bool hi_open, std::string text) {
    return {lo, hi, lo_open, hi_open, std::move(text)};
  }
};

/// A field held as text with its own parser (an enum): get returns the spelling, set
/// parses it or returns the rule it broke.
template <class S>
struct TextMember {
  std::string (*get)(const S&);
  CheckResult (*set)(S&, const std::string& text);
  const char* choices;  //!< "smooth_coulomb | lugre", for the docs
};

template <class S>
using FieldMember = std::variant<double S::*, int S::*, long S::*, bool S::*, std::uint64_t S::*,
                                 std::string S::*, TextMember<S>>;

/// One row of a table.
template <class S>
struct Field {
  std::string key;           //!< as in files and --set ("mu")
  FieldMember<S> member;
  std::string unit;          //!< "kg m^2", "-" for none
  Rule rule;                 //!< for numbers; ignored for bool and text
  std::string description;   //!< one line
};

/// The table of a struct; `section` prefixes its keys in messages ("plant" -> "plant.mu").
template <class S>
struct FieldTable {
  std::string section;
  std::vector<Field<S>> fields;

  [[nodiscard]] const Field<S>* find(const std::string& key) const {
    for (const auto& f : fields)
      if (f.key == key) return &f;
    return nullptr;
  }
  [[nodiscard]] std::string name(const std::string& key) const { return section.empty() ? key : section + "." + key; }
};

/// The value of a numeric field as a double (bool: 0/1); NaN for text fields.
template <class S>
[[nodiscard]] double field_number(const S& s, const Field<S>& f) {
  return std::visit(
      [&](const auto& m) -> double {
        using M = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<M, TextMember<S>> || std::is_same_v<M, std::string S::*>)
          return std::numeric_limits<double>::quiet_NaN();
        else
          return static_cast<double>(s.*m);
      },
      f.member);
}

/// Whether the field is a number the rule applies to (not bool, not text).
template <class S>
[[nodiscard]] bool field_is_ruled_number(const Field<S>& f) {
  return std::holds_alternative<double S::*>(f.member) || std::holds_alternative<int S::*>(f.member) ||
         std::holds_alternative<long S::*>(f.member) || std::holds_alternative<std::uint64_t S::*>(f.member);
}

/// The first field (in table order) whose value breaks its rule, named "<prefix><key>".
template <class S>
[[nodiscard]] CheckResult check_fields(const S& s, const FieldTable<S>& table, const std::string& prefix) {
  for (const auto& f : table.fields) {
    if (!field_is_ruled_number(f)) continue;
    const double x = field_number(s, f);
    if (!f.rule.holds(x)) return number_problem(prefix + f.key, x, "must be " + f.rule.text);
  }
  return std::nullopt;
}

/// The field's value as text: shortest round-trip numbers, true/false, the string.
template <class S>
[[nodiscard]] std::string field_text(const S& s, const Field<S>& f) {
  return std::visit(
      [&](const auto& m) -> std::string {
        using M = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<M, TextMember<S>>) return m.get(s);
        else if constexpr (std::is_same_v<M, std::string S::*>) return s.*m;
        else if constexpr (std::is_same_v<M, bool S::*>) return s.*m ? "true" : "false";
        else if constexpr (std::is_same_v<M, double S::*>) return message_number(s.*m);
        else return std::to_string(s.*m);
      },
      f.member);
}

/// Sets the field from text ("0.2", "true", "lugre"), without checking its rule; a
/// problem if the text is not of the field's type. `name` names it in the problem.
template <class S>
[[nodiscard]] CheckResult set_field_text(S& s, const Field<S>& f, const std::string& text, const std::string& name) {
  auto bad = [&](const char* what) { return CheckResult(Problem{name, "\"" + text + "\"", what}); };
  return std::visit(
      [&](const auto& m) -> CheckResult {
        using M = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<M, TextMember<S>>) {
          if (auto p = m.set(s, text)) return p->renamed(name);
          return std::nullopt;
        } else if constexpr (std::is_same_v<M, std::string S::*>) {
          s.*m = text;
          return std::nullopt;
        } else if constexpr (std::is_same_v<M, bool S::*>) {
          if (text != "true" && text != "false") return bad("must be true or false");
          s.*m = text == "true";
          return std::nullopt;
        } else {
          using T = std::remove_reference_t<decltype(s.*m)>;
          const char* b = text.data();
          const char* e = b + text.size();
          if (b != e && *b == '+') ++b;
          T x{};
          const auto r = std::from_chars(b, e, x);
          if (r.ec != std::errc() || r.ptr != e)
            return bad(std::is_floating_point_v<T> ? "must be a number" : "must be an integer");
          s.*m = x;
          return std::nullopt;
        }
      },
      f.member);
}

/// The table as Markdown: | key | unit | default | rule | description |, values from
/// `defaults` (a default-constructed struct, usually).
template <class S>
[[nodiscard]] std::string fields_markdown(const FieldTable<S>& table, const S& defaults) {
  std::string out = "| key | unit | default | rule | description |\n|---|---|---|---|---|\n";
  for (const auto& f : table.fields) {
    std::string rule;
    if (const auto* t = std::get_if<TextMember<S>>(&f.member)) rule = std::string("one of ") + t->choices;
    else if (std::holds_alternative<bool S::*>(f.member)) rule = "true or false";
    else if (std::holds_alternative<std::string S::*>(f.member)) rule = "text";
    else rule = f.rule.text;
    std::string value = field_text(defaults, f);
    if (std::holds_alternative<std::string S::*>(f.member)) value = "\"" + value + "\"";
    auto cell = [](std::string text) {  // a '|' inside a cell would end it
      for (std::size_t i = text.find('|'); i != std::string::npos; i = text.find('|', i + 2)) text.insert(i, "\\");
      return text;
    };
    out += "| `" + table.name(f.key) + "` | " + cell(f.unit) + " | " + cell(value) + " | " + cell(rule) + " | " +
           cell(f.description) + " |\n";
  }
  return out;
}

}  // namespace cablelash
