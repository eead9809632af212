#pragma once
// Internal to cablelash::plant: optimized replacements for the serial N_Vector's
// arithmetic (same results up to the order of floating-point sums).
#include <nvector/nvector_serial.h>

namespace cablelash::detail::fastvec {

/// Sets the operations on `v` (before CVodeInit: CVODE's clones copy the table).
void install(N_Vector v) noexcept;

}  // namespace cablelash::detail::fastvec
