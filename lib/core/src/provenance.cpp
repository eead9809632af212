#include "cablelash/core/provenance.hpp"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace cablelash {

namespace {
std::optional<Invocation>& invocation_slot() {
  static std::optional<Invocation> slot;
  return slot;
}
}  // namespace

void set_invocation(int argc, const char* const* argv) {
  Invocation inv;
  for (int i = 0; i < argc; ++i) inv.argv.emplace_back(argv[i] ? argv[i] : "");
  std::error_code ec;
  inv.cwd = std::filesystem::current_path(ec).string();
  // Data made to be shipped (scripts/make-data) records where it was made from in words
  // of the repository, not the folder of the machine that made it.
  if (const char* cwd = std::getenv("CABLELASH_PROVENANCE_CWD"); cwd != nullptr && *cwd != '\0') inv.cwd = cwd;
  invocation_slot() = std::move(inv);
}

void set_invocation(Invocation inv) { invocation_slot() = std::move(inv); }

void clear_invocation() { invocation_slot().reset(); }

const std::optional<Invocation>& invocation() { return invocation_slot(); }

std::string content_hash(std::string_view bytes) {
  std::uint64_t h = 14695981039346656037ull;  // the FNV-1a 64 offset basis
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

std::string shell_quote(std::string_view word) {
  // Characters no POSIX shell treats specially anywhere in a word ('=' and ':' included:
  // they are special only in assignments before the command name and in ~ expansion).
  constexpr std::string_view safe =
      "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+./,:=@%";
  bool bare = !word.empty() && word.front() != '=' && word.front() != '%';
  for (char c : word)
    if (safe.find(c) == std::string_view::npos) bare = false;
  if (bare) return std::string(word);
  std::string out = "'";
  for (char c : word) {
    if (c == '\'')
      out += "'\\''";
    else
      out += c;
  }
  return out + "'";
}

std::string shell_command(const Invocation& inv) {
  std::string out;
  if (!inv.cwd.empty()) out = "cd " + shell_quote(inv.cwd) + " && ";
  for (std::size_t i = 0; i < inv.argv.size(); ++i) out += (i ? " " : "") + shell_quote(inv.argv[i]);
  return out;
}

}  // namespace cablelash
