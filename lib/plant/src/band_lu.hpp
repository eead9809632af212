#pragma once
// Internal to cablelash::plant: a band LU linear solver for CVODE on its own band matrix.
// SUNDIALS' SUNLinSol_Band does the same algorithm, but the distribution's libsundials is
// built without optimization (docs/plant.md, "Solver tuning notes"); this one is compiled
// with ours.
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>

namespace cablelash::detail {

/// A new band LU solver in `ctx` (nullptr if out of memory); CVODE frees it with SUNLinSolFree.
[[nodiscard]] SUNLinearSolver make_band_lu(SUNContext ctx);

}  // namespace cablelash::detail
