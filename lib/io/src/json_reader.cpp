#include "cablelash/io/json_reader.hpp"

#include <vector>

#include "cablelash/core/error.hpp"

namespace cablelash {

TextPosition text_position(std::string_view text, std::size_t offset) {
  TextPosition p;
  const std::size_t end = offset < text.size() ? offset : text.size();
  for (std::size_t i = 0; i < end; ++i) {
    if (text[i] == '\n') {
      ++p.line;
      p.column = 1;
    } else {
      ++p.column;
    }
  }
  return p;
}

namespace {

using nlohmann::json;

/// Builds the document like nlohmann's own DOM parser, but refuses duplicate keys and
/// deep nesting, and keeps the first error with its byte position.
class StrictSax final : public nlohmann::json_sax<json> {
 public:
  json root;
  std::string error;            //!< what went wrong; empty while all is well
  std::size_t error_offset = 0; //!< [byte] where, if known
  bool error_has_offset = false;
  std::size_t depth = 0;

  bool null() override { return put(json(nullptr)); }
  bool boolean(bool b) override { return put(json(b)); }
  bool number_integer(number_integer_t x) override { return put(json(x)); }
  bool number_unsigned(number_unsigned_t x) override { return put(json(x)); }
  bool number_float(number_float_t x, const string_t&) override { return put(json(x)); }
  bool string(string_t& s) override { return put(json(std::move(s))); }
  bool binary(binary_t& b) override { return put(json::binary(std::move(b))); }
  bool start_object(std::size_t) override { return open(json::object()); }
  bool start_array(std::size_t) override { return open(json::array()); }
  bool end_object() override { return close(); }
  bool end_array() override { return close(); }
  bool key(string_t& k) override {
    json& object = *stack_.back().node;
    if (object.contains(k)) return fail(pointer() + "/" + escape(k) + ": duplicate key");
    stack_.back().key = std::move(k);
    return true;
  }
  bool parse_error(std::size_t position, const std::string& last_token,
                   const nlohmann::detail::exception& ex) override {
    error = describe(ex.what());
    // `position` is one past the byte where a syntax error was seen; a number out of
    // range is reported past its whole token, so point at the token's first byte.
    const bool whole_token = dynamic_cast<const nlohmann::detail::out_of_range*>(&ex) != nullptr;
    const std::size_t back = whole_token && !last_token.empty() ? last_token.size() : 1;
    error_offset = position >= back ? position - back : 0;
    error_has_offset = true;
    return false;
  }

  /// The message of a JSON library error without its "[json.exception...] parse error at
  /// line 1, column 5: " preamble (we give the position ourselves).
  static std::string describe(std::string what) {
    if (const auto b = what.find("] "); b != std::string::npos) what.erase(0, b + 2);
    if (what.rfind("parse error", 0) == 0) {
      if (const auto c = what.find(": "); c != std::string::npos) what.erase(0, c + 2);
    }
    return what;
  }

 private:
  struct Frame {
    json* node;
    std::string key;
    std::string name;  //!< JSON pointer token of this node in its parent
  };
  std::vector<Frame> stack_;

  static std::string escape(const std::string& k) {
    std::string out;
    for (char c : k) {
      if (c == '~') out += "~0";
      else if (c == '/') out += "~1";
      else out += c;
    }
    return out;
  }
  std::string pointer() const {
    std::string p;
    for (std::size_t i = 1; i < stack_.size(); ++i) p += "/" + stack_[i].name;
    return p;
  }
  bool fail(std::string message) {
    error = std::move(message);
    return false;
  }
  /// Adds `value` to the innermost open container (or makes it the root); returns it.
  json* insert(json value, std::string& name) {
    if (stack_.empty()) {
      root = std::move(value);
      return &root;
    }
    Frame& f = stack_.back();
    if (f.node->is_object()) {
      name = escape(f.key);
      return &((*f.node)[f.key] = std::move(value));
    }
    name = std::to_string(f.node->size());
    f.node->push_back(std::move(value));
    return &f.node->back();
  }
  bool put(json value) {
    std::string name;
    insert(std::move(value), name);
    return true;
  }
  bool open(json container) {
    if (++depth > kMaxJsonDepth) return fail("nesting deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    std::string name;
    json* node = insert(std::move(container), name);
    stack_.push_back({node, {}, std::move(name)});
    return true;
  }
  bool close() {
    --depth;
    stack_.pop_back();
    return true;
  }
};

}  // namespace

json parse_json_strict(std::string_view text, const std::string& source) {
  StrictSax sax;
  const bool ok = json::sax_parse(text.begin(), text.end(), &sax, nlohmann::detail::input_format_t::json,
                                  /*strict=*/true, /*ignore_comments=*/false);
  if (!ok || !sax.error.empty()) {
    const std::string what = sax.error.empty() ? "not valid JSON" : sax.error;
    if (sax.error_has_offset) {
      const TextPosition p = text_position(text, sax.error_offset);
      throw DataError(source + ":" + std::to_string(p.line) + ":" + std::to_string(p.column) + ": " + what);
    }
    throw DataError(source + ": " + what);
  }
  return std::move(sax.root);
}

}  // namespace cablelash
