#pragma once
// `cablelash sweep`'s files read back (docs/sweep.md): the table (sweep.csv, one row per
// run) as a ζ × ω grid, and the summary (sweep.json: best, refined, baselines).
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace cablelash::report {

struct SweepRunValue {
  std::string name;             //!< "none", "exact", "zhou k=1", "smooth ζ 1, ω 50", ...
  double zeta = 0.0, omega = 0.0;
  double lambda = 0.0;          //!< [-] an adaptive sweep's forgetting factor (0: none)
  double max_error = 0.0;       //!< [deg]
  double rms_error = 0.0;       //!< [deg]
  double saturation = 0.0;      //!< [-] fraction of the window at the torque limit
  std::string status = "ok";
};

struct SweepInput {
  std::string table_path;                 //!< sweep.csv
  std::string summary_path;               //!< sweep.json ("" when there is none)
  nlohmann::json settings;                //!< as the table records them
  nlohmann::json provenance;              //!< the summary's, else the table's (null when neither records one)
  std::optional<nlohmann::json> summary;
  std::vector<double> zeta, omega;        //!< grid values (ζ rows, ω columns)
  /// An adaptive sweep's λ axis (empty otherwise). Each cell then holds the λ whose max
  /// error is smallest there (`cell_lambda`), as the heatmap's caption says.
  std::vector<double> lambda;
  std::vector<double> cell_lambda;        //!< ζ-major, NaN where no λ ran ok
  bool log_spacing = false;
  std::vector<double> max_error, rms_error, saturation;  //!< ζ-major, NaN where the run failed
  std::vector<std::string> status;        //!< per cell
  std::vector<SweepRunValue> baselines;   //!< none, exact, zhou from the table
  std::optional<SweepRunValue> best, refined;  //!< from the summary (best: else the grid minimum of max error)
  std::size_t failed = 0;                 //!< runs whose status is not ok
  std::string metric = "max_error_deg";   //!< the summary's objective
  /// A sweep over many plants (settings "plants"): their files; each cell and baseline
  /// then shows its worst plant (max of each metric; a failure on any plant fails it).
  std::vector<std::string> plants;
};

/// `path` is the table or the summary; the other is found beside it (same stem, .csv /
/// .json) or named by the summary. DataError / InputError naming the file.
[[nodiscard]] SweepInput read_sweep_input(const std::string& path);

}  // namespace cablelash::report
