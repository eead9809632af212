#include "fast_vector.hpp"

#include <algorithm>
#include <cmath>

// Optimized replacements for the serial N_Vector's arithmetic (same results up to the
// order of floating-point sums). Set on the state vector before CVodeInit; CVODE's
// clones copy the operation table, so every work vector uses them.
namespace cablelash::detail::fastvec {

namespace {
inline realtype* d(N_Vector v) noexcept { return NV_DATA_S(v); }
inline sunindextype len(N_Vector v) noexcept { return NV_LENGTH_S(v); }

extern "C" {
void linear_sum(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z) {
  const realtype* xd = d(x);
  const realtype* yd = d(y);
  realtype* zd = d(z);
  const sunindextype n = len(x);
  for (sunindextype i = 0; i < n; ++i) zd[i] = a * xd[i] + b * yd[i];
}
void constant(realtype c, N_Vector z) {
  realtype* zd = d(z);
  std::fill(zd, zd + len(z), c);
}
void prod(N_Vector x, N_Vector y, N_Vector z) {
  const sunindextype n = len(x);
  for (sunindextype i = 0; i < n; ++i) d(z)[i] = d(x)[i] * d(y)[i];
}
void divide(N_Vector x, N_Vector y, N_Vector z) {
  const sunindextype n = len(x);
  for (sunindextype i = 0; i < n; ++i) d(z)[i] = d(x)[i] / d(y)[i];
}
void scale(realtype c, N_Vector x, N_Vector z) {
  const realtype* xd = d(x);
  realtype* zd = d(z);
  const sunindextype n = len(x);
  for (sunindextype i = 0; i < n; ++i) zd[i] = c * xd[i];
}
void absolute(N_Vector x, N_Vector z) {
  const sunindextype n = len(x);
  for (sunindextype i = 0; i < n; ++i) d(z)[i] = std::abs(d(x)[i]);
}
void inverse(N_Vector x, N_Vector z) {
  const sunindextype n = len(x);
  for (sunindextype i = 0; i < n; ++i) d(z)[i] = 1.0 / d(x)[i];
}
void add_const(N_Vector x, realtype b, N_Vector z) {
  const sunindextype n = len(x);
  for (sunindextype i = 0; i < n; ++i) d(z)[i] = d(x)[i] + b;
}
realtype wsqrsum(N_Vector x, N_Vector w) {
  const realtype* xd = d(x);
  const realtype* wd = d(w);
  const sunindextype n = len(x);
  realtype sum = 0.0;
  for (sunindextype i = 0; i < n; ++i) {
    const realtype p = xd[i] * wd[i];
    sum += p * p;
  }
  return sum;
}
realtype wrms_norm(N_Vector x, N_Vector w) {
  return std::sqrt(wsqrsum(x, w) / static_cast<realtype>(len(x)));
}
realtype max_norm(N_Vector x) {
  realtype m = 0.0;
  const sunindextype n = len(x);
  for (sunindextype i = 0; i < n; ++i) m = std::max(m, std::abs(d(x)[i]));
  return m;
}
int linear_combination(int nv, realtype* c, N_Vector* x, N_Vector z) {
  realtype* zd = d(z);
  const sunindextype n = len(z);
  // z may alias x[0] (CVODE does z = z + sum c_i x_i that way).
  const realtype* x0 = d(x[0]);
  for (sunindextype i = 0; i < n; ++i) zd[i] = c[0] * x0[i];
  for (int k = 1; k < nv; ++k) {
    const realtype* xk = d(x[k]);
    const realtype ck = c[k];
    for (sunindextype i = 0; i < n; ++i) zd[i] += ck * xk[i];
  }
  return 0;
}
int scale_add_multi(int nv, realtype* a, N_Vector x, N_Vector* y, N_Vector* z) {
  const realtype* xd = d(x);
  const sunindextype n = len(x);
  for (int k = 0; k < nv; ++k) {
    const realtype* yk = d(y[k]);
    realtype* zk = d(z[k]);
    const realtype ak = a[k];
    for (sunindextype i = 0; i < n; ++i) zk[i] = ak * xd[i] + yk[i];
  }
  return 0;
}
}

}  // namespace

void install(N_Vector v) noexcept {
  N_Vector_Ops o = v->ops;
  o->nvlinearsum = linear_sum;
  o->nvconst = constant;
  o->nvprod = prod;
  o->nvdiv = divide;
  o->nvscale = scale;
  o->nvabs = absolute;
  o->nvinv = inverse;
  o->nvaddconst = add_const;
  o->nvwsqrsumlocal = wsqrsum;
  o->nvwrmsnorm = wrms_norm;
  o->nvmaxnorm = max_norm;
  o->nvlinearcombination = linear_combination;
  o->nvscaleaddmulti = scale_add_multi;
}
}  // namespace cablelash::detail::fastvec
