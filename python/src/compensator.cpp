// cablelash.Compensator: the stepping compensator (core/compensator.hpp) for Python
// controllers and notebooks, the same object as the C ABI's and `compensate`'s loop.
// Registered from module.cpp (register_compensator).
#include <cmath>
#include <new>
#include <optional>
#include <string>
#include <vector>

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>

#include "cablelash/core/compensator.hpp"
#include "cablelash/core/problem.hpp"
#include "cablelash/io/json_reader.hpp"
#include "cablelash/io/load_compensator.hpp"
#include "cablelash/io/params_io.hpp"

namespace nb = nanobind;
using namespace nb::literals;

namespace {

using Array = nb::ndarray<const double, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
using OwnedArray = nb::ndarray<nb::numpy, double, nb::ndim<1>>;

/// A params file's path, or its document's JSON text (starts with "{").
cablelash::ModelFile model_of(const std::string& params) {
  const auto first = params.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && params[first] == '{')
    return cablelash::model_from_json(cablelash::parse_json_strict(params, "params"), "params",
                                      cablelash::PiVariants::rate);
  return cablelash::read_model_file(params, cablelash::PiVariants::rate);
}

cablelash::Compensator make(const std::string& params, const std::string& inverse, double zeta, double omega,
                            double k, double dead_band, std::optional<double> rate_hz,
                            std::optional<double> sample_period, const std::string& rate_from,
                            double model_period) {
  cablelash::CompensatorSettings s;
  s.inverse.kind = cablelash::parse_inverse_kind(inverse);
  s.inverse.zeta = zeta;
  s.inverse.omega = omega;
  s.inverse.k = k;
  s.inverse.dead_band = dead_band;
  if (rate_hz && sample_period)
    throw cablelash::FieldError(cablelash::Problem{"rate_hz", "", "give rate_hz or sample_period, not both"});
  if (rate_hz) {
    if (!std::isfinite(*rate_hz) || !(*rate_hz > 0.0))
      throw cablelash::FieldError(cablelash::number_problem("rate_hz", *rate_hz, "must be a finite number > 0 [Hz]"));
    s.sample_period_s = 1.0 / *rate_hz;
  }
  if (sample_period) s.sample_period_s = *sample_period;
  s.rate_from = rate_from;
  s.model_period_s = model_period;
  return cablelash::make_compensator(model_of(params), s);
}

/// step over a whole array (the GIL released): a notebook's loop at C++ speed.
OwnedArray run(cablelash::Compensator& c, const Array& u_d, std::optional<double> dt) {
  auto* v = new std::vector<double>(u_d.shape(0));
  {
    nb::gil_scoped_release release;
    const double* u = u_d.data();
    for (std::size_t i = 0; i < v->size(); ++i) (*v)[i] = dt ? c.step(u[i], *dt) : c.step(u[i]);
  }
  nb::capsule owner(v, [](void* p) noexcept { delete static_cast<std::vector<double>*>(p); });
  return OwnedArray(v->data(), {v->size()}, owner);
}

}  // namespace

void register_compensator(nb::module_& m) {
  nb::class_<cablelash::Compensator>(
      m, "Compensator",
      "The compensator a controller steps: one desired output in, one motor command out (docs/deploy.md).\n\n"
      "params: a params file's path or its JSON text (backlash, PI, rate PI); inverse none, exact, zhou or\n"
      "smooth with zeta, omega [rad/s], zhou's k, dead_band; a fixed rate_hz [Hz] or sample_period [s]\n"
      "(0: each step gives its dt); a rate PI's rate_from (desired, command) and model_period [s] (with\n"
      "per-step dt). Its steps equal `compensate` bit for bit (reset at the series' start). Raises DataError\n"
      "with compensate's messages.")
      .def("__init__",
           [](cablelash::Compensator* self, const std::string& params, const std::string& inverse, double zeta,
              double omega, double k, double dead_band, std::optional<double> rate_hz,
              std::optional<double> sample_period, const std::string& rate_from, double model_period) {
             new (self) cablelash::Compensator(make(params, inverse, zeta, omega, k, dead_band, rate_hz,
                                                    sample_period, rate_from, model_period));
           },
           "params"_a, "inverse"_a = "smooth", "zeta"_a = 1.0, "omega"_a = 50.0, "k"_a = 1.0,
           "dead_band"_a = 0.0, "rate_hz"_a = nb::none(), "sample_period"_a = nb::none(), "rate_from"_a = "",
           "model_period"_a = 0.0)
      .def("step", [](cablelash::Compensator& c, double u_d, std::optional<double> dt) {
             return dt ? c.step(u_d, *dt) : c.step(u_d);
           }, "u_d"_a, "dt"_a = nb::none(),
           "The motor command for the desired output u_d, one sample (the fixed period, or dt [s] after the "
           "last). A sample it cannot use keeps the last command and counts in rejected_samples.")
      .def("run", &run, "u_d"_a, "dt"_a = nb::none(), "step() over every sample of u_d (a float64 array).")
      .def("reset", [](cablelash::Compensator& c, double u_d0, int direction) { c.reset(u_d0, direction); },
           "u_d0"_a, "direction"_a = 0,
           "At rest at the desired output u_d0; direction: the backlash's side (+1 last moved up, -1 down, 0 "
           "unknown).")
      .def_prop_ro("command", &cablelash::Compensator::command, "The last command [input unit].")
      .def_prop_ro("offset", &cablelash::Compensator::offset, "The last step's u_s [input unit].")
      .def_prop_ro("offset_filtered", &cablelash::Compensator::offset_filtered,
                   "The last step's F(s) u_s [input unit] (smooth).")
      .def_prop_ro("sample_period", &cablelash::Compensator::sample_period_s, "[s] the fixed period, 0: per-step dt.")
      .def_prop_ro("rejected_samples", &cablelash::Compensator::rejected_samples,
                   "Samples step() could not use (not finite, or no period).");
}
