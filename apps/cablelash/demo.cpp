// `cablelash demo [-o DIR]`: the main job on the bundled default, as the documented
// commands in order (each step is the same command a user would type, run in-process):
//   simulate laprotek → identify → sweep ζ/ω (backlash plant, within the actuator limits,
//   the best 3 confirmed on the cable plant) → evaluate none,
//   exact, zhou, the paper's smooth and the best smooth on the cable plant → report.
// Ends with the path of index.html and the table of the inverses beside the paper's.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/core/provenance.hpp"
#include "cablelash/io/file_io.hpp"
#include "cablelash/io/output_set.hpp"
#include "commands.hpp"

namespace cablelash::cli {

namespace {

// The paper's Laprotek experiment (Section III.A): 10° at 0.1 Hz; smooth at ζ 1, ω 50 rad/s.
constexpr const char* kDesired = "sine:amp=10,freq=0.1";
constexpr const char* kRunSeconds = "30";
// The grid: its best (within the torque limit) lies inside it, not on an edge (tested).
constexpr const char* kZetaGrid = "0.3:3:12";
constexpr const char* kOmegaGrid = "5:500:14";

/// Runs one subcommand as `cablelash ARGS...` would.
void run_step(const std::vector<std::string>& args) {
  CLI::App app{"cablelash"};
  app.require_subcommand(1);
  add_commands(app);  // the program's own set: a step parses as `cablelash ARGS...` does
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them last first
  // The step's files record the step's own command line (the same program, in the same folder).
  const std::optional<Invocation> demo = invocation();
  Invocation step;
  step.argv = {demo && !demo->argv.empty() ? demo->argv.front() : "cablelash"};
  step.argv.insert(step.argv.end(), args.begin(), args.end());
  step.cwd = demo ? demo->cwd : std::filesystem::current_path().string();
  set_invocation(step);
  struct Restore {
    const std::optional<Invocation>& was;
    ~Restore() {
      if (was) set_invocation(*was);
    }
  } restore{demo};
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    throw SolverError("demo: the step `cablelash " + args.front() + "` was refused: " + e.what());
  }
}

struct Step {
  std::string what;
  std::vector<std::string> args;
};

}  // namespace

void add_demo_command(CLI::App& app) {
  auto out = std::make_shared<std::string>("out");
  CLI::App* cmd = app.add_subcommand("demo", kDemoDescription);
  cmd->footer("Writes DIR/ (default out/): the log, params.json, sweep.csv/.json, run-*.csv and report/index.html.");
  cmd->add_option("-o,--output", *out, "output folder")->capture_default_str();
  cmd->callback([out] {
    namespace fs = std::filesystem;
    const fs::path dir(*out);
    OutputSet folder;  // each step writes its files through its own set, into this folder
    folder.folder(*out, "-o");
    folder.commit();
    const std::string log = (dir / "laprotek-log.csv").string(), params = (dir / "laprotek-params.json").string();
    const std::string sweep = (dir / "sweep.csv").string(), summary = (dir / "sweep.json").string();
    const auto t0 = std::chrono::steady_clock::now();
    auto say = [&](int n, const std::string& what) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::cerr << "demo [" << n << "/5, " << static_cast<int>(s) << " s]: " << what << "\n";
    };
    say(1, "simulate the laprotek drive (60 s, CVODE)");
    run_step({"simulate", "--scenario", "laprotek", "--duration", "60", "-o", log, "-q"});
    say(2, "identify its backlash (batch least squares, Ceres)");
    run_step({"identify", log, "--input-col", "motor", "--output-col", "output", "-o", params, "-q"});
    say(3, std::string("sweep zeta ") + kZetaGrid + " x omega " + kOmegaGrid +
               " rad/s on the identified backlash within the motor's limits (no sample at the torque limit), "
               "confirm the 3 best on the cable plant");
    run_step({"sweep", "--params", params, "--scenario", "laprotek", "--trajectory", kDesired, "--duration", kRunSeconds,
              "--zeta", kZetaGrid, "--omega", kOmegaGrid, "--spacing", "log", "--max-saturation-fraction", "0",
              "--confirm", "3", "--confirm-plant", "cable", "-o", sweep, "--summary", summary, "-q"});
    const nlohmann::json s = nlohmann::json::parse(read_file(summary));
    if (!s.contains("recommended") || !s["recommended"].contains("run") || !s["recommended"]["run"].is_object())
      throw SolverError("demo: the sweep recommends no (zeta, omega) within the actuator limits (" + summary + ")");
    if (s["best_on_edge"].is_object())
      std::cerr << "demo: warning: " << s["best_on_edge"]["message"].get<std::string>() << "\n";
    const nlohmann::json& best = s["recommended"]["run"];
    const std::string zeta = format_number(best.at("zeta").get<double>());
    const std::string omega = format_number(best.at("omega_rad_s").get<double>());
    std::vector<Step> runs = {{"none", {"--inverse", "none"}},
                              {"exact", {"--inverse", "exact"}},
                              {"zhou", {"--inverse", "zhou", "--k", "1"}},
                              {"smooth", {"--inverse", "smooth", "--zeta", "1", "--omega", "50"}},
                              {"smooth-best", {"--inverse", "smooth", "--zeta", zeta, "--omega", omega}}};
    std::vector<std::string> report = {"report", "--params", params, "--log", log, "--sweep", sweep};
    say(4, "evaluate none, exact, zhou, smooth (zeta 1, omega 50) and smooth (zeta " + message_number(best["zeta"].get<double>()) +
               ", omega " + message_number(best["omega_rad_s"].get<double>()) + ") on the cable plant");
    for (const Step& r : runs) {
      const std::string csv = (dir / ("run-" + r.what + ".csv")).string();
      std::vector<std::string> a = {"evaluate", "--params", params, "--scenario", "laprotek", "--trajectory", kDesired,
                                    "--duration", kRunSeconds, "--plant", "cable", "-o", csv, "-q"};
      a.insert(a.end(), r.args.begin(), r.args.end());
      run_step(a);
      report.insert(report.end(), {"--evaluation", csv});
    }
    say(5, "report");
    const std::string report_dir = (dir / "report").string();
    report.insert(report.end(), {"-o", report_dir, "-q"});
    run_step(report);
    // The comparison table of report.md, with the paper's column.
    std::istringstream md(read_file((dir / "report" / "report.md").string()));
    std::string line;
    bool in_section = false;
    while (std::getline(md, line)) {
      if (line.rfind("#", 0) == 0) in_section = line == "## Inverses compared";  // its first table only
      else if (in_section && line.rfind("|", 0) == 0) std::cout << line << "\n";
    }
    say(5, "done");
    std::cout << fs::absolute(dir / "report" / "index.html").lexically_normal().string() << "\n";
  });
}

}  // namespace cablelash::cli
