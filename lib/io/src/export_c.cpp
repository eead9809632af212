// `cablelash export`: the request's checks, the generated pair's frame (provenance,
// header, API) around the model's code (export_c_models.cpp), written by one output set.
#include "cablelash/io/export_c.hpp"

#include <cmath>
#include <cctype>
#include <cstdio>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/core/provenance.hpp"
#include "cablelash/core/version.hpp"
#include "cablelash/io/output_set.hpp"
#include "cablelash/io/provenance_json.hpp"
#include "cablelash/io/load_compensator.hpp"
#include "export_c_emit.hpp"

namespace cablelash {

namespace {

bool is_identifier(const std::string& s) {
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) return false;
  for (char ch : s)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_')) return false;
  return true;
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

/// Text inside a C string literal: quotes, backslashes and bytes outside printable ASCII as
/// octal escapes (three digits, so a following digit is not taken into the escape).
std::string c_string(const std::string& text) {
  std::string s;
  for (unsigned char ch : text) {
    if (ch == '"' || ch == '\\' || ch < 0x20 || ch >= 0x7f || ch == '?') {  // '?': no trigraphs
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\%03o", ch);
      s += buf;
    } else {
      s += static_cast<char>(ch);
    }
  }
  return s;
}

/// Text inside a C block comment: no "*/", no "??", control bytes and non-ASCII as '?'.
std::string c_comment(const std::string& text) {
  std::string s;
  for (unsigned char ch : text) {
    const char c = (ch < 0x20 || ch >= 0x7f) ? '?' : static_cast<char>(ch);
    if (c == '/' && !s.empty() && s.back() == '*') s += ' ';
    if (c == '?' && !s.empty() && s.back() == '?') s += ' ';  // no trigraph (ISO C reads "?" "?/" as a splice)
    s += c;
  }
  return s;
}

std::string upper(std::string s) {
  for (char& ch : s) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  return s;
}

std::string file_name(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

/// Replaces every "PREFIX" with the prefix.
std::string with_prefix(std::string text, const std::string& prefix) {
  for (std::size_t at = text.find("PREFIX"); at != std::string::npos; at = text.find("PREFIX", at + prefix.size()))
    text.replace(at, 6, prefix);
  return text;
}

}  // namespace

CheckResult ExportRequest::check() const {
  if (params_file.empty() && !params_model) return Problem{"params_file", "", "is needed (the model to export)"};
  if (!std::isfinite(rate_hz) || !(rate_hz > 0.0)) return number_problem("rate", rate_hz, "must be a finite number > 0 [Hz]");
  if (!is_identifier(prefix))
    return Problem{"prefix", quote_for_message(prefix), "must be a C identifier (letters, digits, _; not a digit first)"};
  if (output.empty() || output == "-" || !ends_with(output, ".c") || file_name(output) == ".c")
    return Problem{"output", quote_for_message(output),
                   "must be a file name ending in .c (its header FILE.h is written beside it)"};
  if (auto p = inverse.check()) return p;
  return std::nullopt;
}

std::string export_header_path(const std::string& source_path) {
  return source_path.substr(0, source_path.size() - 2) + ".h";
}

namespace {

/// The Compensator of the request at the period `h`, built after export's own checks (so
/// the refusals keep compensate's words): its coefficients are the generated C's.
Compensator compensator_at(const ModelFile& file, const ExportRequest& request, double h) {
  CompensatorSettings s;
  s.inverse = request.inverse;
  s.rate_from = request.rate_from;
  s.sample_period_s = h;
  return make_compensator(file, s);
}

}  // namespace

GeneratedC generate_c(const ModelFile& file, const ExportRequest& request) {
  throw_if(request.check());
  const InverseOptions& o = request.inverse;
  const double h = 1.0 / request.rate_hz;  // [s] the period: t_1 - t_0 of compensate's samples at the rate
  const export_c::Literals lit(request.precision);
  const bool single = request.precision == ExportPrecision::float32;
  export_c::ModelCode code;
  std::string hash, model_name;
  if (const RatePiParams* rp = file.rate_pi()) {
    if (o.kind == InverseKind::zhou)  // pi_inverse.cpp's refusal, word for word
      throw FieldError(Problem{"inverse", "\"zhou\"", "is a backlash inverse; a PI model takes none, exact or smooth"});
    if (single)
      throw FieldError(Problem{"precision", "float",
                               "is generated for a backlash only: the PI inverse's float error has no bound derived "
                               "(docs/export.md); export the PI in double"});
    if (auto p = smooth_pole_problem(o, request.rate_hz, "the desired samples")) throw FieldError(*p);
    const RateSource rate_from = request.rate_from.empty() ? kDefaultRateSource : parse_rate_source(request.rate_from);
    // compensate's refusal of a window shorter than half a sample, its words (rate_period_over
    // on "the desired samples": here the samples the controller gets at --rate).
    if (auto problem = check_rate_window(rp->rate_window_s, h)) throw DataError("the desired samples: " + problem->message());
    code = export_c::rate_pi_code(*rp, file, o, h, rate_from, compensator_at(file, request, h), lit);
    hash = content_hash(model_to_json(file).dump());  // compensate's PI hash
    model_name = "rate-dependent pi";
    if (o.kind != InverseKind::none) model_name += ", rate from the " + to_string(rate_from);
  } else if (!request.rate_from.empty()) {  // compensate's refusal, word for word
    throw FieldError(Problem{"rate_from", request.rate_from,
                             std::string("only a rate-dependent PI's inverse has a rate to take; the params are a ") +
                                 (file.pi() ? "classical PI" : "backlash") + " (no rate): leave it out"});
  } else if (const BacklashParams* b = file.backlash()) {
    if (single && o.kind == InverseKind::zhou)
      throw FieldError(Problem{"precision", "float",
                               "is generated for a backlash's none, exact and smooth inverses: zhou's tanh has no "
                               "float bound derived (docs/export.md); export zhou in double"});
    // compensate's one bound on the filter against the sampling, at the export's rate.
    if (auto p = smooth_pole_problem(o, request.rate_hz, "the desired samples")) throw FieldError(*p);
    code = export_c::backlash_code(*b, file, o, h, compensator_at(file, request, h), lit);
    hash = params_hash(ParamsFile{*b, file.input_unit, file.output_unit});
    model_name = "backlash";
  } else {
    if (o.kind == InverseKind::zhou)  // pi_inverse.cpp's refusal, word for word
      throw FieldError(Problem{"inverse", "\"zhou\"", "is a backlash inverse; a PI model takes none, exact or smooth"});
    if (single)
      throw FieldError(Problem{"precision", "float",
                               "is generated for a backlash only: the PI inverse's float error has no bound derived "
                               "(docs/export.md); export the PI in double"});
    code = export_c::pi_code(*file.pi(), file, o, h, compensator_at(file, request, h), lit);
    hash = content_hash(model_to_json(file).dump());  // compensate's PI hash
    model_name = "pi";
  }

  GeneratedC g;
  g.settings = model_name + ", inverse " + to_string(o.kind);
  if (o.kind == InverseKind::zhou) g.settings += ", k " + format_number(o.k) + " s/" + file.output_unit;
  if (o.kind == InverseKind::smooth)
    g.settings += ", zeta " + format_number(o.zeta) + ", omega " + format_number(o.omega) + " rad/s";
  if (o.dead_band > 0 && file.backlash()) g.settings += ", dead band " + format_number(o.dead_band);
  g.settings += ", " + format_number(request.rate_hz) + " Hz, " + (single ? "float" : "double");
  g.provenance = std::string("cablelash ") + kVersion + " export; params " +
                 (request.params_file.empty() ? std::string("(in memory)") : request.params_file) + ", params hash " +
                 hash + "; " + code.description + "; " + g.settings;
  if (const auto& inv = invocation()) g.provenance += "; command: " + shell_command(*inv);

  const std::string P = request.prefix, guard = upper(P) + "_H";
  const std::string header_name = file_name(export_header_path(request.output));
  const std::string comment = "/* Generated by cablelash " + std::string(kVersion) +
                              " export: do not edit (regenerate it from the params file).\n"
                              " * " + c_comment(g.provenance) + "\n"
                              " * Dependency-free C99" + (code.needs_libm ? " (libm: tanh)" : "") +
                              ", no allocation; see docs/export.md. */\n";
  const char* real = single ? "float" : "double";
  // The texts the user controls (paths, the command line) go in after the prefix is
  // substituted, so that a "PREFIX" in them stays as it is.
  g.header = std::string("@COMMENT@") + "#ifndef " + guard + "\n#define " + guard + "\n\n#ifdef __cplusplus\nextern \"C\" {\n#endif\n\n" +
             "/* The sample type of every quantity: " + real +
             (single ? " (within docs/export.md's bound of compensate's double)"
                     : " (compensate's command bit for bit)") + ". */\n" +
             "typedef " + real + " PREFIX_real;\n\n" +
             "/* [Hz] the rate the coefficients are computed for: call PREFIX_step once per period. */\n" +
             "#define " + upper(P) + "_RATE_HZ " + lit(request.rate_hz) + "\n\n" +
             "/* The compensator's memory; the caller owns it (static, on the stack, anywhere). */\n" +
             "typedef struct PREFIX_state {\n" + code.state_fields + "} PREFIX_state;\n\n" +
             "/* Where this file came from: cablelash version, params hash, settings. */\n" +
             "extern const char *const PREFIX_provenance;\n\n" +
             "/* Starts (or restarts) at the desired output u_d0 [output unit]: the first step is\n"
             "   taken against it. side: where the backlash band is taken up before the first motion\n"
             "   (+1 right, as after a motion up; -1 left; 0 its centre); a PI starts from its own\n"
             "   state for u_d0 and ignores it. */\n" +
             "void PREFIX_reset(PREFIX_state *s, PREFIX_real u_d0, int side);\n\n" +
             "/* One sample: the desired output u_d [output unit] in, the motor command v [input unit]\n"
             "   out. No allocation, no lock, constant time. */\n" +
             "PREFIX_real PREFIX_step(PREFIX_state *s, PREFIX_real u_d);\n\n" +
             "#ifdef __cplusplus\n}\n#endif\n\n#endif\n";
  g.source = std::string("@COMMENT@") + "#include \"" + header_name + "\"\n" + (code.needs_libm ? "\n#include <math.h>\n" : "") +
             "\n/* Contractions (a * b + c as one fused operation) would change the last bits: off. */\n"
             "#ifdef __clang__\n#pragma STDC FP_CONTRACT OFF\n#endif\n\n"
             "typedef PREFIX_real real_t;\n\n"
             "const char *const PREFIX_provenance = \"@PROVENANCE@\";\n\n" + code.constants + "\n" +
             "void PREFIX_reset(PREFIX_state *s, PREFIX_real u_d0, int side) {\n" + code.reset_body + "}\n\n" +
             "PREFIX_real PREFIX_step(PREFIX_state *s, PREFIX_real u_d) {\n" + code.step_body + "}\n";
  g.header = with_prefix(g.header, P).replace(0, 9, comment);
  g.source = with_prefix(g.source, P).replace(0, 9, comment);
  const std::size_t at = g.source.find("@PROVENANCE@");
  g.source.replace(at, 12, c_string(g.provenance));
  return g;
}

GeneratedC run_export(const ExportRequest& request) {
  throw_if(request.check());
  OutputSet out;
  out.add_input(request.params_model ? std::string() : request.params_file, "--params");
  out.declare(request.output, "-o");
  const std::string header = export_header_path(request.output);
  out.declare(header, "the header (-o with .h)");
  out.check();
  const ModelFile file = request.params_model ? *request.params_model : read_model_file(request.params_file, PiVariants::rate);
  GeneratedC g = generate_c(file, request);
  out.set(request.output, g.source);
  out.set(header, g.header);
  out.commit();
  return g;
}

}  // namespace cablelash
