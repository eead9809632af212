// The report holds the numbers of the files it was given (parsed back from report.md),
// only the sections of its inputs, and nothing at all when an input is bad.
#include "cablelash/report/report.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cablelash/core/error.hpp"
#include "cablelash/core/problem.hpp"
#include "pi_fixture.hpp"

using namespace cablelash;
using namespace cablelash::report;

namespace {

const std::string kRoot = CABLELASH_SOURCE_DIR;

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("cablelash_report_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The cells of the Markdown table row whose first cell is `first`.
std::vector<std::string> row(const std::string& md, const std::string& first) {
  std::istringstream in(md);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("| " + first + " |", 0) != 0) continue;
    std::vector<std::string> cells;
    std::string cell;
    for (std::size_t i = 1; i < line.size(); ++i) {
      if (line[i] == '|' && line[i - 1] != '\\') {
        const auto a = cell.find_first_not_of(' '), b = cell.find_last_not_of(' ');
        cells.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
        cell.clear();
      } else {
        cell += line[i];
      }
    }
    return cells;
  }
  return {};
}

double number(const std::string& s) {
  std::size_t used = 0;
  const double v = std::stod(s, &used);
  EXPECT_EQ(used, s.size()) << "not a number: " << s;
  return v;
}

void expect_close(const std::string& text, double want) {
  EXPECT_NEAR(number(text), want, std::fabs(want) * 5e-6 + 1e-300) << text;
}

}  // namespace

TEST(Report, HoldsTheParameterFilesNumbers) {
  const auto dir = scratch("params");
  ReportRequest r;
  r.params = kRoot + "/data/params/laprotek.json";
  r.log = kRoot + "/data/logs/laprotek.csv";
  r.output_dir = dir.string();
  const ReportResult out = run_report(r);
  const std::string md = slurp(dir / "report.md");
  EXPECT_EQ(md, out.markdown);
  std::ifstream in(*r.params);
  const nlohmann::json doc = nlohmann::json::parse(in);
  for (const char* k : {"m", "c_r", "c_l"}) {
    const auto cells = row(md, k);
    ASSERT_EQ(cells.size(), 4u) << k;
    expect_close(cells[1], doc[k].get<double>());
    expect_close(cells[2], doc["standard_errors"][k].get<double>());
  }
  expect_close(row(md, "width c_r − c_l").at(1), doc["c_r"].get<double>() - doc["c_l"].get<double>());
  expect_close(row(md, "RMS of u − B(v) over the whole log (rms\\_simulation)").at(1), doc["fit"]["rms_simulation"].get<double>());
  expect_close(row(md, "RMS of the best constant-gain line over the whole log (rms\\_linear)").at(1), doc["fit"]["rms_linear"].get<double>());
  const auto samples = row(md, "count");
  ASSERT_EQ(samples.size(), 5u);
  EXPECT_EQ(number(samples[1]), doc["samples"]["total"].get<double>());
  EXPECT_EQ(number(samples[2]), doc["samples"]["moving_up"].get<double>());
  EXPECT_EQ(number(samples[3]), doc["samples"]["moving_down"].get<double>());
  EXPECT_EQ(out.sections, (std::vector<std::string>{"The answer", "Identified backlash"}));
  EXPECT_NE(md.find("cablelash identify ../logs/laprotek.csv --input-col motor --output-col output"), std::string::npos);
  EXPECT_NE(md.find("cablelash " + std::string("0.")), std::string::npos);  // the tool version
  if (report_has_figures()) {
    for (const char* f : {"fig-loop.png", "fig-residuals.png", "fig-inverses.png"}) {
      EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
      EXPECT_NE(md.find(std::string("](") + f + ")"), std::string::npos) << f;
    }
  }
  const std::string html = slurp(dir / "index.html");
  EXPECT_NE(html.find("<table>"), std::string::npos);
  EXPECT_NE(html.find("<p>" + row(md, "m").at(1) + "</p>"), std::string::npos);  // the same numbers
  EXPECT_EQ(html.find("data:image"), std::string::npos);
}

TEST(Report, ComparesTheRunsWithTheMetricsTheyRecorded) {
  const auto dir = scratch("runs");
  const auto in = dir / "in";
  std::filesystem::create_directories(in);
  const std::vector<std::pair<std::string, double>> runs = {{"none", 1.95123}, {"exact", 1.10456}, {"smooth", 0.0641234}};
  std::vector<std::string> paths;
  for (const auto& [kind, max_error] : runs) {
    const auto csv = in / (kind + ".csv");
    std::ofstream c(csv);
    c << "t,u_d,v,theta_m,u,error,motor_rate,torque\n";
    for (int i = 0; i <= 2000; ++i) {
      const double t = i * 0.01, ud = 10 * std::sin(2 * M_PI * 0.1 * t), e = max_error * std::sin(t);
      c << t << "," << ud << "," << ud << "," << ud << "," << ud - e << "," << e << ",0,0\n";
    }
    c.close();
    nlohmann::json meta = {{"tool", "cablelash evaluate"}, {"version", "0.2.0"},
                           {"inverse", {{"kind", kind}}},  {"scenario", {{"name", "laprotek"}}},
                           {"series", csv.string()},       {"settle_s", 10.0},
                           {"metrics", {{"max_error_deg", max_error}, {"rms_error_deg", max_error / std::sqrt(2.0)},
                                        {"max_tracking_deg", 0.5}, {"peak_torque_Nm", 0.3}, {"saturation_fraction", 0.125},
                                        {"solver", {{"steps", 1234}, {"rhs_evals", 2345}}}}}};
    if (kind == "smooth") meta["inverse"].update({{"zeta", 1.0}, {"omega_rad_s", 50.0}});
    // Runs on the bundled Laprotek scenario as bundled: the paper's column beside them.
    meta["provenance"] = {{"params_hash", "p1"}, {"scenario_hash", "s1"}, {"bundled_scenario", "laprotek"}};
    std::ofstream(csv.string() + ".metrics.json") << meta.dump();
    paths.push_back(csv.string());
  }
  ReportRequest r;
  r.evaluations = paths;
  r.output_dir = (dir / "out").string();
  const ReportResult out = run_report(r);
  EXPECT_EQ(out.sections.at(0), "The answer");
  EXPECT_EQ(out.sections.at(1), "Inverses compared");
  const std::string& md = out.markdown;
  for (const auto& [kind, max_error] : runs) {
    const auto cells = row(md, kind);
    ASSERT_GE(cells.size(), 8u) << kind << "\n" << md;
    expect_close(cells[2], max_error);
    expect_close(cells[3], max_error / std::sqrt(2.0));
    expect_close(cells[6], 12.5);  // saturation 0.125 as %
  }
  EXPECT_EQ(row(md, "none").at(7), "≈ 2");  // the paper's Laprotek numbers
  EXPECT_EQ(row(md, "smooth").at(7), "≈ 0.2");  // at the paper's ζ 1, ω 50 only
  EXPECT_EQ(row(md, "smooth").at(1), "ζ 1, ω 50 rad/s");
  EXPECT_NE(md.find("Solver statistics"), std::string::npos);
  EXPECT_EQ(md.find("Identified backlash"), std::string::npos);  // no params given: no such section
  EXPECT_NE(md.find("cablelash evaluate"), std::string::npos);
  if (report_has_figures()) {
    EXPECT_EQ(out.figure_paths.size(), 3u);
    for (const auto& f : out.figure_paths) EXPECT_TRUE(std::filesystem::exists(f)) << f;
  }
}

/// A run's metrics file with the given provenance (params and scenario hashes).
std::string run_with(const std::filesystem::path& dir, const std::string& name, const std::string& params_hash,
                     const std::string& scenario_hash, const std::string& bundled) {
  const auto csv = dir / (name + ".csv");
  std::ofstream c(csv);
  c << "t,u_d,v,theta_m,u,error,motor_rate,torque\n";
  for (int i = 0; i <= 200; ++i) c << i * 0.1 << ",1,1,1,0.9,0.1,0,0\n";
  c.close();
  const nlohmann::json meta = {{"tool", "cablelash evaluate"},
                               {"inverse", {{"kind", name}}},
                               {"scenario", {{"name", "laprotek"}}},
                               {"series", csv.string()},
                               {"metrics", {{"max_error_deg", 0.1}, {"rms_error_deg", 0.1}, {"max_tracking_deg", 0.0}}},
                               {"provenance", {{"params_hash", params_hash}, {"scenario_hash", scenario_hash},
                                               {"bundled_scenario", bundled}}}};
  std::ofstream(csv.string() + ".metrics.json") << meta.dump();
  return csv.string();
}

TEST(Report, RefusesRunsOfDifferentParamsOrScenariosUnlessAllowed) {
  const auto dir = scratch("mixed");
  ReportRequest r;
  r.output_dir = (dir / "out").string();
  r.evaluations = {run_with(dir, "none", "aaaa", "ssss", "laprotek"), run_with(dir, "exact", "bbbb", "ssss", "laprotek")};
  try {
    (void)run_report(r);
    ADD_FAILURE() << "runs of two parameter files were reported together";
  } catch (const DataError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("none.csv.metrics.json and "), std::string::npos) << m;
    EXPECT_NE(m.find("exact.csv.metrics.json were made from different parameters (params_hash aaaa and bbbb)"),
              std::string::npos) << m;
    EXPECT_NE(m.find("--allow-mixed"), std::string::npos) << m;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "report.md"));
  r.evaluations[1] = run_with(dir, "exact", "aaaa", "tttt", "");
  EXPECT_THROW((void)run_report(r), DataError);  // different scenarios
  r.allow_mixed = true;
  const ReportResult out = run_report(r);
  EXPECT_NE(out.markdown.find("source (--allow-mixed)"), std::string::npos);
  const auto none = row(out.markdown, "none"), exact = row(out.markdown, "exact");
  EXPECT_NE(none.back().find("params aaaa, scenario laprotek ssss (bundled)"), std::string::npos) << none.back();
  EXPECT_NE(exact.back().find("params aaaa, scenario laprotek tttt"), std::string::npos) << exact.back();
  EXPECT_EQ(exact.back().find("(bundled)"), std::string::npos) << exact.back();
  // Equal hashes: one source, no refusal, no source column.
  r.allow_mixed = false;
  r.evaluations[1] = run_with(dir, "exact", "aaaa", "ssss", "laprotek");
  EXPECT_EQ(run_report(r).markdown.find("source (--allow-mixed)"), std::string::npos);
}

TEST(Report, ThePapersColumnOnlyBesideTheBundledScenario) {
  const auto dir = scratch("paper");
  ReportRequest r;
  r.output_dir = (dir / "out").string();
  r.evaluations = {run_with(dir, "none", "aaaa", "ssss", "")};  // a scenario named laprotek, not the bundled one
  EXPECT_EQ(run_report(r).markdown.find("paper max error"), std::string::npos);
  r.evaluations = {run_with(dir, "none", "aaaa", "ssss", "laprotek")};
  EXPECT_NE(run_report(r).markdown.find("paper max error"), std::string::npos);
}

TEST(Report, EmbedPutsTheFiguresIntoTheHtml) {
  if (!report_has_figures()) GTEST_SKIP() << "built without the plot module";
  const auto dir = scratch("embed");
  ReportRequest r;
  r.params = kRoot + "/data/params/laprotek.json";
  r.output_dir = dir.string();
  r.embed = true;
  (void)run_report(r);
  const std::string html = slurp(dir / "index.html");
  EXPECT_NE(html.find("<img src=\"data:image/png;base64,iVBORw0KGgo"), std::string::npos);  // PNG signature
  EXPECT_EQ(html.find("src=\"fig-"), std::string::npos);
}

TEST(Report, ABadInputIsAnErrorNamingItAndNothingIsWritten) {
  const auto dir = scratch("bad");
  std::ofstream(dir / "broken.json") << "{\"m\": ";
  ReportRequest r;
  r.params = kRoot + "/data/params/laprotek.json";
  r.trace = (dir / "missing-trace.csv").string();
  r.output_dir = (dir / "out").string();
  try {
    (void)run_report(r);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing-trace.csv"), std::string::npos) << e.what();
  }
  r.trace.reset();
  r.evaluations = {(dir / "broken.json").string()};
  EXPECT_THROW((void)run_report(r), DataError);
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  ReportRequest none;
  none.output_dir = dir.string();
  EXPECT_THROW(none.validate(), FieldError);
}

// identify --model auto's PI file: its operators, its fit, the model comparison (in-sample
// and held-out rms of each candidate as the file records them, the chosen one marked), the
// command that made it, and the loop and weight figures.
TEST(Report, APiFileHasItsOperatorsTheModelComparisonAndItsFigures) {
  const auto dir = scratch("pi");
  const test::PiFixture f = test::write_pi_fixture(dir);
  ReportRequest r;
  r.params = f.params.string();
  r.output_dir = (dir / "out").string();
  const ReportResult out = run_report(r);
  const std::string& md = out.markdown;
  EXPECT_EQ(out.sections, (std::vector<std::string>{"The answer", "Identified Prandtl–Ishlinskii model"}));
  expect_close(row(md, "linear gain g").at(1), f.linear_gain);
  expect_close(row(md, "offset d").at(1), f.offset);
  expect_close(row(md, "slope on a long stroke g + Σ w_i").at(1), f.linear_gain + 1.0 + 2.0 + 0.5);
  for (std::size_t i = 0; i < 3; ++i) {
    const auto cells = row(md, std::to_string(i + 1));
    ASSERT_EQ(cells.size(), 4u) << i;
    expect_close(cells[1], f.thresholds[i]);
    expect_close(cells[2], f.weights[i]);
  }
  const auto backlash = row(md, "backlash (batch)"), pi = row(md, "pi (3 operators)");
  ASSERT_EQ(backlash.size(), 5u);
  ASSERT_EQ(pi.size(), 5u);
  expect_close(backlash[1], 0.91);
  expect_close(backlash[2], 0.97);
  expect_close(pi[1], 0.11);
  expect_close(pi[2], 0.13);
  EXPECT_EQ(pi[4], "**chosen**");
  EXPECT_EQ(backlash[4], "");
  // The command: --model auto, the given thresholds, no "--method nnls" (not a flag).
  EXPECT_NE(md.find("cablelash identify log.csv --input-col v --output-col u --input-units mm --model auto "
                    "--thresholds 0,0.5,1"), std::string::npos);
  EXPECT_EQ(md.find("--method nnls"), std::string::npos);
  if (report_has_figures())
    for (const char* fig : {"fig-models.png", "fig-pi-weights.png"}) {
      EXPECT_TRUE(std::filesystem::exists(dir / "out" / fig)) << fig;
      EXPECT_NE(md.find(std::string("](") + fig + ")"), std::string::npos) << fig;
    }
}
