#include "cablelash/report/html.hpp"

#include <cstdlib>
#include <memory>
#include <string_view>
#include <vector>

#include <cmark.h>

#include "cablelash/core/error.hpp"

namespace cablelash::report {

namespace {

constexpr const char* kStyle = R"css(
body { font-family: "DejaVu Sans", Verdana, sans-serif; color: #1e1e1e; background: #fff; margin: 0; }
main { max-width: 1100px; margin: 0 auto; padding: 1.5em 2em 4em; line-height: 1.45; }
h1 { font-size: 1.7em; border-bottom: 2px solid #0072b2; padding-bottom: .25em; }
h2 { font-size: 1.3em; margin-top: 2em; border-bottom: 1px solid #ddd; padding-bottom: .2em; }
h3 { font-size: 1.08em; margin-top: 1.4em; }
table { border-collapse: collapse; margin: .8em 0 1.2em; font-size: .92em; }
th, td { border: 1px solid #d0d0d0; padding: .3em .7em; vertical-align: top; }
th { background: #f0f4f8; text-align: left; }
td.num, th.num { text-align: right; font-variant-numeric: tabular-nums; }
td p, th p { margin: 0; }
tbody tr:nth-child(even) { background: #fafafa; }
img { max-width: 100%; height: auto; border: 1px solid #e4e4e4; margin: .4em 0; }
code { font-family: "DejaVu Sans Mono", monospace; font-size: .88em; background: #f4f4f4; padding: .05em .25em; }
pre { background: #f4f4f4; padding: .7em 1em; overflow-x: auto; }
pre code { background: none; padding: 0; white-space: pre-wrap; word-break: break-all; }
blockquote { color: #555; border-left: 3px solid #ccc; margin-left: 0; padding-left: 1em; }
)css";

struct NodeFree {
  void operator()(cmark_node* n) const { cmark_node_free(n); }
};
using Node = std::unique_ptr<cmark_node, NodeFree>;

Node parse(std::string_view text) {
  Node doc(cmark_parse_document(text.data(), text.size(), CMARK_OPT_DEFAULT));
  if (!doc) throw SolverError("CommonMark could not parse the report");
  return doc;
}

/// Moves every child of `from` to the end of `to`.
void move_children(cmark_node* from, cmark_node* to) {
  while (cmark_node* child = cmark_node_first_child(from)) {
    cmark_node_unlink(child);
    cmark_node_append_child(to, child);
  }
}

cmark_node* custom_block(const char* enter, const char* exit) {
  cmark_node* n = cmark_node_new(CMARK_NODE_CUSTOM_BLOCK);
  cmark_node_set_on_enter(n, enter);
  cmark_node_set_on_exit(n, exit);
  return n;
}

std::string trim(std::string_view s) {
  std::size_t a = 0, b = s.size();
  while (a < b && (s[a] == ' ' || s[a] == '\t')) ++a;
  while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t' || s[b - 1] == '\r')) --b;
  return std::string(s.substr(a, b - a));
}

/// The cells of `| a | b \| c |`: split at unescaped pipes ("\|" stays a literal pipe).
std::vector<std::string> cells(const std::string& line) {
  std::string s = trim(line);
  if (!s.empty() && s.front() == '|') s.erase(0, 1);
  if (!s.empty() && s.back() == '|' && (s.size() < 2 || s[s.size() - 2] != '\\')) s.pop_back();
  std::vector<std::string> out;
  std::string cell;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '\\' && i + 1 < s.size() && s[i + 1] == '|') {
      cell += '|';
      ++i;
    } else if (s[i] == '|') {
      out.push_back(trim(cell));
      cell.clear();
    } else {
      cell += s[i];
    }
  }
  out.push_back(trim(cell));
  return out;
}

bool is_delimiter_row(const std::string& line) {
  const auto cs = cells(line);
  for (const auto& c : cs) {
    if (c.empty()) return false;
    for (char ch : c)
      if (ch != '-' && ch != ':') return false;
  }
  return !cs.empty();
}

/// A table block from pipe-table lines (header, delimiter, rows).
cmark_node* table_node(const std::vector<std::string>& lines) {
  cmark_node* table = custom_block("<table>", "</table>");
  const auto delim = cells(lines[1]);
  std::vector<bool> right(delim.size(), false);
  for (std::size_t i = 0; i < delim.size(); ++i) right[i] = delim[i].size() > 1 && delim[i].back() == ':';
  for (std::size_t r = 0; r < lines.size(); ++r) {
    if (r == 1) continue;
    const bool head = r == 0;
    cmark_node* row = head ? custom_block("<thead><tr>", "</tr></thead>") : custom_block("<tr>", "</tr>");
    const auto cs = cells(lines[r]);
    for (std::size_t c = 0; c < cs.size(); ++c) {
      const bool num = c < right.size() && right[c];
      cmark_node* cell = head ? custom_block(num ? "<th class=\"num\">" : "<th>", "</th>")
                              : custom_block(num ? "<td class=\"num\">" : "<td>", "</td>");
      Node parsed = parse(cs[c]);
      move_children(parsed.get(), cell);
      cmark_node_append_child(row, cell);
    }
    cmark_node_append_child(table, row);
  }
  return table;
}

void map_images(cmark_node* root, const ImageUrlMap& images) {
  if (!images) return;
  cmark_iter* it = cmark_iter_new(root);
  cmark_event_type ev;
  while ((ev = cmark_iter_next(it)) != CMARK_EVENT_DONE) {
    cmark_node* n = cmark_iter_get_node(it);
    if (ev == CMARK_EVENT_ENTER && cmark_node_get_type(n) == CMARK_NODE_IMAGE) {
      const char* url = cmark_node_get_url(n);
      if (auto mapped = images(url ? url : "")) cmark_node_set_url(n, mapped->c_str());
    }
  }
  cmark_iter_free(it);
}

}  // namespace

std::string markdown_to_html_body(const std::string& markdown, const ImageUrlMap& images) {
  Node root(cmark_node_new(CMARK_NODE_DOCUMENT));
  // Split into pipe tables and everything else; a table outside a fenced code block only.
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start <= markdown.size()) {
    const auto end = markdown.find('\n', start);
    lines.push_back(markdown.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  std::string text;
  bool fenced = false;
  auto flush_text = [&] {
    if (text.empty()) return;
    Node part = parse(text);
    move_children(part.get(), root.get());
    text.clear();
  };
  for (std::size_t i = 0; i < lines.size();) {
    const std::string t = trim(lines[i]);
    if (t.rfind("```", 0) == 0) fenced = !fenced;
    if (!fenced && !t.empty() && t.front() == '|' && i + 1 < lines.size() && is_delimiter_row(lines[i + 1])) {
      std::vector<std::string> block;
      while (i < lines.size() && !trim(lines[i]).empty() && trim(lines[i]).front() == '|') block.push_back(lines[i++]);
      flush_text();
      cmark_node_append_child(root.get(), table_node(block));
      continue;
    }
    text += lines[i] + "\n";
    ++i;
  }
  flush_text();
  map_images(root.get(), images);
  char* html = cmark_render_html(root.get(), CMARK_OPT_DEFAULT);
  std::string out(html);
  std::free(html);
  return out;
}

std::string markdown_to_html_page(const std::string& markdown, const std::string& title, const ImageUrlMap& images) {
  // The title goes through cmark too (as a heading's text) so it is escaped like the rest.
  std::string head_title = markdown_to_html_body(title);
  const auto a = head_title.find('>'), b = head_title.rfind("</p>");
  head_title = (a != std::string::npos && b != std::string::npos && b > a) ? head_title.substr(a + 1, b - a - 1) : "report";
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>" +
         head_title + "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n<main>\n" +
         markdown_to_html_body(markdown, images) + "</main>\n</body>\n</html>\n";
}

std::string base64(std::string_view bytes) {
  static constexpr char table[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += table[(v >> 6) & 63];
    out += table[v & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? table[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

}  // namespace cablelash::report
