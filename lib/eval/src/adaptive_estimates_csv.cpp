// The adaptive loop's estimates as CSV columns and text (adaptive.hpp).
#include "cablelash/eval/adaptive.hpp"

#include <cmath>
#include <string>
#include <vector>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/io/csv_writer.hpp"

namespace cablelash {

namespace {

std::vector<CsvColumn> pi_estimate_columns(const std::vector<EstimateRow>& rows, const std::vector<double>& thresholds) {
  const std::size_t k = thresholds.size(), n = k + 2;
  std::vector<std::string> names;
  for (std::size_t i = 0; i < k; ++i) names.push_back("w_" + std::to_string(i + 1));
  names.push_back("g");
  names.push_back("d");
  std::vector<CsvColumn> c = {{"t", {}}};
  for (const auto& nm : names) c.push_back({nm, {}});
  for (const auto& nm : names) c.push_back({nm + "_2sigma", {}});
  for (const auto& nm : names) c.push_back({"rls_" + nm, {}});
  c.push_back({"covariance_trace", {}});
  c.push_back({"accepted", {}});
  for (auto& col : c) col.values.reserve(rows.size());
  auto finite = [](double x) { return std::isfinite(x) ? x : 0.0; };
  for (const EstimateRow& r : rows) {
    if (r.pi_used.size() != n || r.pi_rls.size() != n || r.pi_2sigma.size() != n)
      throw DataError("estimates: the rows' PI parameter counts differ");
    std::size_t col = 0;
    c[col++].values.push_back(r.t);
    for (double x : r.pi_used) c[col++].values.push_back(x);
    for (double x : r.pi_2sigma) c[col++].values.push_back(finite(x));
    for (double x : r.pi_rls) c[col++].values.push_back(finite(x));
    c[col++].values.push_back(finite(r.covariance_trace));
    c[col++].values.push_back(r.event == "accepted" ? 1.0 : 0.0);
  }
  return c;
}

std::string format_pi_estimates_csv(const std::vector<EstimateRow>& rows, const std::vector<std::string>& comments,
                                    const std::vector<double>& thresholds) {
  const std::size_t k = thresholds.size();
  const std::vector<CsvColumn> c = pi_estimate_columns(rows, thresholds);
  std::vector<std::string> lines = comments;
  std::string r = "thresholds r_1..r_" + std::to_string(k) + " [deg] (kept):";
  for (double x : thresholds) r += " " + format_number(x);
  lines.push_back(r);
  lines.push_back("units: t [s], w_i and g [deg/deg], d [deg] (the inverse PI's parameters after the tick, weights "
                  "and g projected to >= 0), *_2sigma: two standard deviations of the RLS estimate (sigma^2 P, "
                  "fading residual variance), rls_*: the RLS estimate offered (before the projection), accepted: 1 if "
                  "it became the inverse's");
  return format_csv(c, lines);
}

}  // namespace

std::vector<CsvColumn> estimate_columns(const std::vector<EstimateRow>& rows, const std::vector<double>& pi_thresholds) {
  if (!pi_thresholds.empty()) return pi_estimate_columns(rows, pi_thresholds);
  if (!rows.empty() && !rows.front().pi_used.empty())
    throw UsageError("estimates: the rows are a PI's: give its thresholds");
  std::vector<CsvColumn> c = {{"t", {}}, {"m", {}}, {"c_r", {}}, {"c_l", {}}, {"m_2sigma", {}}, {"c_r_2sigma", {}},
                              {"c_l_2sigma", {}}, {"rls_m", {}}, {"rls_c_r", {}}, {"rls_c_l", {}},
                              {"covariance_trace", {}}, {"accepted", {}}};
  for (auto& col : c) col.values.reserve(rows.size());
  // ±2σ unknown (no residuals yet) and an RLS estimate with m = 0 are written as 0, the
  // `accepted` column saying whether the row's estimate was used.
  auto finite = [](double x) { return std::isfinite(x) ? x : 0.0; };
  for (const EstimateRow& r : rows) {
    const double values[] = {r.t, r.used.m, r.used.c_r, r.used.c_l, finite(r.m_2sigma), finite(r.c_r_2sigma),
                             finite(r.c_l_2sigma), finite(r.rls.m), finite(r.rls.c_r), finite(r.rls.c_l),
                             finite(r.covariance_trace), r.event == "accepted" ? 1.0 : 0.0};
    for (std::size_t i = 0; i < c.size(); ++i) c[i].values.push_back(values[i]);
  }
  return c;
}

std::string format_estimates_csv(const std::vector<EstimateRow>& rows, const std::vector<std::string>& comments,
                                 const std::vector<double>& pi_thresholds) {
  if (!pi_thresholds.empty()) return format_pi_estimates_csv(rows, comments, pi_thresholds);
  const std::vector<CsvColumn> c = estimate_columns(rows);
  std::vector<std::string> lines = comments;
  lines.push_back("units: t [s], m [deg/deg], c_r [deg], c_l [deg] (the inverse's estimate after the tick), *_2sigma: "
                  "two standard deviations of the RLS estimate (sigma^2 P, fading residual variance), rls_*: the RLS "
                  "estimate offered, accepted: 1 if it became the inverse's estimate");
  return format_csv(c, lines);
}

}  // namespace cablelash