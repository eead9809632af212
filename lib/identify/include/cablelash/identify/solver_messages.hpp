#pragma once
// Ceres reports through glog, which writes to stderr (or log files) on its own. A program
// routes those messages into its own with route_solver_messages(): nothing of glog's
// reaches stderr, and each run's messages come back through take_solver_messages() (run_identify
// adds them to its report's warnings, which the command prints unless --quiet).
#include <string>
#include <vector>

namespace cablelash {

/// Once per program (main): glog messages of severity WARNING and above are kept for
/// take_solver_messages() ("ceres: ..."), none go to stderr or to log files.
void route_solver_messages();

/// The messages kept since the last call, oldest first.
[[nodiscard]] std::vector<std::string> take_solver_messages();

}  // namespace cablelash
