#include "cablelash/core/backlash_model.hpp"

#include <algorithm>

namespace cablelash {

BacklashModel::BacklashModel(const BacklashParams& params) : p_(params) { p_.validate(); }

HysteresisState BacklashModel::start(double v0, double u0) const {
  HysteresisState s;
  s.memory = {std::clamp(u0, p_.m * (v0 - p_.c_r), p_.m * (v0 - p_.c_l))};
  s.v = v0;
  return s;
}

double BacklashModel::step(HysteresisState& state, double v) const {
  // Backlash::step's arithmetic, so apply() is apply_backlash to the bit.
  Backlash b(p_, state.memory.front());
  state.memory.front() = b.step(v);
  state.v = v;
  return state.memory.front();
}

std::vector<double> BacklashModel::apply(const std::vector<double>& v, HysteresisState& state) const {
  Backlash b(p_, state.memory.front());
  std::vector<double> u(v.size());
  for (std::size_t k = 0; k < v.size(); ++k) u[k] = b.step(v[k]);
  state.memory.front() = b.output();
  if (!v.empty()) state.v = v.back();
  return u;
}

std::vector<double> BacklashModel::inverse(const std::vector<double>& u_d, HysteresisState& state) const {
  std::vector<double> v(u_d.size());
  for (std::size_t k = 0; k < u_d.size(); ++k) {
    // Direction from the desired series itself (the model's output equals it only to rounding).
    const double u = k == 0 ? state.memory.front() : u_d[k - 1];
    const double base = u_d[k] / p_.m;
    if (u_d[k] > u)
      v[k] = base + p_.c_r;
    else if (u_d[k] < u)
      v[k] = base + p_.c_l;
    else
      v[k] = std::clamp(state.v, base + p_.c_l, base + p_.c_r);  // inside the band: hold
    step(state, v[k]);
  }
  return v;
}

}  // namespace cablelash
