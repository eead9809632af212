// The report's Markdown pieces (report_markdown.hpp).
#include "report_markdown.hpp"

#include <algorithm>
#include <string_view>

#include "cablelash/report/inputs.hpp"

namespace cablelash::report::detail {

std::string md_text(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (std::string_view("\\`*_[]{}<>#|!~").find(c) != std::string_view::npos) out += '\\';
    out += c;
  }
  return out;
}

std::string code(const std::string& s) {
  std::size_t run = 0, longest = 0;
  for (char c : s) {
    run = c == '`' ? run + 1 : 0;
    longest = std::max(longest, run);
  }
  const std::string fence(longest + 1, '`');
  const bool pad = !s.empty() && (s.front() == '`' || s.back() == '`');
  return fence + (pad ? " " : "") + s + (pad ? " " : "") + fence;
}

std::string code_block(const std::string& s, const std::string& lang) {
  std::size_t run = 0, longest = 2;
  for (char c : s) {
    run = c == '`' ? run + 1 : 0;
    longest = std::max(longest, run);
  }
  const std::string fence(longest + 1, '`');
  return fence + lang + "\n" + s + "\n" + fence + "\n";
}

void command_block(Markdown& md, const std::string& what, const std::string& tool, const std::string& version,
                   const nlohmann::json& doc, const std::string& reconstructed) {
  const std::string recorded = recorded_command(doc);
  if (recorded.empty() && reconstructed.empty()) return;
  md.para(what + " was made by " + md_text(tool.empty() ? "cablelash" : tool) +
          (version.empty() ? "" : " " + md_text(version)) +
          (recorded.empty() ? "; the command, reconstructed from its metadata (the file records no command line):"
                            : "; the command as it ran, in its folder:"));
  md.raw(code_block(recorded.empty() ? reconstructed : recorded));
  md.raw("\n");
}

}  // namespace cablelash::report::detail
