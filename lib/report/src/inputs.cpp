#include "cablelash/report/inputs.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <regex>
#include <fstream>
#include <string_view>

#include "cablelash/core/error.hpp"
#include "cablelash/core/provenance.hpp"
#include "cablelash/io/json_reader.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/io/csv_reader.hpp"
#include "cablelash/io/file_io.hpp"
#include "json_at.hpp"

namespace cablelash::report {

namespace fs = std::filesystem;

namespace {

using detail::num_at;
using detail::str_at;

/// A shell word: quoted when it holds anything but plain characters.
std::string shell_word(const std::string& s) {
  const bool plain = !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || std::string_view("-_./:=,+@%").find(c) != std::string_view::npos;
  });
  if (plain) return s;
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string flag(const std::string& name, const std::string& value) { return " " + name + " " + shell_word(value); }

std::string number_text(const nlohmann::json& v) {
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  if (v.is_number()) return format_number(v.get<double>());
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

bool has_column(const std::vector<std::string>& header, const std::string& name) {
  return std::find(header.begin(), header.end(), name) != header.end();
}

/// A file named in metadata: as written, else beside the metadata file.
std::string resolve_beside(const std::string& named, const std::string& beside) {
  std::error_code ec;
  if (fs::exists(named, ec)) return named;
  const fs::path alt = fs::path(beside).parent_path() / fs::path(named).filename();
  if (fs::exists(alt, ec)) return alt.string();
  return named;
}

}  // namespace

nlohmann::json read_json_input(const std::string& path) {
  return parse_json_strict(read_file(path), path);
}

ParamsInput read_params_input(const std::string& path) {
  ParamsInput in;
  in.path = path;
  in.doc = read_json_input(path);
  if (!in.doc.is_object()) throw DataError(path + ": not a parameter file (expected a JSON object)");
  in.model = model_from_json(in.doc, path, PiVariants::rate);
  if (in.pi()) {
    in.params.input_unit = in.model.input_unit;
    in.params.output_unit = in.model.output_unit;
  } else {
    in.params = params_from_json(in.doc, path);
  }
  return in;
}

LogInput read_log_input(const std::string& path, const ParamsInput* params) {
  LogInput log;
  log.path = path;
  log.time_col = "t";
  log.input_col = "motor";
  log.output_col = "output";
  if (params) {
    log.time_col = str_at(params->doc, {"inputs", "columns", "time"}, log.time_col);
    log.input_col = str_at(params->doc, {"inputs", "columns", "input"}, log.input_col);
    log.output_col = str_at(params->doc, {"inputs", "columns", "output"}, log.output_col);
  }
  const CsvTable table = read_csv(path, {ColumnSelector::parse(log.time_col), ColumnSelector::parse(log.input_col),
                                         ColumnSelector::parse(log.output_col)});
  require_rows(table, 3, "a log needs at least three samples");
  require_increasing(table, 0);
  log.t = table.columns[0];
  log.v = table.columns[1];
  log.u = table.columns[2];
  std::error_code ec;
  if (fs::exists(path + ".meta.json", ec)) log.meta = read_json_input(path + ".meta.json");
  return log;
}

MovingDetection moving_for(const LogInput& log, const ParamsInput* params) {
  MovingOptions options;
  if (params) {
    if (auto w = num_at(params->doc, {"moving_detection", "window_s"})) options.window_s = *w;
    if (str_at(params->doc, {"moving_detection", "threshold_source"}) != "auto")
      if (auto th = num_at(params->doc, {"moving_detection", "threshold"})) options.threshold = *th;
  }
  return detect_moving(log.t, log.u, options);
}

TraceInput read_trace_input(const std::string& path) {
  TraceInput tr;
  tr.path = path;
  const std::vector<std::string> header = read_csv_header(path);
  std::vector<ColumnSelector> cols;
  for (const char* c : {"t", "m", "c_r", "c_l", "covariance_trace"}) cols.push_back(ColumnSelector::by_name(c));
  const bool sd = has_column(header, "sd_m") && has_column(header, "sd_c_r") && has_column(header, "sd_c_l");
  if (sd)
    for (const char* c : {"sd_m", "sd_c_r", "sd_c_l"}) cols.push_back(ColumnSelector::by_name(c));
  const CsvTable table = read_csv(path, cols);
  require_rows(table, 2, "a trace needs at least two rows");
  require_increasing(table, 0);
  tr.t = table.columns[0];
  tr.m = table.columns[1];
  tr.c_r = table.columns[2];
  tr.c_l = table.columns[3];
  tr.covariance_trace = table.columns[4];
  if (sd) {
    tr.sd_m = table.columns[5];
    tr.sd_c_r = table.columns[6];
    tr.sd_c_l = table.columns[7];
  }
  if (has_column(header, "t_from") && has_column(header, "t_to")) {
    tr.method = "windowed";
    tr.t_from = read_csv(path, {ColumnSelector::by_name("t_from")}).columns[0];
  }
  return tr;
}

namespace {

/// The first field of a CSV line as csv_field writes it (quoted with doubled quotes, or plain).
std::string first_csv_field(std::string_view line) {
  if (line.empty() || line.front() != '"') return std::string(line.substr(0, line.find(',')));
  std::string out;
  for (std::size_t i = 1; i < line.size(); ++i) {
    if (line[i] == '"') {
      if (i + 1 < line.size() && line[i + 1] == '"') {
        out += '"';
        ++i;
        continue;
      }
      break;
    }
    out += line[i];
  }
  return out;
}

/// Text between `open` and the next `close` after it in `s`, or "".
std::string between(const std::string& s, const std::string& open, const std::string& close) {
  const std::size_t a = s.find(open);
  if (a == std::string::npos) return "";
  const std::size_t b = s.find(close, a + open.size());
  return b == std::string::npos ? "" : s.substr(a + open.size(), b - a - open.size());
}

}  // namespace

namespace {

/// The matrix as validate writes it, checked before a figure is drawn: every rms finite and
/// >= 0 (or not scored, NaN), every name and the unit at most kMaxCrossLabel characters (a
/// 100,000-character label failed an OpenCV assertion, exit 70), at most kMaxCrossLogs logs.
void check_cross(const CrossInput& c) {
  constexpr std::size_t kMaxCrossLabel = 256, kMaxCrossLogs = 1000;
  for (const auto* names : {&c.fitted_on, &c.scored_on})
    if (names->size() > kMaxCrossLogs)
      throw DataError(c.path + ": cross." + (names == &c.fitted_on ? "fitted_on" : "scored_on") + ": " +
                      std::to_string(names->size()) + " logs, at most " + std::to_string(kMaxCrossLogs) + " are drawn");
  auto label = [&](const std::string& field, const std::string& text) {
    if (text.size() > kMaxCrossLabel)
      throw DataError(c.path + ": " + field + ": " + std::to_string(text.size()) + " characters, at most " +
                      std::to_string(kMaxCrossLabel) + ": " + quote_for_message(text, 40));
  };
  for (std::size_t i = 0; i < c.fitted_on.size(); ++i) label("cross.fitted_on[" + std::to_string(i) + "]", c.fitted_on[i]);
  for (std::size_t j = 0; j < c.scored_on.size(); ++j) label("cross.scored_on[" + std::to_string(j) + "]", c.scored_on[j]);
  label("cross.unit", c.unit);
  for (std::size_t k = 0; k < c.rms.size(); ++k)
    if (!std::isnan(c.rms[k]) && !(c.rms[k] >= 0.0 && std::isfinite(c.rms[k])))
      throw DataError(c.path + ": cross.rms[" + std::to_string(k / std::max<std::size_t>(1, c.scored_on.size())) + "][" +
                      std::to_string(k % std::max<std::size_t>(1, c.scored_on.size())) +
                      "]: must be a finite number >= 0, got " + message_number(c.rms[k]));
}

}  // namespace

CrossInput read_cross_input(const std::string& path) {
  CrossInput c;
  c.path = path;
  if (path.size() > 5 && path.compare(path.size() - 5, 5, ".json") == 0) {
    const nlohmann::json doc = read_json_input(path);
    const nlohmann::json* m = detail::node_at(doc, {"cross"});
    if (m == nullptr || !m->is_object())
      throw DataError(path + ": \"cross\" missing: not the JSON of `cablelash validate --cross`");
    try {
      c.fitted_on = m->at("fitted_on").get<std::vector<std::string>>();
      c.scored_on = m->at("scored_on").get<std::vector<std::string>>();
      for (const auto& row : m->at("rms")) {
        if (!row.is_array() || row.size() != c.scored_on.size())
          throw DataError(path + ": cross.rms: each row needs " + std::to_string(c.scored_on.size()) + " values");
        for (const auto& v : row) {
          // null: not scored; anything else is an rms, a number >= 0 (a hand-edited -1 or
          // "x" was drawn as if validate had written it).
          if (!v.is_null() && !v.is_number())
            throw DataError(path + ": cross.rms[" + std::to_string(c.rms.size() / c.scored_on.size()) + "][" +
                            std::to_string(c.rms.size() % c.scored_on.size()) + "]: must be a number >= 0 or null, got " +
                            quote_for_message(v.dump(), 40));
          c.rms.push_back(v.is_number() ? v.get<double>() : std::nan(""));
        }
      }
    } catch (const nlohmann::json::exception& e) {
      throw DataError(path + ": cross: " + e.what());
    }
    if (c.rms.size() != c.fitted_on.size() * c.scored_on.size())
      throw DataError(path + ": cross.rms: " + std::to_string(c.rms.size() / std::max<std::size_t>(1, c.scored_on.size())) +
                      " rows for " + std::to_string(c.fitted_on.size()) + " fitted_on names");
    c.unit = str_at(*m, {"unit"}, c.unit);
    check_cross(c);
    if (const nlohmann::json* fits = detail::node_at(*m, {"fits"}); fits && fits->is_array() && !fits->empty())
      c.method = str_at(fits->front(), {"method"});
    return c;
  }
  const std::vector<std::string> header = read_csv_header(path);
  if (header.size() < 2 || header.front() != "fitted_on")
    throw DataError(path + ": the header must be fitted_on,LOG,...: not the --table of `cablelash validate --cross`");
  c.scored_on.assign(header.begin() + 1, header.end());
  std::vector<ColumnSelector> cols;
  for (std::size_t j = 2; j <= header.size(); ++j) cols.push_back(ColumnSelector::by_index(j));
  const CsvTable table = read_csv(path, cols);
  require_rows(table, 1, "a cross matrix needs at least one row");
  for (std::size_t i = 0; i < table.rows(); ++i)
    for (std::size_t j = 0; j < cols.size(); ++j) c.rms.push_back(table.columns[j][i]);
  // The row names: the first field of each row (the numeric reader skips text columns).
  const std::string text = read_file(path);
  bool header_seen = false;
  std::size_t begin = 0;
  while (begin < text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(begin, end - begin);
    begin = end + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (line.front() == '#') {
      if (c.method.empty()) {
        if (const std::string u = between(line, "rms [", "]"); !u.empty()) c.unit = u;
        c.method = between(line, "of the ", " fit");
      }
      continue;
    }
    if (!header_seen) {
      header_seen = true;
      continue;
    }
    c.fitted_on.push_back(first_csv_field(line));
  }
  if (c.fitted_on.size() != table.rows())
    throw DataError(path + ": " + std::to_string(c.fitted_on.size()) + " row names for " +
                    std::to_string(table.rows()) + " rows of numbers");
  check_cross(c);
  return c;
}

EvaluationInput read_evaluation_input(const std::string& path) {
  EvaluationInput run;
  std::string csv = path;
  std::error_code ec;
  if (path.size() > 5 && path.compare(path.size() - 5, 5, ".json") == 0) {
    // evaluate's metrics JSON: it names its series.
    run.meta = read_json_input(path);
    run.metrics_path = path;
    const std::string series = str_at(*run.meta, {"series"});
    if (series.empty()) throw DataError(path + ": \"series\" missing: not a metrics file of `cablelash evaluate`");
    csv = resolve_beside(series, path);
  } else if (fs::exists(path + ".metrics.json", ec)) {
    run.metrics_path = path + ".metrics.json";
    run.meta = read_json_input(run.metrics_path);
  } else if (fs::exists(path + ".meta.json", ec)) {
    run.metrics_path = path + ".meta.json";
    run.meta = read_json_input(run.metrics_path);
  }
  run.path = csv;
  const std::vector<std::string> header = read_csv_header(csv);
  if (has_column(header, "u_d") && has_column(header, "error")) {
    // evaluate's series
    const CsvTable table = read_csv(csv, {ColumnSelector::by_name("t"), ColumnSelector::by_name("u_d"),
                                          ColumnSelector::by_name("v"), ColumnSelector::by_name("theta_m"),
                                          ColumnSelector::by_name("u"), ColumnSelector::by_name("error")});
    require_rows(table, 2, "a run needs at least two samples");
    require_increasing(table, 0);
    run.t = table.columns[0];
    run.u_d = table.columns[1];
    run.v = table.columns[2];
    run.motor = table.columns[3];
    run.u = table.columns[4];
    run.error = table.columns[5];
    if (run.meta) {
      run.label = str_at(*run.meta, {"inverse", "kind"});
      run.zeta = num_at(*run.meta, {"inverse", "zeta"});
      run.omega = num_at(*run.meta, {"inverse", "omega_rad_s"});
      if (auto z = num_at(*run.meta, {"inverse", "zeta"}))
        run.settings = "ζ " + message_number(*z) + ", ω " + message_number(num_at(*run.meta, {"inverse", "omega_rad_s"}).value_or(0)) + " rad/s";
      if (auto k = num_at(*run.meta, {"inverse", "k_s_per_deg"})) run.settings = "k " + message_number(*k) + " s/deg";
      if (run.meta->contains("metrics") && (*run.meta)["metrics"].is_object()) run.metrics = (*run.meta)["metrics"];
    }
  } else if (has_column(header, "command") && has_column(header, "motor") && has_column(header, "output")) {
    // simulate's tracking log: u_d is in the compensate CSV its meta names.
    if (!run.meta || str_at(*run.meta, {"command", "kind"}) != "file")
      throw DataError(csv + ": a simulate log without its .meta.json naming the command file: the desired output "
                            "u_d is unknown (give evaluate's output instead)");
    const std::string cmd_path = resolve_beside(str_at(*run.meta, {"command", "path"}), run.metrics_path);
    const CsvTable log = read_csv(csv, {ColumnSelector::by_name("t"), ColumnSelector::by_name("command"),
                                        ColumnSelector::by_name("motor"), ColumnSelector::by_name("output")});
    const CsvTable cmd = read_csv(cmd_path, {ColumnSelector::by_name("t"), ColumnSelector::by_name("u_d")});
    if (cmd.rows() != log.rows())
      throw DataError(csv + ": " + std::to_string(log.rows()) + " samples but its command file " + cmd_path + " has " +
                      std::to_string(cmd.rows()));
    run.t = log.columns[0];
    run.v = log.columns[1];
    run.motor = log.columns[2];
    run.u = log.columns[3];
    run.u_d = cmd.columns[1];
    run.error.resize(run.u.size());
    for (std::size_t i = 0; i < run.u.size(); ++i) run.error[i] = run.u_d[i] - run.u[i];
    // compensate writes "# inverse smooth, zeta 1, omega 50 rad/s".
    const std::string text = read_file(cmd_path);
    const auto at = text.find("# inverse ");
    if (at != std::string::npos) {
      const auto end = text.find('\n', at);
      std::string line = text.substr(at + 10, end - at - 10);
      const auto comma = line.find(',');
      run.label = line.substr(0, comma);
      if (comma != std::string::npos) run.settings = line.substr(comma + 2);
      // "zeta 1, omega 50 rad/s"
      const auto z = run.settings.find("zeta "), w = run.settings.find("omega ");
      try {
        if (z != std::string::npos) run.zeta = std::stod(run.settings.substr(z + 5));
        if (w != std::string::npos) run.omega = std::stod(run.settings.substr(w + 6));
      } catch (const std::exception&) {
        run.zeta.reset();
        run.omega.reset();
      }
    }
  } else {
    throw DataError(csv + ": neither `cablelash evaluate` output (t, u_d, v, theta_m, u, error) nor a simulate log "
                          "(t, command, motor, output); columns are: " + [&] {
                            std::string s;
                            for (const auto& h : header) s += (s.empty() ? "" : ", ") + h;
                            return s;
                          }());
  }
  if (run.label.empty()) run.label = fs::path(csv).stem().string();
  return run;
}

namespace {

/// A PI inverse's estimates (evaluate's format_pi_estimates_csv): t, w_1..w_K, g, d, their
/// _2sigma, the rls_ columns, accepted; the thresholds and units in the comment lines.
/// The estimates' `accepted` column (column `col` of `table`) as 0/1 flags; any other value
/// is refused where it stands.
std::vector<std::uint8_t> accepted_flags(const CsvTable& table, std::size_t col) {
  std::vector<std::uint8_t> flags;
  flags.reserve(table.rows());
  for (std::size_t i = 0; i < table.rows(); ++i) {
    const double a = table.columns[col][i];
    if (a != 0.0 && a != 1.0)
      throw DataError(table.where(i, col) + ": accepted is " + message_number(a) + ", expected 0 or 1");
    flags.push_back(a == 1.0 ? 1 : 0);
  }
  return flags;
}

EstimatesInput read_pi_estimates(const std::string& path, const std::vector<std::string>& header) {
  EstimatesInput e;
  e.path = path;
  std::size_t k = 0;
  while (has_column(header, "w_" + std::to_string(k + 1))) ++k;
  // The comment lines before the header: "# thresholds r_1..r_K [UNIT] (kept): r_1 ... r_K"
  // and "# units: ..., d [UNIT] ...".
  std::ifstream in(path);
  std::string line;
  bool have_thresholds = false;
  std::size_t line_no = 0;
  while (std::getline(in, line) && line.rfind("#", 0) == 0) {
    ++line_no;
    static const std::regex thresholds_line(R"(^# thresholds r_1\.\.r_[0-9]+ \[([^\]]*)\] \(kept\):(.*)$)");
    static const std::regex d_unit(R"(, d \[([^\]]*)\])");
    std::smatch m;
    if (std::regex_match(line, m, thresholds_line)) {
      e.input_unit = m[1].str();
      std::istringstream values(m[2].str());
      std::string word;
      while (values >> word) {
        double x = 0.0;
        const auto r = std::from_chars(word.data(), word.data() + word.size(), x);
        if (r.ec != std::errc() || r.ptr != word.data() + word.size() || !std::isfinite(x))
          throw DataError(path + ":" + std::to_string(line_no) + ": threshold '" + word + "' is not a number");
        e.thresholds.push_back(x);
      }
      have_thresholds = true;
    } else if (line.rfind("# units:", 0) == 0 && std::regex_search(line, m, d_unit)) {
      e.output_unit = m[1].str();
    }
  }
  if (!have_thresholds)
    throw DataError(path + ": a PI's estimates (w_1..w_" + std::to_string(k) +
                    ") without their \"# thresholds r_1..r_K [unit] (kept): ...\" line");
  if (e.thresholds.size() != k)
    throw DataError(path + ": " + std::to_string(e.thresholds.size()) + " thresholds for " + std::to_string(k) +
                    " weights w_1..w_" + std::to_string(k));
  std::vector<std::string> names;
  for (std::size_t i = 0; i < k; ++i) names.push_back("w_" + std::to_string(i + 1));
  names.push_back("g");
  names.push_back("d");
  bool sd = true;
  for (const std::string& n : names) sd = sd && has_column(header, n + "_2sigma");
  std::vector<ColumnSelector> cols = {ColumnSelector::by_name("t")};
  for (const std::string& n : names) cols.push_back(ColumnSelector::by_name(n));
  if (sd)
    for (const std::string& n : names) cols.push_back(ColumnSelector::by_name(n + "_2sigma"));
  const bool flags = has_column(header, "accepted");
  if (flags) cols.push_back(ColumnSelector::by_name("accepted"));
  const CsvTable table = read_csv(path, cols);
  require_rows(table, 2, "estimates need at least two rows");
  require_increasing(table, 0);
  e.t = table.columns[0];
  for (std::size_t i = 0; i < k; ++i) e.w.push_back(table.columns[1 + i]);
  e.g = table.columns[1 + k];
  e.d = table.columns[2 + k];
  if (sd) {
    const std::size_t base = 3 + k;
    for (std::size_t i = 0; i < k; ++i) e.w_2sigma.push_back(table.columns[base + i]);
    e.g_2sigma = table.columns[base + k];
    e.d_2sigma = table.columns[base + k + 1];
  }
  if (flags) e.accepted = accepted_flags(table, table.columns.size() - 1);
  return e;
}

}  // namespace

EstimatesInput read_estimates_input(const std::string& path) {
  EstimatesInput e;
  e.path = path;
  const std::vector<std::string> header = read_csv_header(path);
  if (!has_column(header, "m") && has_column(header, "t") && has_column(header, "w_1") && has_column(header, "g") &&
      has_column(header, "d"))
    return read_pi_estimates(path, header);
  for (const char* c : {"t", "m", "c_r", "c_l"})
    if (!has_column(header, c))
      throw DataError(path + ": no column \"" + c + "\" (a backlash's m, c_r, c_l) nor w_1..w_K, g, d (a PI's): not "
                      "the estimates of `cablelash evaluate --adaptive rls`");
  std::vector<ColumnSelector> cols;
  for (const char* c : {"t", "m", "c_r", "c_l"}) cols.push_back(ColumnSelector::by_name(c));
  const bool sd = has_column(header, "m_2sigma") && has_column(header, "c_r_2sigma") && has_column(header, "c_l_2sigma");
  if (sd)
    for (const char* c : {"m_2sigma", "c_r_2sigma", "c_l_2sigma"}) cols.push_back(ColumnSelector::by_name(c));
  const bool flags = has_column(header, "accepted");
  if (flags) cols.push_back(ColumnSelector::by_name("accepted"));
  const CsvTable table = read_csv(path, cols);
  require_rows(table, 2, "estimates need at least two rows");
  require_increasing(table, 0);
  e.t = table.columns[0];
  e.m = table.columns[1];
  e.c_r = table.columns[2];
  e.c_l = table.columns[3];
  if (sd) {
    e.m_2sigma = table.columns[4];
    e.c_r_2sigma = table.columns[5];
    e.c_l_2sigma = table.columns[6];
  }
  if (flags) e.accepted = accepted_flags(table, table.columns.size() - 1);
  return e;
}

std::string estimates_path_of(const EvaluationInput& run) {
  std::error_code ec;
  if (run.meta) {
    const std::string named = str_at(*run.meta, {"estimates"});
    if (named == "-") return "";  // written to stdout: nothing to read back
    if (!named.empty()) {
      const std::string p = resolve_beside(named, run.metrics_path.empty() ? run.path : run.metrics_path);
      if (fs::exists(p, ec)) return p;
      throw InputError(run.metrics_path + ": names estimates " + named + ", which do not exist (beside it either)");
    }
  }
  if (fs::exists(run.path + ".estimates.csv", ec)) return run.path + ".estimates.csv";
  return "";
}

std::string adaptive_mode_of(const EvaluationInput& run) {
  return run.meta ? str_at(*run.meta, {"adaptive", "mode"}) : std::string();
}

bool is_papers_smooth(const EvaluationInput& run) {
  return run.label == "smooth" && run.zeta && run.omega && *run.zeta == 1.0 && *run.omega == 50.0;
}

RunMetrics metrics_of(const EvaluationInput& run, double settle_s) {
  RunMetrics m;
  double sum = 0.0;
  for (std::size_t i = 0; i < run.t.size(); ++i) {
    if (run.t[i] < settle_s) continue;
    m.max_error = std::max(m.max_error, std::fabs(run.error[i]));
    sum += run.error[i] * run.error[i];
    m.max_tracking = std::max(m.max_tracking, std::fabs(run.v[i] - run.motor[i]));
    ++m.samples;
  }
  if (m.samples > 0) m.rms_error = std::sqrt(sum / static_cast<double>(m.samples));
  return m;
}

std::string identify_command(const nlohmann::json& d, const std::string& output) {
  const std::string file = str_at(d, {"inputs", "file"});
  if (file.empty()) return "";
  std::string c = "cablelash identify " + shell_word(file);
  const std::string tcol = str_at(d, {"inputs", "columns", "time"});
  if (!tcol.empty() && tcol != "t") c += flag("--time-col", tcol);
  c += flag("--input-col", str_at(d, {"inputs", "columns", "input"}));
  c += flag("--output-col", str_at(d, {"inputs", "columns", "output"}));
  const std::string iu = str_at(d, {"inputs", "units", "input"}, "deg"), ou = str_at(d, {"inputs", "units", "output"}, "deg");
  if (iu != "deg") c += flag("--input-units", iu);
  if (ou != "deg") c += flag("--output-units", ou);
  const std::string method = str_at(d, {"method"}, "batch");
  if (method != "batch" && method != "nnls") c += flag("--method", method);  // nnls: the PI's, not a flag
  // --model pi / auto: the held-out part the choice was made on, when not auto's default.
  const std::string model = str_at(d, {"options", "model"});
  if (const auto holdout = num_at(d, {"model_selection", "holdout"}); holdout && !(model.rfind("auto", 0) == 0 && *holdout == 0.3))
    c += flag("--holdout", message_number(*holdout));
  if (d.contains("options") && d["options"].is_object())
    for (const auto& [key, value] : d["options"].items()) {
      // Options at their defaults are left out; the ones recorded as set are spelled as flags.
      if (value.is_number() && value.get<double>() == 0.0) continue;
      if (key == "operators") continue;  // in --model pi:n=K
      if (key == "thresholds") {         // "given" (the file's thresholds) or the even default
        if (value == "given" && d.contains("thresholds") && d["thresholds"].is_array()) {
          std::string list;
          for (const auto& r : d["thresholds"]) list += (list.empty() ? "" : ",") + number_text(r);
          c += flag("--thresholds", list);
        }
        continue;
      }
      if (key == "loss" && value == "none") continue;
      if (key == "threshold_factor" && value.is_number() && value.get<double>() == 1.5) continue;
      if (key == "relative_threshold" && value.is_number() && value.get<double>() == 0.05) continue;
      std::string name = "--" + key;
      std::replace(name.begin(), name.end(), '_', '-');
      if (value.is_boolean()) {
        if (value.get<bool>()) c += " " + name;
        continue;
      }
      c += flag(name, number_text(value));
    }
  if (!output.empty()) c += flag("-o", output);
  return c;
}

std::string recorded_command(const nlohmann::json& doc) {
  if (!doc.is_object() || !doc.contains("provenance") || !doc["provenance"].is_object()) return "";
  const nlohmann::json& p = doc["provenance"];
  if (!p.contains("argv") || !p["argv"].is_array() || p["argv"].empty()) return "";
  Invocation inv;
  for (const auto& w : p["argv"]) {
    if (!w.is_string()) return "";
    inv.argv.push_back(w.get<std::string>());
  }
  inv.cwd = p.value("cwd", std::string());
  return shell_command(inv);
}

std::string simulate_command(const nlohmann::json& meta) {
  const std::string name = str_at(meta, {"scenario", "name"});
  if (name.empty()) return "";
  std::string c = "cablelash simulate --scenario " + shell_word(name);
  if (auto d = num_at(meta, {"duration_s"})) c += flag("--duration", format_number(*d));
  if (auto r = num_at(meta, {"log", "rate_hz"})) c += flag("--rate", format_number(*r));
  if (str_at(meta, {"command", "kind"}) == "file") {
    c += flag("--command", str_at(meta, {"command", "path"}));
    const std::string col = str_at(meta, {"command", "command_column"});
    if (!col.empty()) c += flag("--command-col", col);
  } else if (const std::string tr = str_at(meta, {"command", "trajectory"}); !tr.empty()) {
    c += flag("--trajectory", tr);
  }
  if (meta.contains("overrides") && meta["overrides"].is_array())
    for (const auto& o : meta["overrides"])
      if (o.is_string()) c += flag("--set", o.get<std::string>());
  if (meta.contains("log") && meta["log"].value("truth", false)) c += " --truth";
  const std::string out = str_at(meta, {"log", "path"});
  if (!out.empty()) c += flag("-o", out);
  return c;
}

std::string evaluate_command(const nlohmann::json& meta) {
  if (str_at(meta, {"tool"}) != "cablelash evaluate") return "";
  std::string c = "cablelash evaluate";
  const std::string params = str_at(meta, {"params_file"});
  if (!params.empty()) c += flag("--params", params);
  const std::string scenario = str_at(meta, {"scenario", "name"});
  if (!scenario.empty()) c += flag("--scenario", scenario);
  if (const std::string tr = str_at(meta, {"desired", "trajectory"}); !tr.empty()) {
    c += flag("--trajectory", tr);
    if (auto d = num_at(meta, {"desired", "duration_s"})) c += flag("--duration", format_number(*d));
    if (auto r = num_at(meta, {"desired", "rate_hz"})) c += flag("--rate", format_number(*r));
  } else if (const std::string f = str_at(meta, {"desired", "file"}); !f.empty()) {
    c += flag("--desired", f);
  }
  const std::string kind = str_at(meta, {"inverse", "kind"});
  if (!kind.empty()) c += flag("--inverse", kind);
  if (auto k = num_at(meta, {"inverse", "k_s_per_deg"})) c += flag("--k", format_number(*k));
  if (auto z = num_at(meta, {"inverse", "zeta"})) c += flag("--zeta", format_number(*z));
  if (auto w = num_at(meta, {"inverse", "omega_rad_s"})) c += flag("--omega", format_number(*w));
  const std::string plant = str_at(meta, {"plant"});
  if (!plant.empty()) c += flag("--plant", plant);
  const std::string series = str_at(meta, {"series"});
  if (!series.empty()) c += flag("-o", series);
  return c;
}

}  // namespace cablelash::report
