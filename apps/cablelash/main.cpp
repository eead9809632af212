// cablelash: identify, compensate and simulate backlash in cable-conduit drives.
#include <exception>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "cablelash/core/error.hpp"
#include "cablelash/core/version.hpp"
#include "cablelash/io/file_io.hpp"
#include "commands.hpp"

int main(int argc, char** argv) {
  // SIGINT/SIGTERM while outputs are being written: no temporaries left, nothing half replaced.
  cablelash::install_output_cleanup_on_signals();
  CLI::App app{"cablelash: identify, compensate and simulate backlash in cable-conduit drives"};
  app.name("cablelash");
  app.set_version_flag("--version", std::string("cablelash ") + cablelash::kVersion);
  app.require_subcommand(1);
  app.fallthrough(false);

  cablelash::cli::add_compensate_command(app);
  cablelash::cli::add_simulate_command(app);
  cablelash::cli::add_identify_command(app);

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
    std::cerr << "cablelash: " << e.what() << " (see --help)\n";
    return static_cast<int>(cablelash::ExitCode::usage);
  } catch (const cablelash::Error& e) {
    std::cerr << "cablelash: error: " << e.what() << "\n";
    return static_cast<int>(e.code());
  } catch (const std::exception& e) {
    std::cerr << "cablelash: internal error: " << e.what() << "\n";
    return static_cast<int>(cablelash::ExitCode::internal);
  }
  return 0;
}
