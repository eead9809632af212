#include "csv_tokenizer.hpp"

#include <algorithm>
#include <cctype>

#include "cablelash/core/format.hpp"

namespace cablelash::csv_internal {

std::string shown(std::string_view field) {
  return quote_for_message(field, 40);  // control bytes, NULs and bad UTF-8 escaped
}

/// Splits one record (quotes allowed) into unescaped, trimmed fields.
void split_record(std::string_view rec, char delim, std::vector<std::string>& out) {
  out.clear();
  std::string cur;
  bool in_quotes = false;
  bool was_quoted = false;
  auto finish = [&] {
    if (!was_quoted) {
      std::size_t b = 0, e = cur.size();
      while (b < e && is_blank(cur[b], delim)) ++b;
      while (e > b && is_blank(cur[e - 1], delim)) --e;
      cur = cur.substr(b, e - b);
    }
    out.push_back(std::move(cur));
    cur.clear();
    was_quoted = false;
  };
  for (std::size_t i = 0; i < rec.size(); ++i) {
    const char c = rec[i];
    if (in_quotes) {
      if (c == '"') {
        if (i + 1 < rec.size() && rec[i + 1] == '"') {
          cur += '"';
          ++i;
        } else {
          in_quotes = false;
        }
      } else {
        cur += c;
      }
    } else if (c == '"') {
      // A quote opens a quoted field only at its start (after blanks); the blanks go.
      if (std::all_of(cur.begin(), cur.end(), [&](char x) { return is_blank(x, delim); })) {
        cur.clear();
        in_quotes = true;
        was_quoted = true;
      } else {
        cur += c;
      }
    } else if (c == delim) {
      finish();
    } else if (was_quoted) {
      if (!is_blank(c, delim)) cur += c;  // text after a closing quote: keep (it will fail to parse)
    } else {
      cur += c;
    }
  }
  finish();
}

char detect_delimiter(std::string_view header) {
  std::size_t counts[3] = {0, 0, 0};
  const char cands[3] = {',', ';', '\t'};
  bool in_quotes = false;
  for (char c : header) {
    if (c == '"') in_quotes = !in_quotes;
    if (in_quotes) continue;
    for (int k = 0; k < 3; ++k)
      if (c == cands[k]) ++counts[k];
  }
  int best = 0;
  for (int k = 1; k < 3; ++k)
    if (counts[k] > counts[best]) best = k;
  return counts[best] > 0 ? cands[best] : ',';
}

}  // namespace cablelash::csv_internal
