#include "band_lu.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunmatrix/sunmatrix_band.h>

namespace cablelash::detail {

namespace {

/// Band LU with partial pivoting on CVODE's own band matrix (its storage already holds the
/// fill-in: smu = upper + lower super-diagonals); why our own: band_lu.hpp.
struct BandLuContent {
  std::vector<sunindextype> pivots;
  sunindextype last_flag = 0;
};

BandLuContent& band_lu(SUNLinearSolver s) { return *static_cast<BandLuContent*>(s->content); }

/// Factors A in place (multipliers stored negated below the diagonal). Returns 0, or k + 1
/// when the pivot of column k is zero.
sunindextype band_factor(SUNMatrix a, sunindextype* p) noexcept {
  const sunindextype n = SM_COLUMNS_B(a);
  const sunindextype ml = SM_LBAND_B(a);
  const sunindextype smu = SM_SUBAND_B(a);
  realtype** cols = SM_COLS_B(a);
  for (sunindextype k = 0; k < n; ++k) {
    realtype* dk = cols[k] + smu;  // dk[i - k] = A(i, k)
    const sunindextype last_row = std::min(n - 1, k + ml);
    sunindextype l = k;
    realtype big = std::abs(dk[0]);
    for (sunindextype i = k + 1; i <= last_row; ++i) {
      if (std::abs(dk[i - k]) > big) {
        big = std::abs(dk[i - k]);
        l = i;
      }
    }
    p[k] = l;
    if (dk[l - k] == 0.0) return k + 1;
    if (l != k) std::swap(dk[l - k], dk[0]);
    const realtype scale = -1.0 / dk[0];
    for (sunindextype i = k + 1; i <= last_row; ++i) dk[i - k] *= scale;
    const sunindextype last_col = std::min(n - 1, k + smu);
    for (sunindextype j = k + 1; j <= last_col; ++j) {
      realtype* dj = cols[j] + smu;  // dj[i - j] = A(i, j)
      const realtype a_lj = dj[l - j];
      if (l != k) {
        dj[l - j] = dj[k - j];
        dj[k - j] = a_lj;
      }
      if (a_lj != 0.0) {
        for (sunindextype i = k + 1; i <= last_row; ++i) dj[i - j] += a_lj * dk[i - k];
      }
    }
  }
  return 0;
}

void band_solve(SUNMatrix a, const sunindextype* p, realtype* b) noexcept {
  const sunindextype n = SM_COLUMNS_B(a);
  const sunindextype ml = SM_LBAND_B(a);
  const sunindextype smu = SM_SUBAND_B(a);
  realtype** cols = SM_COLS_B(a);
  for (sunindextype k = 0; k < n - 1; ++k) {  // L y = P b
    const sunindextype l = p[k];
    const realtype mult = b[l];
    if (l != k) {
      b[l] = b[k];
      b[k] = mult;
    }
    const realtype* dk = cols[k] + smu;
    const sunindextype last_row = std::min(n - 1, k + ml);
    for (sunindextype i = k + 1; i <= last_row; ++i) b[i] += mult * dk[i - k];
  }
  for (sunindextype k = n - 1; k >= 0; --k) {  // U x = y
    const realtype* dk = cols[k] + smu;
    b[k] /= dk[0];
    const realtype mult = -b[k];
    for (sunindextype i = std::max<sunindextype>(0, k - smu); i < k; ++i) b[i] += mult * dk[i - k];
  }
}

extern "C" {
SUNLinearSolver_Type band_lu_type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID band_lu_id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
int band_lu_initialize(SUNLinearSolver s) {
  band_lu(s).last_flag = 0;
  return SUNLS_SUCCESS;
}
int band_lu_setup(SUNLinearSolver s, SUNMatrix a) {
  BandLuContent& c = band_lu(s);
  c.pivots.resize(static_cast<std::size_t>(SM_COLUMNS_B(a)));
  c.last_flag = band_factor(a, c.pivots.data());
  return c.last_flag > 0 ? SUNLS_LUFACT_FAIL : SUNLS_SUCCESS;
}
int band_lu_solve(SUNLinearSolver s, SUNMatrix a, N_Vector x, N_Vector b, realtype) {
  N_VScale(1.0, b, x);
  band_solve(a, band_lu(s).pivots.data(), N_VGetArrayPointer(x));
  band_lu(s).last_flag = 0;
  return SUNLS_SUCCESS;
}
sunindextype band_lu_last_flag(SUNLinearSolver s) { return band_lu(s).last_flag; }
int band_lu_free(SUNLinearSolver s) {
  if (s == nullptr) return SUNLS_SUCCESS;
  delete static_cast<BandLuContent*>(s->content);
  s->content = nullptr;
  SUNLinSolFreeEmpty(s);
  return SUNLS_SUCCESS;
}
}

}  // namespace

SUNLinearSolver make_band_lu(SUNContext ctx) {
  SUNLinearSolver s = SUNLinSolNewEmpty(ctx);
  if (s == nullptr) return nullptr;
  s->content = new BandLuContent;
  s->ops->gettype = band_lu_type;
  s->ops->getid = band_lu_id;
  s->ops->initialize = band_lu_initialize;
  s->ops->setup = band_lu_setup;
  s->ops->solve = band_lu_solve;
  s->ops->lastflag = band_lu_last_flag;
  s->ops->free = band_lu_free;
  return s;
}

}  // namespace cablelash::detail
