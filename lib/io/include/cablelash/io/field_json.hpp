#pragma once
// JSON in and out of a struct through its field table (core/fields.hpp). Reading is
// strict: a key the table does not have, or a value of the wrong type, is a FieldError
// naming "<section>.<key>"; values are checked against their rules by the struct's own
// validate(), not here, so a value is checked the same wherever it came from.
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "cablelash/core/fields.hpp"

namespace cablelash {

/// The first problem with the JSON value `v` for field `f` (wrong type), or sets it.
template <class S>
[[nodiscard]] CheckResult read_field_json(S& s, const Field<S>& f, const nlohmann::json& v, const std::string& name) {
  return std::visit(
      [&](const auto& m) -> CheckResult {
        using M = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<M, TextMember<S>> || std::is_same_v<M, std::string S::*>) {
          if (!v.is_string()) return Problem{name, "", "must be a string"};
          const std::string text = v.get<std::string>();
          return set_field_text(s, f, text, name);
        } else if constexpr (std::is_same_v<M, bool S::*>) {
          if (!v.is_boolean()) return Problem{name, "", "must be true or false"};
          s.*m = v.get<bool>();
          return std::nullopt;
        } else if constexpr (std::is_same_v<M, double S::*>) {
          if (!v.is_number()) return Problem{name, "", "must be a number"};
          s.*m = v.get<double>();
          return std::nullopt;
        } else {
          using T = std::remove_reference_t<decltype(s.*m)>;
          if (!v.is_number_integer()) return Problem{name, "", "must be an integer"};
          // Out of the member's range: the rule's message, with the value as written.
          if (v.is_number_unsigned()) {
            const auto x = v.get<std::uint64_t>();
            if (x > static_cast<std::uint64_t>(std::numeric_limits<T>::max()))
              return Problem{name, std::to_string(x), "must be " + f.rule.text};
            s.*m = static_cast<T>(x);
          } else {
            const auto x = v.get<std::int64_t>();
            if (std::is_unsigned_v<T> ? x < 0 : (x < static_cast<std::int64_t>(std::numeric_limits<T>::min()) ||
                                                 x > static_cast<std::int64_t>(std::numeric_limits<T>::max())))
              return Problem{name, std::to_string(x), "must be " + f.rule.text};
            s.*m = static_cast<T>(x);
          }
          return std::nullopt;
        }
      },
      f.member);
}

/// Reads the keys of object `doc` into `s`; throws FieldError (prefixed with `where`) for
/// a non-object, an unknown key or a value of the wrong type. Keys not in `doc` keep
/// their values in `s`.
template <class S>
void read_fields_json(const nlohmann::json& doc, S& s, const FieldTable<S>& table, const std::string& where) {
  if (!doc.is_object()) throw FieldError(Problem{table.section, "", "must be an object"}, where);
  for (const auto& [key, value] : doc.items()) {
    const Field<S>* f = table.find(key);
    if (!f) {
      std::string keys;
      for (const auto& known : table.fields) keys += (keys.empty() ? "" : ", ") + known.key;
      throw FieldError(Problem{table.name(key), "", "unknown key; keys are: " + keys}, where);
    }
  }
  for (const auto& f : table.fields) {
    const auto it = doc.find(f.key);
    if (it == doc.end()) continue;
    if (auto p = read_field_json(s, f, *it, table.name(f.key))) throw FieldError(*p, where);
  }
}

/// Every field of `s` as a JSON object (numbers as numbers, text as strings).
template <class S>
[[nodiscard]] nlohmann::json fields_to_json(const S& s, const FieldTable<S>& table) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& f : table.fields) {
    std::visit(
        [&](const auto& m) {
          using M = std::decay_t<decltype(m)>;
          if constexpr (std::is_same_v<M, TextMember<S>>) out[f.key] = m.get(s);
          else out[f.key] = s.*m;
        },
        f.member);
  }
  return out;
}

}  // namespace cablelash
