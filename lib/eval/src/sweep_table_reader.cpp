// Reading a sweep table or journal back, one row at a time (read_sweep_file, sweep.hpp).
#include "cablelash/eval/sweep.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "sweep_parts.hpp"

namespace cablelash {

using namespace sweep_detail;

SweepFile read_sweep_file(const std::string& path, bool allow_torn_tail) {
  std::vector<SweepRow> rows;
  SweepFile f = read_sweep_file(path, allow_torn_tail, [&rows](SweepRow&& r) { rows.push_back(std::move(r)); });
  f.rows = std::move(rows);
  return f;
}
namespace sweep_detail {

bool SweepTableReader::step(SweepRow& row, bool head_only) {
  const std::string& path = path_;
  const bool allow_torn_tail = allow_torn_tail_;
  SweepFile& f = f_;
  auto bad = [&](const std::string& what) { return DataError(path + ":" + std::to_string(line_no) + ": " + what); };
  bool whole = true;
  while (reader_->next(text_line, whole)) {
    ++line_no;
    if (!whole) {
      if (!allow_torn_tail) throw bad("the last line is incomplete (no line end): a sweep that was killed? (--resume)");
      f.torn_tail = true;
      break;
    }
    std::string_view line(text_line);
    const std::size_t nl = pos + text_line.size();
    if (line.ends_with('\r')) line.remove_suffix(1);  // a table that went through a CRLF editor or transfer
    pos = nl + 1;
    f.complete_bytes = pos;  // everything up to here is whole lines
    if (line.starts_with("#")) {
      if (have_header) throw bad("a comment line after the header row");
      if (line.starts_with("# settings: ")) {
        try {
          f.settings = nlohmann::json::parse(line.substr(12));
        } catch (const std::exception& e) {
          throw bad(std::string("settings: not valid JSON: ") + e.what());
        }
      } else if (line.starts_with("# settings_hash: ")) {
        f.hash = std::string(line.substr(17));
        have_hash = true;
      } else if (line.starts_with("# runs: ")) {
        if (!parse_int(line.substr(8), f.runs)) throw bad("runs: not a count");
        have_runs = true;
      } else if (line.starts_with("# provenance: ")) {
        try {
          f.provenance = nlohmann::json::parse(line.substr(14));
        } catch (const std::exception& e) {
          throw bad(std::string("provenance: not valid JSON: ") + e.what());
        }
      } else if (line.starts_with("# shard: ")) {
        f.shard = Shard::parse(std::string(line.substr(9)));
      }
      continue;
    }
    if (!have_header) {
      if (f.settings.is_null() || !have_hash || !have_runs)
        throw bad("not a cablelash sweep table (no '# settings:', '# settings_hash:' or '# runs:' line)");
      if (settings_hash(f.settings) != f.hash)
        throw bad("the settings do not match their hash " + f.hash + " (edited?)");
      try {
        f.layout = TableLayout::of(f.settings);
      } catch (const DataError& e) {
        throw bad(e.what());
      }
      if (std::string(line) + "\n" != header_row(f.layout)) throw bad("unexpected header row (columns)");
      names = columns(f.layout);
      have_header = true;
      f.header = true;
      if (head_only) return true;
      continue;
    }
    if (!split_fields(line, fields) || fields.size() != names.size())
      throw bad("expected " + std::to_string(names.size()) + " fields, got a malformed row");
    row = SweepRow{};
    SweepPoint& p = row.point;
    auto number = [&](std::size_t i, double& x) {
      if (fields[i].empty()) return false;
      if (!parse_double(fields[i], x)) throw bad("'" + fields[i] + "' is not a number (column \"" + names[i] + "\")");
      return true;
    };
    auto count = [&](std::size_t i, auto& x) {
      if (fields[i].empty()) return false;
      if (!parse_int(fields[i], x)) throw bad("'" + fields[i] + "' is not a count (column \"" + names[i] + "\")");
      return true;
    };
    if (!count(0, p.run) || p.run >= f.runs) throw bad("run: missing or not below the run count");
    try {
      p.kind = parse_inverse_kind(fields[1]);
    } catch (const std::exception&) {
      throw bad("inverse: unknown \"" + fields[1] + "\"");
    }
    number(2, p.k);
    number(3, p.zeta);
    number(4, p.omega);
    count(5, p.zeta_index);
    count(6, p.omega_index);
    std::size_t c = 7;  // the next column
    if (f.layout.adaptive) {
      const bool has_lambda = number(c, p.forgetting);
      if (count(c + 1, p.forgetting_index) != has_lambda) throw bad("lambda and lambda_index: one without the other");
      c += 2;
    }
    if (f.layout.plants) {
      if (!count(c, p.plant_index) || p.plant_index >= static_cast<long>(f.settings.at("plants").size()))
        throw bad("plant: missing or not an index into the settings' plants");
      ++c;
    }
    row.status = fields[c++];
    if (row.status.empty()) throw bad("status: empty");
    if (row.ok()) {
      EvaluationMetrics& m = row.metrics;
      double* metric[] = {&m.max_error_deg, &m.rms_error_deg, &m.max_tracking_deg, &m.peak_rate_deg_s,
                          &m.peak_torque_Nm, &m.saturation_fraction};
      for (std::size_t i = 0; i < 6; ++i, ++c)
        if (!number(c, *metric[i])) throw bad("column \"" + names[c] + "\" is empty in an ok row");
      count(c++, m.window_samples);
      if (f.layout.adaptive) {
        AdaptiveStats a;
        std::size_t* counts[] = {&a.rls_updates, &a.offered, &a.accepted, &a.held_warmup, &a.held_covariance,
                                 &a.held_invalid, &a.held_change, &a.covariance_resets};
        std::size_t given = 0;
        for (std::size_t i = 0; i < kAdaptiveCounts; ++i) given += count(c++, *counts[i]) ? 1 : 0;
        if (f.layout.pi_terms > 0) {
          PiParams pi;
          pi.thresholds = f.layout.pi_thresholds;
          pi.weights.resize(f.layout.pi_terms);
          for (double& w : pi.weights) given += number(c++, w) ? 1 : 0;
          given += number(c++, pi.linear_gain) ? 1 : 0;
          given += number(c++, pi.offset) ? 1 : 0;
          a.final_pi = std::move(pi);
        } else {
          double* estimate[] = {&a.final_estimate.m, &a.final_estimate.c_r, &a.final_estimate.c_l};
          for (double* x : estimate) given += number(c++, *x) ? 1 : 0;
        }
        if (given != 0 && given != adaptive_column_count(f.layout))
          throw bad("the RLS columns (rls_updates .. " + names[c - 1] + ") are partly empty");
        if (given != 0) row.adaptive = a;
      }
      if (f.layout.plant == PlantKind::cable) {
        CvodeStats s;
        long* stat[] = {&s.steps, &s.rhs_evals, &s.jac_evals, &s.lin_setups, &s.error_test_failures,
                        &s.nonlinear_iterations, &s.nonlinear_conv_failures};
        for (std::size_t i = 0; i < 7; ++i) count(c++, *stat[i]);
        m.solver = s;
      }
    }
    row.message = fields.back();
    return true;
  }
  ended_ = true;
  f.header = have_header;
  if (!have_header) {
    if (allow_torn_tail && !f.settings.is_null()) return false;  // killed while writing the head
    throw DataError(path + ": not a cablelash sweep table (no header row)");
  }
  return false;
}
}  // namespace sweep_detail

SweepFile read_sweep_file(const std::string& path, bool allow_torn_tail, const std::function<void(SweepRow&&)>& each) {
  SweepTableReader reader(path, allow_torn_tail);
  SweepRow row;
  while (reader.next(row)) each(std::move(row));
  return std::move(reader.file());
}

}  // namespace cablelash
