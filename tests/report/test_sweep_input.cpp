// A sweep table read for the report: over many plants each cell and baseline is its worst
// plant, and the summary's per-plant errors at the choice come along.
#include "cablelash/report/sweep_input.hpp"

#include <algorithm>
#include <filesystem>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "cablelash/core/trajectory.hpp"
#include "cablelash/eval/sweep.hpp"

namespace cablelash {
namespace {

namespace fs = std::filesystem;

TEST(SweepInput, OverManyPlantsEachCellAndBaselineIsItsWorstPlant) {
  const fs::path dir = fs::temp_directory_path() / ("cablelash-sweep-input-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  SweepRequest r;
  SweepSettings& s = r.settings;
  s.setup.scenario = load_scenario("laprotek");
  s.setup.servo = ServoParams::parse("ideal");
  s.setup.input_unit = "mm";
  s.setup.backlash = {2.0, 14.0, 13.0};
  const SampledTrajectory d = sample_trajectory(parse_trajectory("sine:amp=6,freq=0.5,offset=30"), 200.0, 4.0);
  s.setup.t = d.t;
  s.setup.u_d = d.value;
  s.setup.settle_s = 2.0;
  s.desired_source = {{"trajectory", "sine"}};
  s.zeta = {0.7, 1.4, 2};
  s.omega = {20.0, 80.0, 2};
  s.zhou_k = {};
  s.plants = {PlantModel{BacklashParams{2.0, 14.05, 13.05}, "near.json", "h1"},
              PlantModel{BacklashParams{2.0, 13.9, 12.9}, "far.json", "h2"}};
  r.output = (dir / "t.csv").string();
  r.threads = 1;
  const SweepReport rep = run_sweep(r);
  const report::SweepInput in = report::read_sweep_input(r.output);
  ASSERT_EQ(in.plants, (std::vector<std::string>{"near.json", "far.json"}));
  // Runs 0..5 on the first plant, 6..11 on the second; the grid from run 2 (ζ-major).
  for (std::size_t cell = 0; cell < 4; ++cell) {
    const SweepRow& a = rep.rows[2 + cell];
    const SweepRow& b = rep.rows[8 + cell];
    EXPECT_EQ(in.max_error[cell], std::max(a.metrics.max_error_deg, b.metrics.max_error_deg));
    EXPECT_EQ(in.rms_error[cell], std::max(a.metrics.rms_error_deg, b.metrics.rms_error_deg));
  }
  ASSERT_EQ(in.baselines.size(), 2u);  // none and exact, once each
  // exact: m delta on each plant, 0.1 and 0.2 deg: the worst is 0.2.
  EXPECT_EQ(in.baselines[1].name, "exact");
  EXPECT_NEAR(in.baselines[1].max_error, 0.2, 1e-9);
  ASSERT_TRUE(in.best);
  EXPECT_EQ(in.best->max_error, *std::min_element(in.max_error.begin(), in.max_error.end()));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cablelash
