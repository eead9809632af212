// cablelash: identify, compensate and simulate backlash in cable-conduit drives.
#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>

#include <unistd.h>

#include <CLI/CLI.hpp>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/core/provenance.hpp"
#include "cablelash/core/version.hpp"
#include "cablelash/identify/solver_messages.hpp"
#include "cablelash/io/file_io.hpp"
#include "commands.hpp"

namespace {

constexpr std::size_t kMaxLine = 360;  //!< [characters] shown of a message line, after "cablelash: error: "

/// A message as it goes to the terminal: one line (a newline in a file name or a quoted
/// field shows as "\\n"), control bytes and invalid UTF-8 escaped, cut at kMaxLine
/// characters, whatever input text it quotes.
std::string for_terminal(const std::string& message) {
  // Escaped, then cut by what is shown (an escape "\\xff" shows 4 characters).
  std::string line = cablelash::quote_for_message(message, 400);
  std::size_t shown = 0, cut = 0;
  for (; cut < line.size(); ++cut) {
    if ((static_cast<unsigned char>(line[cut]) & 0xC0) == 0x80) continue;  // UTF-8 continuation
    if (++shown > kMaxLine) break;
  }
  if (cut < line.size()) line = line.substr(0, cut) + "…";
  return line;
}

#ifdef CABLELASH_FIGURES_PROGRAM
/// plot, report and demo run in CABLELASH_FIGURES_PROGRAM, beside this program: its
/// figures' libraries (OpenCV, FreeType, X11, cmark) stay out of every other command's
/// start-up. The same argv, so its messages and recorded command line are this one's.
bool figures_command(const char* name) {
  const std::string_view n(name);
  return n == "report" || n == "demo" || (CABLELASH_FIGURES_PLOT && n == "plot");
}

[[noreturn]] void run_figures_program(char** argv) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path figures = (ec ? std::filesystem::path(argv[0]) : self).parent_path() / CABLELASH_FIGURES_PROGRAM;
  ::execv(figures.c_str(), argv);
  std::cerr << "cablelash: error: " << argv[1] << ": cannot run " << for_terminal(figures.string()) << " (it draws "
            << "the figures and reports): " << std::strerror(errno) << "\n";
  std::exit(static_cast<int>(cablelash::ExitCode::internal));
}
#endif

}  // namespace

int main(int argc, char** argv) {
#ifdef CABLELASH_FIGURES_PROGRAM
  if (argc >= 2 && figures_command(argv[1])) run_figures_program(argv);
#endif
  // Every file a command writes records this command line and folder (its provenance).
  cablelash::set_invocation(argc, argv);
  // SIGINT/SIGTERM while outputs are being written: no temporaries left, nothing half replaced.
  cablelash::install_output_cleanup_on_signals();
  // Ceres' glog lines become identify's warnings (none with --quiet), never raw stderr.
  cablelash::route_solver_messages();
  CLI::App app{"cablelash: identify, compensate and simulate backlash in cable-conduit drives"};
  app.name("cablelash");
  app.set_version_flag("--version", std::string("cablelash ") + cablelash::kVersion);
  app.require_subcommand(1);
  app.fallthrough(false);

  cablelash::cli::add_commands(app);
#ifdef CABLELASH_FIGURES_PROGRAM
  // Listed in --help; run by the figures program before any parsing here.
  app.add_subcommand("report", cablelash::cli::kReportDescription);
  app.add_subcommand("demo", cablelash::cli::kDemoDescription);
  if (CABLELASH_FIGURES_PLOT) app.add_subcommand("plot", cablelash::cli::kPlotDescription);
#endif

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // Usage errors: one line, exit 2 (CLI11's own codes are not the documented ones).
    std::cerr << "cablelash: " << for_terminal(e.what()) << " (see --help)\n";
    return static_cast<int>(cablelash::ExitCode::usage);
  } catch (const cablelash::Error& e) {
    std::cerr << "cablelash: error: " << for_terminal(e.what()) << "\n";
    return static_cast<int>(e.code());
  } catch (const std::exception& e) {
    std::cerr << "cablelash: internal error: " << for_terminal(e.what()) << "\n";
    return static_cast<int>(cablelash::ExitCode::internal);
  }
  return 0;
}
