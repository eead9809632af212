#include "cablelash/plot/ticks.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>

namespace cablelash::plot {

namespace {

std::string to_text(double v, std::chars_format fmt, int precision) {
  std::array<char, 64> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v, fmt, precision);
  std::string s(buf.data(), r.ptr);
  if (const auto e = s.find('e'); e != std::string::npos) {
    // "1.50e-06" -> "1.5e-06"; "2.0e+05" -> "2e+05"
    std::string mant = s.substr(0, e);
    const std::string expo = s.substr(e);
    if (mant.find('.') != std::string::npos) {
      while (!mant.empty() && mant.back() == '0') mant.pop_back();
      if (!mant.empty() && mant.back() == '.') mant.pop_back();
    }
    s = mant + expo;
  }
  if (!s.empty() && s[0] == '-' && s.find_first_of("123456789") == std::string::npos) s.erase(0, 1);
  return s;
}

double decade_of(double x) { return std::floor(std::log10(x) + 1e-9); }

}  // namespace

double nice_step(double lo, double hi, int target) {
  const double span = hi - lo;
  if (!(span > 0.0) || !std::isfinite(span)) return 1.0;
  const double raw = span / static_cast<double>(std::max(target, 1));
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / mag;
  // The nearest of 1, 2, 2.5, 5, 10 on a log scale: about `target` intervals.
  double nice = 1.0;
  for (double c : {2.0, 2.5, 5.0, 10.0})
    if (std::fabs(std::log(c / norm)) < std::fabs(std::log(nice / norm))) nice = c;
  return nice * mag;
}

std::string tick_label(double value, double step) {
  if (std::fabs(value) < step * 1e-6) value = 0.0;
  const double mag = std::max(std::fabs(value), std::fabs(step));
  if (mag >= 1e6 || (step < 1e-4 && value != 0.0)) {
    // As many significant digits as the step resolves relative to the value.
    const int digits = std::max(0, static_cast<int>(decade_of(mag) - decade_of(step)));
    return to_text(value, std::chars_format::scientific, std::min(digits + 1, 15));
  }
  int decimals = static_cast<int>(-decade_of(step));
  // 2.5 × 10^k needs one decimal more than its power of ten.
  const double lead = step / std::pow(10.0, decade_of(step));
  if (std::fabs(lead - std::round(lead)) > 1e-6) ++decimals;
  return to_text(value, std::chars_format::fixed, std::max(0, decimals));
}

std::vector<Tick> linear_ticks(double lo, double hi, int target) {
  std::vector<Tick> ticks;
  if (!(hi > lo)) return ticks;
  const double step = nice_step(lo, hi, target);
  const double first = std::ceil(lo / step - 1e-9);
  const double last = std::floor(hi / step + 1e-9);
  for (double i = first; i <= last; i += 1.0) {
    const double v = i == 0.0 ? 0.0 : i * step;
    ticks.push_back({v, tick_label(v, step), true});
  }
  return ticks;
}

std::vector<Tick> log_ticks(double lo, double hi) {
  std::vector<Tick> ticks;
  if (!(lo > 0.0) || !(hi > lo)) return ticks;
  const double l0 = std::log10(lo), l1 = std::log10(hi);
  const int e0 = static_cast<int>(std::floor(l0 + 1e-9));
  const int e1 = static_cast<int>(std::ceil(l1 - 1e-9));
  const bool short_range = (l1 - l0) < 2.0;
  const int every = std::max(1, (e1 - e0 + 7) / 8);  // at most ~8 labelled decades
  auto label = [](double v, int e) {
    if (e >= -4 && e <= 5) return tick_label(v, std::pow(10.0, std::min(e, 0)));
    return to_text(v, std::chars_format::scientific, 0);
  };
  for (int e = e0; e <= e1; ++e) {
    const double decade = std::pow(10.0, e);
    for (int k = 1; k <= 9; ++k) {
      const double v = k * decade;
      if (v < lo * (1 - 1e-9) || v > hi * (1 + 1e-9)) continue;
      const bool labelled = (k == 1 && (e - e0) % every == 0) || (short_range && (k == 2 || k == 5));
      ticks.push_back({v, labelled ? label(v, e) : std::string(), labelled || k == 1});
    }
  }
  return ticks;
}

Range auto_range(double lo, double hi, bool log, double padding) {
  if (!(lo <= hi) || !std::isfinite(lo) || !std::isfinite(hi)) return log ? Range{1.0, 10.0} : Range{0.0, 1.0};
  if (log) {
    double a = std::log10(lo), b = std::log10(hi);
    if (a == b) {
      a -= 0.5;
      b += 0.5;
    } else {
      const double pad = (b - a) * padding;
      a -= pad;
      b += pad;
    }
    return {std::pow(10.0, a), std::pow(10.0, b)};
  }
  if (lo == hi) {
    const double d = lo == 0.0 ? 1.0 : std::fabs(lo) * 0.1;
    return {lo - d, hi + d};
  }
  const double pad = (hi - lo) * padding;
  return {lo - pad, hi + pad};
}

}  // namespace cablelash::plot
