/* The C ABI from C (compiled as C99, linked with libcablelash_compensator only): a
 * backlash's exact inverse against its recursion written here, the smooth inverse
 * against the filter's closed form, a PI, the errors as codes and messages, and NULLs.
 * Exit 0 when every check holds, 1 with the failures listed. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cablelash/compensator.h"

static int failures = 0;
#define CHECK(cond, ...)                              \
  do {                                                \
    if (!(cond)) {                                    \
      ++failures;                                     \
      fprintf(stderr, "%s:%d: ", __FILE__, __LINE__); \
      fprintf(stderr, __VA_ARGS__);                   \
      fputc('\n', stderr);                            \
    }                                                 \
  } while (0)

static const char* kBacklash =
    "{\"model\": \"backlash\", \"m\": 0.8, \"c_r\": 2.5, \"c_l\": -1.5,"
    " \"units\": {\"input\": \"deg\", \"output\": \"deg\"}}";

static void exact_is_the_recursion(void) {
  char err[256];
  cl_compensator* c = cl_compensator_create_from_json(kBacklash, "{\"inverse\": \"exact\", \"rate_hz\": 1000}", err,
                                                      sizeof err);
  CHECK(c != NULL, "exact: %s", err);
  if (!c) return;
  CHECK(cl_compensator_reset(c, 0.0, 0) == CL_OK, "reset");
  /* u_s starts at the band's centre (0.5) while still, c_r rising, c_l falling. */
  double held = 0.5, before = 0.0;
  for (int k = 0; k < 5000; ++k) {
    const double u = k < 100 ? 0.0 : 10.0 * sin(0.004 * (k - 100));
    if (u > before) held = 2.5;
    if (u < before) held = -1.5;
    before = u;
    const double want = u / 0.8 + held;
    const double got = cl_compensator_step(c, u);
    CHECK(got == want, "exact sample %d: %.17g, the recursion %.17g", k, got, want);
    if (got != want) break;
  }
  cl_compensator_destroy(c);
}

static void smooth_is_the_filters_closed_form(void) {
  /* zeta 1, omega 30: after u_s reverses from c_r to c_l the offset is
   * c_l + (c_r - c_l) (1 + w t) e^{-w t}. */
  char err[256];
  cl_compensator* c = NULL;
  const int status = cl_compensator_create(
      kBacklash, "{\"inverse\": \"smooth\", \"zeta\": 1, \"omega\": 30, \"sample_period_s\": 0.001}", &c, err,
      sizeof err);
  CHECK(status == CL_OK && c != NULL, "smooth: %d %s", status, err);
  if (!c) return;
  cl_compensator_reset(c, 5.0, +1);
  (void)cl_compensator_step(c, 5.0);
  (void)cl_compensator_step(c, 4.9);
  for (int k = 1; k <= 300; ++k) {
    const double t = 0.001 * k;
    const double want = 4.9 / 0.8 + (-1.5 + 4.0 * (1.0 + 30.0 * t) * exp(-30.0 * t));
    const double got = cl_compensator_step(c, 4.9);
    CHECK(fabs(got - want) < 1e-12, "smooth step %d: %.17g, closed form %.17g", k, got, want);
  }
  /* A sample it cannot use keeps the command and is counted. */
  const double last = cl_compensator_step(c, 4.9);
  CHECK(cl_compensator_step(c, NAN) == last, "NaN keeps the command");
  CHECK(cl_compensator_rejected_samples(c) == 1, "one rejected, got %zu", cl_compensator_rejected_samples(c));
  cl_compensator_destroy(c);
}

static void pi_with_per_step_dt(void) {
  /* One play of threshold 2 and weight 0.8, offset -0.4: the backlash B(0.8, 2.5, -1.5)
   * as a PI (pi_model.hpp), so its exact inverse moves like the backlash's. */
  const char* pi =
      "{\"model\": \"pi\", \"thresholds\": [2.0], \"weights\": [0.8], \"linear_gain\": 0, \"offset\": -0.4,"
      " \"units\": {\"input\": \"deg\", \"output\": \"deg\"}}";
  char err[256];
  cl_compensator* c = cl_compensator_create_from_json(pi, "{\"inverse\": \"exact\", \"sample_period_s\": 0}", err,
                                                      sizeof err);
  CHECK(c != NULL, "pi: %s", err);
  if (!c) return;
  cl_compensator_reset(c, 0.0, 0);
  double v = 0.0;
  for (int k = 0; k <= 1000; ++k) v = cl_compensator_step_dt(c, 0.01 * k, 0.001);
  /* Rising: u = 0.8 (v - c_r) with c_r = 0.5 + 2 = 2.5, so v = u / 0.8 + 2.5. */
  CHECK(fabs(v - (10.0 / 0.8 + 2.5)) < 1e-9, "pi rising: v %.17g", v);
  cl_compensator_destroy(c);
}

static void errors_are_codes_and_messages(void) {
  char err[256];
  cl_compensator* c = NULL;
  int status = cl_compensator_create("{\"m\": 0.8,", NULL, &c, err, sizeof err);
  CHECK(status == CL_ERROR_DATA && c == NULL, "bad JSON: status %d", status);
  CHECK(strncmp(err, "params:1:", 9) == 0, "bad JSON names line and column: %s", err);

  status = cl_compensator_create(kBacklash, "{\"inverse\": \"smooth\", \"omega\": -1}", &c, err, sizeof err);
  CHECK(status == CL_ERROR_DATA && strstr(err, "omega") && strstr(err, "-1"), "omega: %d %s", status, err);

  status = cl_compensator_create(kBacklash, "{\"inverse\": \"fast\"}", &c, err, sizeof err);
  CHECK(status == CL_ERROR_DATA && strstr(err, "must be none, exact, zhou or smooth"), "kind: %s", err);

  status = cl_compensator_create(kBacklash, "{\"rate_from\": \"command\"}", &c, err, sizeof err);
  CHECK(status == CL_ERROR_DATA && strstr(err, "only a rate-dependent PI's inverse has a rate to take"),
        "rate_from: %s", err);

  status = cl_compensator_create(kBacklash, "{\"omga\": 3}", &c, err, sizeof err);
  CHECK(status == CL_ERROR_DATA && strstr(err, "omga: unknown key"), "unknown key: %s", err);

  status = cl_compensator_create("{\"m\": 0.8, \"c_r\": -1, \"c_l\": 1}", NULL, &c, err, sizeof err);
  CHECK(status == CL_ERROR_DATA && strstr(err, "c_"), "c_r < c_l: %s", err);

  /* A short buffer holds the message's start and its NUL. */
  char shortbuf[8];
  status = cl_compensator_create(kBacklash, "{\"inverse\": \"fast\"}", &c, shortbuf, sizeof shortbuf);
  CHECK(status == CL_ERROR_DATA && strlen(shortbuf) == 7, "short buffer: \"%s\"", shortbuf);
  CHECK(cl_compensator_create(kBacklash, "{\"inverse\": \"fast\"}", &c, NULL, 0) == CL_ERROR_DATA, "no buffer");

  CHECK(cl_compensator_create(NULL, NULL, &c, err, sizeof err) == CL_ERROR_ARGUMENT, "NULL params");
  CHECK(cl_compensator_create(kBacklash, NULL, NULL, err, sizeof err) == CL_ERROR_ARGUMENT, "NULL out");
  CHECK(isnan(cl_compensator_step(NULL, 1.0)), "NULL step is NaN");
  CHECK(cl_compensator_reset(NULL, 0.0, 0) == CL_ERROR_ARGUMENT, "NULL reset");
  cl_compensator_destroy(NULL);
  CHECK(strncmp(cl_compensator_version(), "cablelash ", 10) == 0, "version %s", cl_compensator_version());
}

int main(void) {
  exact_is_the_recursion();
  smooth_is_the_filters_closed_form();
  pi_with_per_step_dt();
  errors_are_codes_and_messages();
  if (failures) fprintf(stderr, "%d check(s) failed\n", failures);
  return failures ? 1 : 0;
}
