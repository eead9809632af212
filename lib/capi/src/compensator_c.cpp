// The C ABI (include/cablelash/compensator.h): cablelash::Compensator behind an opaque
// handle, every exception caught at the boundary and turned into a code and a message.
#include "cablelash/compensator.h"

#include <cmath>
#include <cstring>
#include <exception>
#include <new>
#include <string>

#include "cablelash/core/error.hpp"
#include "cablelash/core/version.hpp"
#include "cablelash/io/json_reader.hpp"
#include "cablelash/io/load_compensator.hpp"
#include "cablelash/io/params_io.hpp"

struct cl_compensator {
  cablelash::Compensator compensator;
};

namespace {

int fail(int code, const std::string& message, char* err, std::size_t n) noexcept {
  if (err != nullptr && n > 0) {
    const std::size_t len = std::min(message.size(), n - 1);
    std::memcpy(err, message.data(), len);
    err[len] = '\0';
  }
  return code;
}

}  // namespace

extern "C" {

int cl_compensator_create(const char* params_json, const char* options_json, cl_compensator** out, char* err,
                          std::size_t n) {
  if (out == nullptr) return fail(CL_ERROR_ARGUMENT, "cl_compensator_create: out is NULL", err, n);
  *out = nullptr;
  if (params_json == nullptr) return fail(CL_ERROR_ARGUMENT, "cl_compensator_create: params_json is NULL", err, n);
  try {
    const cablelash::ModelFile file =
        cablelash::model_from_json(cablelash::parse_json_strict(params_json, "params"), "params",
                                   cablelash::PiVariants::rate);
    cablelash::CompensatorSettings settings;
    if (options_json != nullptr && *options_json != '\0')
      settings = cablelash::compensator_settings_from_json(cablelash::parse_json_strict(options_json, "options"),
                                                           "options");
    *out = new cl_compensator{cablelash::make_compensator(file, settings)};
    if (err != nullptr && n > 0) err[0] = '\0';
    return CL_OK;
  } catch (const cablelash::Error& e) {
    return fail(e.code() == cablelash::ExitCode::data ? CL_ERROR_DATA : CL_ERROR_INTERNAL, e.what(), err, n);
  } catch (const std::bad_alloc&) {
    return fail(CL_ERROR_INTERNAL, "out of memory", err, n);
  } catch (const std::exception& e) {
    return fail(CL_ERROR_INTERNAL, std::string("internal error: ") + e.what(), err, n);
  } catch (...) {
    return fail(CL_ERROR_INTERNAL, "internal error", err, n);
  }
}

cl_compensator* cl_compensator_create_from_json(const char* params_json, const char* options_json, char* err,
                                                std::size_t n) {
  cl_compensator* c = nullptr;
  (void)cl_compensator_create(params_json, options_json, &c, err, n);
  return c;
}

double cl_compensator_step(cl_compensator* c, double u_d) {
  return c != nullptr ? c->compensator.step(u_d) : std::nan("");
}

double cl_compensator_step_dt(cl_compensator* c, double u_d, double dt_s) {
  return c != nullptr ? c->compensator.step(u_d, dt_s) : std::nan("");
}

int cl_compensator_reset(cl_compensator* c, double u_d0, int direction) {
  if (c == nullptr) return CL_ERROR_ARGUMENT;
  c->compensator.reset(u_d0, direction);
  return CL_OK;
}

std::size_t cl_compensator_rejected_samples(const cl_compensator* c) {
  return c != nullptr ? c->compensator.rejected_samples() : 0;
}

void cl_compensator_destroy(cl_compensator* c) { delete c; }

const char* cl_compensator_version(void) {
  static const std::string version = std::string("cablelash ") + cablelash::kVersion;
  return version.c_str();
}

}  // extern "C"
