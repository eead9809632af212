#pragma once
// The options sections of docs/cli.md, made from the commands' option tables: one place
// lists the commands that have a table (the docs tool and the agreement test walk it).
#include <stdexcept>
#include <string>
#include <vector>

#include "cablelash/core/option_table.hpp"
#include "cablelash/io/compensate_options.hpp"
#include "cablelash/identify/validate_options.hpp"
#include "cablelash/io/export_options.hpp"
#include "cablelash/plant/simulate_options.hpp"

namespace cablelash::cli {

/// The commands whose options come from a table.
inline const std::vector<std::string>& table_commands() {
  static const std::vector<std::string> commands{"compensate", "simulate", "validate", "export"};
  return commands;
}

/// The markdown of `command`'s options (the text between its markers).
inline std::string option_section(const std::string& command) {
  if (command == "compensate") return options_markdown(command, compensate_options());
  if (command == "simulate") return options_markdown(command, simulate_options());
  if (command == "validate") return options_markdown(command, validate_options());
  if (command == "export") return options_markdown(command, export_options());
  throw std::invalid_argument(command + " has no option table (tables: compensate, simulate, validate, export)");
}

inline std::string section_start(const std::string& command) { return "<!-- options: " + command + " -->\n"; }
inline const std::string kSectionEnd = "<!-- /options -->\n";

/// `text` with every command's section between its markers replaced by the table's.
inline std::string with_option_sections(std::string text) {
  for (const std::string& command : table_commands()) {
    const std::size_t start = text.find(section_start(command));
    if (start == std::string::npos) continue;
    const std::size_t body = start + section_start(command).size();
    const std::size_t end = text.find(kSectionEnd, body);
    if (end == std::string::npos) throw std::runtime_error("no " + kSectionEnd + " after " + section_start(command));
    text.replace(body, end - body, option_section(command));
  }
  return text;
}

}  // namespace cablelash::cli
