#pragma once
// Validation that does not know where a value came from. `check()` returns the first
// Problem (field, value, rule) or nothing; `validate()` throws it as a FieldError. The
// caller decides what the field was: apps/ maps a field that came from a flag to that
// flag (exit 2), one that came from a file to the file and key (exit 65).
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"

namespace cablelash {

/// What is wrong with one value.
struct Problem {
  std::string field;  //!< the field's name, dotted for nested ones ("plant.mu", "omega")
  std::string value;  //!< the value as messages show it ("-0.1")
  std::string rule;   //!< what it must be ("must be >= 0"); "{1}", "{2}" name `related`
  /// Other fields the rule is about ("{1} x rate_hz gives ..."), so that a caller renaming
  /// fields to flags renames them too.
  std::vector<std::string> related = {};

  /// "plant.mu: must be >= 0, got -0.1" (", got ..." left out when `value` is empty).
  [[nodiscard]] std::string message() const {
    std::string r = rule;
    for (std::size_t k = 0; k < related.size(); ++k) {
      const std::string mark = "{" + std::to_string(k + 1) + "}";
      for (std::size_t at = r.find(mark); at != std::string::npos; at = r.find(mark, at + related[k].size()))
        r.replace(at, mark.size(), related[k]);
    }
    return field + ": " + r + (value.empty() ? "" : ", got " + value);
  }
  /// The same problem with the field renamed (a flag, a prefixed key).
  [[nodiscard]] Problem renamed(std::string new_field) const { return {std::move(new_field), value, rule, related}; }
  /// The same problem with "prefix" put before the field ("plant." + "mu").
  [[nodiscard]] Problem prefixed(const std::string& prefix) const {
    Problem p{prefix + field, value, rule, related};
    for (auto& f : p.related) f = prefix + f;
    return p;
  }
};

/// A problem with a number: the value as message_number shows it.
[[nodiscard]] inline Problem number_problem(std::string field, double value, std::string rule) {
  return {std::move(field), message_number(value), std::move(rule)};
}

/// The result of a check(): a problem or nothing.
using CheckResult = std::optional<Problem>;

/// A Problem thrown: bad data (exit 65) unless the caller knows the field came from a flag
/// and says so (apps/: exit 2 with the flag's name). `where` (a file name, "" for none)
/// starts the message: "s.json: plant.mu: must be >= 0, got -0.1".
class FieldError : public DataError {
 public:
  explicit FieldError(Problem problem, std::string where = "")
      : DataError((where.empty() ? "" : where + ": ") + problem.message()),
        problem_(std::move(problem)),
        where_(std::move(where)) {}
  [[nodiscard]] const Problem& problem() const noexcept { return problem_; }
  [[nodiscard]] const std::string& where() const noexcept { return where_; }

 private:
  Problem problem_;
  std::string where_;
};

/// Throws the problem, if any, as a FieldError.
inline void throw_if(const CheckResult& problem, const std::string& where = "") {
  if (problem) throw FieldError(*problem, where);
}

}  // namespace cablelash
