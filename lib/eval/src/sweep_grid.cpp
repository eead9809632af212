// The sweep's grid: spacing, axes, shards, the lambda axis, the runs in order (sweep.hpp).
#include "cablelash/eval/sweep.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "sweep_parts.hpp"

namespace cablelash {

using namespace sweep_detail;

// ---------------------------------------------------------------- grid, shards, settings

Spacing parse_spacing(const std::string& name) {
  if (name == "lin") return Spacing::lin;
  if (name == "log") return Spacing::log;
  throw UsageError("spacing: expected lin or log, got \"" + name + "\"");
}

std::string to_string(Spacing spacing) { return spacing == Spacing::lin ? "lin" : "log"; }

namespace sweep_detail {

bool parse_double(std::string_view text, double& x) {
  const char* b = text.data();
  const char* e = b + text.size();
  if (b != e && *b == '+') ++b;
  const auto r = std::from_chars(b, e, x);
  return b != e && r.ec == std::errc() && r.ptr == e && std::isfinite(x);
}

std::vector<std::string_view> split(std::string_view text, char sep) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t p = text.find(sep, start);
    parts.push_back(text.substr(start, p == std::string_view::npos ? std::string_view::npos : p - start));
    if (p == std::string_view::npos) break;
    start = p + 1;
  }
  return parts;
}

}  // namespace sweep_detail

GridAxis GridAxis::parse(const std::string& text, const std::string& name) {
  const auto parts = split(text, ':');
  GridAxis a;
  if (parts.size() != 3 || !parse_double(parts[0], a.lo) || !parse_double(parts[1], a.hi) || !parse_int(parts[2], a.n))
    throw UsageError(name + ": expected LO:HI:N (two numbers and a count), got \"" + text + "\"");
  return a;
}

void GridAxis::validate(const std::string& name, Spacing spacing) const {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo > 0.0))
    throw UsageError(name + ": LO must be a finite number > 0, got " + message_number(lo));
  if (!(hi >= lo)) throw UsageError(name + ": HI must be >= LO, got " + message_number(hi) + " < " + message_number(lo));
  if (n < 1 || n > 100000) throw UsageError(name + ": N must be in [1, 100000], got " + std::to_string(n));
  if (n == 1 && hi != lo) throw UsageError(name + ": N = 1 needs LO = HI");
  (void)spacing;  // both spacings need lo > 0 here: ζ and ω are positive
}

std::vector<double> GridAxis::values(Spacing spacing) const {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double f = n == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(n - 1);
    v[i] = spacing == Spacing::lin ? lo + (hi - lo) * f : lo * std::exp(std::log(hi / lo) * f);
  }
  v.back() = hi;
  v.front() = lo;
  return v;
}

Shard Shard::parse(const std::string& text) {
  const auto parts = split(text, '/');
  Shard s;
  if (parts.size() != 2 || !parse_int(parts[0], s.index) || !parse_int(parts[1], s.count) || s.count < 1 ||
      s.index >= s.count)
    throw UsageError("shard: expected I/N with 0 <= I < N, got \"" + text + "\"");
  return s;
}

std::optional<Shard> Shard::from_slurm_environment(const std::function<const char*(const char*)>& getenv) {
  const char* id = getenv("SLURM_ARRAY_TASK_ID");
  const char* count = getenv("SLURM_ARRAY_TASK_COUNT");
  if (id == nullptr && count == nullptr) return std::nullopt;
  // One without the other: a job script mistake; running the whole sweep in every task
  // would repeat the same work N times.
  if (id == nullptr || count == nullptr)
    throw UsageError(std::string(id == nullptr ? "SLURM_ARRAY_TASK_COUNT" : "SLURM_ARRAY_TASK_ID") + " is set but " +
                     (id == nullptr ? "SLURM_ARRAY_TASK_ID" : "SLURM_ARRAY_TASK_COUNT") +
                     " is not: set both (a Slurm array job does) or give --shard I/N");
  auto number = [&](const char* name, const char* text) {
    long x = 0;
    if (!parse_int(std::string_view(text), x))
      throw UsageError(std::string(name) + ": expected an integer, got \"" + text + "\"");
    return x;
  };
  const long task = number("SLURM_ARRAY_TASK_ID", id);
  const long n = number("SLURM_ARRAY_TASK_COUNT", count);
  const char* min_text = getenv("SLURM_ARRAY_TASK_MIN");
  const char* step_text = getenv("SLURM_ARRAY_TASK_STEP");
  const long min = min_text != nullptr ? number("SLURM_ARRAY_TASK_MIN", min_text) : 0;
  const long step = step_text != nullptr ? number("SLURM_ARRAY_TASK_STEP", step_text) : 1;
  if (n < 1 || step < 1 || task < min || (task - min) % step != 0 || (task - min) / step >= n)
    throw UsageError("SLURM_ARRAY_TASK_ID " + std::to_string(task) + " (min " + std::to_string(min) + ", step " +
                     std::to_string(step) + ", count " + std::to_string(n) + ") is not a shard of the array");
  return Shard{static_cast<std::size_t>((task - min) / step), static_cast<std::size_t>(n)};
}

std::string Shard::to_string() const { return std::to_string(index) + "/" + std::to_string(count); }

std::vector<double> parse_forgetting_axis(const std::string& text, const std::string& name, Spacing spacing) {
  std::vector<double> values;
  auto in_range = [&](double x) {
    if (!(x > 0.0 && x <= 1.0)) throw UsageError(name + ": a forgetting factor must be in (0, 1], got " + message_number(x));
  };
  if (text.find(':') != std::string::npos) {
    const GridAxis a = GridAxis::parse(text, name);
    in_range(a.lo);
    in_range(a.hi);
    a.validate(name, spacing);
    if (spacing == Spacing::lin) return a.values(Spacing::lin);
    if (!(a.hi < 1.0)) throw UsageError(name + ": log spacing (of the memory 1/(1 - lambda)) needs HI < 1, got 1");
    // A constant ratio of memories: 1 − λ log-spaced from 1 − LO down to 1 − HI.
    values = GridAxis{1.0 - a.hi, 1.0 - a.lo, a.n}.values(Spacing::log);
    std::reverse(values.begin(), values.end());
    for (double& x : values) x = 1.0 - x;
    values.front() = a.lo;
    values.back() = a.hi;
    return values;
  }
  for (std::string_view part : split(text, ',')) {
    double x = 0.0;
    if (!parse_double(part, x))
      throw UsageError(name + ": expected a comma-separated list of forgetting factors or LO:HI:N, got \"" + text + "\"");
    in_range(x);
    values.push_back(x);
  }
  return values;
}
std::vector<SweepPoint> sweep_points(const SweepSettings& s) {
  const SweepGrid grid(s);
  std::vector<SweepPoint> points;
  points.reserve(grid.size());
  for (std::size_t run = 0; run < grid.size(); ++run) points.push_back(grid.point(run));
  return points;
}

}  // namespace cablelash
