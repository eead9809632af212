/* cablelash's compensator for controllers that are not C++ (docs/deploy.md).
 *
 *   char err[256];
 *   cl_compensator* c = cl_compensator_create_from_json(params_json,
 *       "{\"inverse\": \"smooth\", \"zeta\": 1, \"omega\": 50, \"rate_hz\": 1000}", err, sizeof err);
 *   if (!c) { fprintf(stderr, "%s\n", err); return 1; }
 *   cl_compensator_reset(c, u_d0, 0);
 *   every 1 ms:  v = cl_compensator_step(c, u_d);
 *   cl_compensator_destroy(c);
 *
 * The object is cablelash::Compensator (lib/core/include/cablelash/core/compensator.hpp):
 * its output equals `cablelash compensate` bit for bit. Step and reset allocate nothing,
 * throw nothing and take no lock; one object belongs to one thread at a time (they share
 * nothing, so different objects step on different threads freely).
 *
 * params_json: a params file's text (backlash, PI or rate PI, as `identify` writes it).
 * options_json: NULL, "" or a JSON object, every key optional:
 *   {"inverse": "none" | "exact" | "zhou" | "smooth" (default), "zeta": 1, "omega": 50 [rad/s],
 *    "k": 1, "dead_band": 0, "rate_hz": 1000 | "sample_period_s": 0.001 (0: per-step dt,
 *    cl_compensator_step_dt), "model_period_s" [s] (a rate PI with per-step dt),
 *    "rate_from": "desired" | "command" (a rate PI only)}
 * Units: u_d in the params file's output unit, the command in its input unit, times in s.
 */
#ifndef CABLELASH_COMPENSATOR_H
#define CABLELASH_COMPENSATOR_H

#include <stddef.h>

#ifndef CL_API
#if defined(__GNUC__)
#define CL_API __attribute__((visibility("default")))
#else
#define CL_API
#endif
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* Status codes: cablelash's exit codes (docs/output-set.md). */
enum cl_status {
  CL_OK = 0,
  CL_ERROR_ARGUMENT = 2, /* a NULL pointer or a JSON text that is not one */
  CL_ERROR_DATA = 65,    /* bad parameters or options: the message names the key and value */
  CL_ERROR_INTERNAL = 70 /* out of memory or a bug: the message says what */
};

typedef struct cl_compensator cl_compensator;

/* The compensator of `params_json` under `options_json`, or NULL with the message in
 * `err` (at most n bytes with its NUL; err may be NULL when n is 0). */
CL_API cl_compensator* cl_compensator_create_from_json(const char* params_json, const char* options_json, char* err,
                                                       size_t n);

/* The same with the status: CL_OK and *out set, or the code, *out NULL and the message. */
CL_API int cl_compensator_create(const char* params_json, const char* options_json, cl_compensator** out, char* err,
                                 size_t n);

/* One sample at the fixed period: the motor command for the desired output u_d. A sample
 * it cannot use (u_d not finite, no fixed period) keeps the last command and is counted;
 * NaN for a NULL compensator. */
CL_API double cl_compensator_step(cl_compensator* c, double u_d);

/* One sample dt_s seconds after the previous one (options "sample_period_s": 0). */
CL_API double cl_compensator_step_dt(cl_compensator* c, double u_d, double dt_s);

/* At rest at the desired output u_d0; direction: the backlash's side of the band (+1 the
 * last motion was up, -1 down, 0 unknown: the centre). CL_ERROR_ARGUMENT for NULL. */
CL_API int cl_compensator_reset(cl_compensator* c, double u_d0, int direction);

/* Samples step refused since creation (0 for NULL). */
CL_API size_t cl_compensator_rejected_samples(const cl_compensator* c);

/* Frees it (NULL: nothing). */
CL_API void cl_compensator_destroy(cl_compensator* c);

/* "cablelash 0.2.0": the library's version. */
CL_API const char* cl_compensator_version(void);

#ifdef __cplusplus
}
#endif

#endif /* CABLELASH_COMPENSATOR_H */
