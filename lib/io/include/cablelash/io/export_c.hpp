#pragma once
// `cablelash export` as a library call: a params file's model and an inverse's settings in,
// one dependency-free C99 source and its header out (docs/export.md). The generated step
// function repeats compensate's arithmetic operation for operation (lib/core inverse.cpp,
// pi_inverse.cpp, pi_model.cpp, second_order_filter.cpp), with every coefficient computed
// here by the same code and baked in as a hex float literal, so its double build gives
// compensate's command bit for bit at the export's fixed rate.
#include <optional>
#include <string>

#include "cablelash/core/inverse.hpp"
#include "cablelash/io/params_io.hpp"

namespace cablelash {

enum class ExportPrecision { float64, float32 };

/// Everything export is asked to do.
struct ExportRequest {
  std::string params_file;                //!< parameter JSON (read unless params_model is given)
  std::optional<ModelFile> params_model;  //!< the parameter document already read
  InverseOptions inverse;                 //!< the kind and its settings, checked as compensate checks them
  double rate_hz = 1000.0;                //!< [Hz] the controller's fixed sample rate
  ExportPrecision precision = ExportPrecision::float64;
  std::string prefix = "compensator";     //!< the C identifiers' prefix: PREFIX_state, PREFIX_step, ...
  std::string output;                     //!< the source FILE.c; its header is FILE.h beside it
  /// A rate PI's inverse takes its rate from the "desired" output or its own "command"
  /// (compensate's --rate-from); "" = kDefaultRateSource. Refused for a model without a rate.
  std::string rate_from;

  /// The first bad field: rate (finite, > 0), prefix (a C identifier), output (ends in .c,
  /// not stdout), the inverse's options; or nothing.
  [[nodiscard]] CheckResult check() const;
};

/// The generated pair.
struct GeneratedC {
  std::string header;       //!< FILE.h
  std::string source;       //!< FILE.c (includes the header by its file name)
  std::string settings;     //!< "backlash, inverse smooth, zeta 1, omega 50 rad/s, 1000 Hz, double"
  std::string provenance;   //!< the text of PREFIX_provenance
};

/// FILE.h for FILE.c ("dir/comp.c" -> "dir/comp.h").
[[nodiscard]] std::string export_header_path(const std::string& source_path);

/// The C pair for the model of `file` (read from `params_label`, named in the provenance)
/// and the request's inverse and rate. FieldError for what cannot be generated (zhou on a
/// PI, a float PI) or is refused as compensate refuses it (the smooth filter's pole,
/// rate_from without a rate).
[[nodiscard]] GeneratedC generate_c(const ModelFile& file, const ExportRequest& request);

/// Checks outputs against inputs, reads the params, generates and writes FILE.c and FILE.h
/// whole or not at all (one output set).
GeneratedC run_export(const ExportRequest& request);

}  // namespace cablelash
