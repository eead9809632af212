#pragma once
// Strict JSON reading for every file cablelash reads (parameters, scenarios, results):
// syntax errors, numbers that overflow a double (1e309), duplicate keys and absurd
// nesting are DataErrors that say where ("params.json:3:9: ..."), never exceptions of
// the JSON library or a silent choice.
#include <cstddef>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace cablelash {

/// Deepest nesting of objects and arrays accepted; no file of ours comes near it.
inline constexpr std::size_t kMaxJsonDepth = 64;

/// Parses `text` (named `source` in messages). Throws DataError
///   "source:LINE:COLUMN: <what went wrong>" for a syntax error or a number out of range,
///   "source: /plant/mu: duplicate key" for a key given twice in one object,
///   "source:LINE:COLUMN: nesting deeper than 64 levels".
[[nodiscard]] nlohmann::json parse_json_strict(std::string_view text, const std::string& source);

/// 1-based line and column of byte `offset` of `text` (columns count bytes).
struct TextPosition {
  std::size_t line = 1;
  std::size_t column = 1;
};
[[nodiscard]] TextPosition text_position(std::string_view text, std::size_t offset);

}  // namespace cablelash
