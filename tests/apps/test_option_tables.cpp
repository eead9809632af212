// Each option declared once: a command's option table (core/option_table.hpp) against the
// places made from it: the CLI11 app's options (names, help, exclusions), docs/cli.md's
// options section, the messages' flag names (every field the request's checks name is a
// row's). The Python keywords and the .pyi stubs: tests/python/test_option_tables.py.
#include <fstream>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include <CLI/CLI.hpp>

#include "cablelash/core/error.hpp"
#include "cablelash/core/problem.hpp"
#include "cablelash/io/compensate_options.hpp"
#include "cablelash/identify/validate_options.hpp"
#include "cablelash/io/export_options.hpp"
#include "cablelash/plant/simulate_options.hpp"
#include "cli_common.hpp"
#include "commands.hpp"
#include "option_cli.hpp"
#include "option_docs.hpp"

namespace cablelash {
namespace {

CLI::App& the_app() {
  static CLI::App app{"cablelash"};
  static const bool added = [] {
    cli::add_commands(app);
    return true;
  }();
  (void)added;
  return app;
}

template <class R>
void expect_cli_is_the_table(const std::string& command, const OptionTable<R>& table) {
  const CLI::App* cmd = the_app().get_subcommand(command);
  std::set<std::string> in_cli, in_table;
  for (const CLI::Option* o : cmd->get_options()) {
    if (o->get_name() == "--help") continue;
    in_cli.insert(o->get_name());
    const OptionRow<R>* row = find_option(table, o->get_name());
    if (row == nullptr) {
      ADD_FAILURE() << command << ": " << o->get_name() << " is declared on the command line but not in its table";
      continue;
    }
    EXPECT_EQ(o->get_name(false, true), row->flags) << command << " " << o->get_name();
    if (!row->memory_size) {  // --max-memory's help adds this machine's half of RAM
      EXPECT_EQ(o->get_description(), row->help) << command << " " << o->get_name();
    }
    std::set<std::string> excludes;
    for (const CLI::Option* e : o->get_excludes()) excludes.insert(e->get_name());
    // CLI11 keeps an exclusion on both options: the row's and the rows that exclude it.
    std::set<std::string> expected(row->excludes.begin(), row->excludes.end());
    for (const OptionRow<R>& other : table)
      for (const std::string& e : other.excludes)
        if (e == o->get_name()) expected.insert(long_flag(other.flags));
    EXPECT_EQ(excludes, expected) << o->get_name();
  }
  for (const OptionRow<R>& row : table) in_table.insert(long_flag(row.flags));
  EXPECT_EQ(in_cli, in_table) << command;
}

TEST(OptionTables, TheCommandLineDeclaresEachRowOfTheTableAndNothingElse) {
  expect_cli_is_the_table("compensate", compensate_options());
  expect_cli_is_the_table("simulate", simulate_options());
  expect_cli_is_the_table("validate", validate_options());
  expect_cli_is_the_table("export", export_options());
}

TEST(OptionTables, DocsMatchTheTables) {
  std::ifstream in(std::string(CABLELASH_SOURCE_DIR) + "/docs/cli.md");
  std::stringstream text;
  text << in.rdbuf();
  ASSERT_TRUE(in) << "docs/cli.md";
  for (const std::string& command : cli::table_commands()) {
    const std::string start = cli::section_start(command);
    const std::size_t at = text.str().find(start);
    ASSERT_NE(at, std::string::npos) << "docs/cli.md has no " << start;
    const std::size_t end = text.str().find(cli::kSectionEnd, at);
    ASSERT_NE(end, std::string::npos);
    EXPECT_EQ(text.str().substr(at + start.size(), end - at - start.size()), cli::option_section(command))
        << "docs/cli.md's options of " << command
        << " differ from its table: `cmake --build build --target update-cli-options` rewrites them";
  }
}

/// The flag a library problem about `request` is named by, through run_with_flags and the table.
template <class R>
std::string flag_named(const OptionTable<R>& table, const CheckResult& problem) {
  if (!problem) return "(no problem)";
  try {
    cli::run_with_flags(cli::table_flag_names(table), [&] { throw_if(problem); });
  } catch (const UsageError& e) {
    const std::string m = e.what();
    return m.substr(0, m.find(':'));
  } catch (const FieldError& e) {
    return "(unnamed field " + e.problem().field + ")";
  }
  return "(not thrown)";
}

TEST(OptionTables, EveryFieldCompensatesChecksNameIsAFlagOfItsTable) {
  const OptionTable<CompensateRequest>& table = compensate_options();
  CompensateRequest base;
  base.trajectory = "sine:amp=1,freq=1";
  base.duration_s = 1.0;
  base.params = BacklashParams{1.0, 1.0, -1.0};
  ASSERT_FALSE(base.check().has_value());
  CompensateRequest r = base;
  r.trajectory.clear();
  EXPECT_EQ(flag_named(table, r.check()), "--desired");
  r = base;
  r.duration_s.reset();
  EXPECT_EQ(flag_named(table, r.check()), "--duration");
  r = base;
  r.params_file = "p.json";
  EXPECT_EQ(flag_named(table, r.check()), "--params");
  r = base;
  r.inverse.zeta = -1.0;
  EXPECT_EQ(flag_named(table, r.check()), "--zeta");
  r = base;
  r.inverse.omega = 0.0;
  EXPECT_EQ(flag_named(table, r.check()), "--omega");
  r = base;
  r.inverse.kind = InverseKind::zhou;
  r.inverse.k = -1.0;
  EXPECT_EQ(flag_named(table, r.check()), "--k");
  r = base;
  r.inverse.dead_band = -1.0;
  EXPECT_EQ(flag_named(table, r.check()), "--dead-band");
  r = base;
  r.params = BacklashParams{-1.0, 1.0, -1.0};
  EXPECT_EQ(flag_named(table, r.params->check()), "--m");
  r.params = BacklashParams{1.0, -1.0, 1.0};
  EXPECT_EQ(flag_named(table, r.params->check()), "--c-l");
}

TEST(OptionTables, EveryFieldExportsChecksNameIsAFlagOfItsTable) {
  const OptionTable<ExportRequest>& table = export_options();
  ExportRequest base;
  base.params_file = "p.json";
  base.output = "comp.c";
  ASSERT_FALSE(base.check().has_value());
  ExportRequest r = base;
  r.rate_hz = -1.0;
  EXPECT_EQ(flag_named(table, r.check()), "--rate");
  r = base;
  r.prefix = "9lives";
  EXPECT_EQ(flag_named(table, r.check()), "--prefix");
  r = base;
  r.output = "comp.txt";
  EXPECT_EQ(flag_named(table, r.check()), "-o");  // as the command has named it
  r = base;
  r.inverse.omega = -1.0;
  EXPECT_EQ(flag_named(table, r.check()), "--omega");
}

TEST(OptionTables, TheRecordedCommandLineParsesBackToTheSameRequest) {
  // A request set through the command line, rebuilt from the table, parsed again: the
  // same words (so pasting the recorded command line makes the same request).
  const std::vector<std::string> words{"compensate", "--trajectory", "sine:amp=10,freq=0.1", "--rate", "250",
                                       "--duration", "2.5", "--m", "0.9", "--c-r", "1.5", "--c-l", "-1",
                                       "--angle-units", "rad", "--inverse", "zhou", "--k", "0.25",
                                       "-o", "c.csv", "--max-memory", "2G"};
  const auto parse = [](const std::vector<std::string>& argv) {
    CLI::App app{"cablelash"};
    auto request = std::make_shared<CompensateRequest>();
    bool quiet = false;
    CLI::App* cmd = app.add_subcommand("compensate");
    cli::add_table_options(*cmd, compensate_options(), *request, {{"--quiet", &quiet}});
    std::vector<std::string> reversed(argv.rbegin(), argv.rend());
    app.parse(reversed);
    return *request;
  };
  const CompensateRequest first = parse(words);
  const std::vector<std::string> again = option_command_line(compensate_options(), first, {"compensate"});
  EXPECT_EQ(again, (std::vector<std::string>{"compensate", "--trajectory", "sine:amp=10,freq=0.1", "--rate", "250",
                                              "--duration", "2.5", "--m", "0.9", "--c-r", "1.5", "--c-l", "-1",
                                              "--angle-units", "rad", "--inverse", "zhou", "--k", "0.25", "-o",
                                              "c.csv", "--max-memory", "2147483648"}));
  const CompensateRequest second = parse(again);
  EXPECT_EQ(second.rate_hz, 250.0);
  EXPECT_EQ(*second.duration_s, 2.5);
  EXPECT_EQ(second.params->c_l, -1.0);
  EXPECT_EQ(second.angle_unit, AngleUnit::rad);
  EXPECT_EQ(second.inverse.kind, InverseKind::zhou);
  EXPECT_EQ(second.max_memory_bytes, 2.0 * 1024 * 1024 * 1024);  // "2G": binary units
  EXPECT_EQ(option_command_line(compensate_options(), second, {"compensate"}), again);
}

}  // namespace
}  // namespace cablelash
